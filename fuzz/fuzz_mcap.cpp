// A whole MCAP file: its records, chunks (none, lz4, zstd), indexes and
// summary, then the CDR PointCloud2 and FluidPressure messages in it.
#include "fuzz_input.hpp"
#include "munes/io/mcap_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  munes::fuzz::expect_input_error_at_most([&] {
    munes::io::McapFile file(munes::io::memory_source({data, data + size}));
    munes::fuzz::decode_every_message(file);
  });
  return 0;
}
