// A rosbag2 SQLite file: opened read-only and immutable through SQLite,
// its topics and messages read, then the CDR PointCloud2 and FluidPressure
// in it. Seeds: the small files the rosbag2 test writes.
#include "fuzz_input.hpp"
#include "munes/io/sqlite_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  munes::fuzz::expect_input_error_at_most([&] {
    munes::io::SqliteFile file(munes::fuzz::as_file(data, size, ".db3"));
    munes::fuzz::decode_every_message(file);
  });
  return 0;
}
