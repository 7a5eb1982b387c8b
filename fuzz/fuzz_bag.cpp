// A whole ROS bag: its records, chunks (none, bz2, lz4) and index, then the
// PointCloud2 and FluidPressure messages in it.
#include "fuzz_input.hpp"
#include "munes/core/error.hpp"
#include "munes/io/bag_file.hpp"
#include "munes/io/point_cloud2.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    munes::io::BagFile bag(munes::io::memory_source({data, data + size}));
    munes::Scan scan;
    bag.read([](const munes::io::BagConnection&) { return true; },
             [&](const munes::io::BagMessage& m) {
               std::string why;
               munes::io::PointCloud2View view;
               if (munes::io::parse_point_cloud2(m.data, m.size, view, why))
                 munes::io::decode_point_cloud2(view, scan);
               munes::PressureSample sample;
               munes::io::parse_fluid_pressure(m.data, m.size, sample, why);
             });
    (void)bag.damage().summary();
  } catch (const munes::InputError&) {
  }
  return 0;
}
