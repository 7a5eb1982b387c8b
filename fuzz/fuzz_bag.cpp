// A whole ROS bag: its records, chunks (none, bz2, lz4) and index, then the
// PointCloud2 and FluidPressure messages in it.
#include "fuzz_input.hpp"
#include "munes/io/bag_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  munes::fuzz::expect_input_error_at_most([&] {
    munes::io::BagFile file(munes::io::memory_source({data, data + size}));
    munes::fuzz::decode_every_message(file);
  });
  return 0;
}
