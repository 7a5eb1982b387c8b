// A rosbag2 SQLite file: opened read-only and immutable through SQLite,
// its topics and messages read, then the CDR PointCloud2 and FluidPressure
// in it. Seeds: the small files the rosbag2 test writes.
#include "fuzz_input.hpp"
#include "munes/io/point_cloud2.hpp"
#include "munes/io/sqlite_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using munes::io::MessageEncoding;
  const std::string path = munes::fuzz::as_file(data, size, ".db3");
  try {
    munes::io::SqliteFile file(path);
    munes::Scan scan;
    for (const auto& c : file.connections()) (void)file.count(c.id);
    file.read([](const munes::io::BagConnection&) { return true; },
              [&](const munes::io::BagMessage& m) {
                std::string why;
                munes::io::PointCloud2View view;
                if (munes::io::parse_point_cloud2(m.data, m.size, view, why, MessageEncoding::kCdr))
                  munes::io::decode_point_cloud2(view, scan);
                munes::PressureSample sample;
                munes::io::parse_fluid_pressure(m.data, m.size, sample, why, MessageEncoding::kCdr);
              });
    (void)file.damage().summary();
    (void)file.storage();
  } catch (const munes::InputError&) {
  }
  return 0;
}
