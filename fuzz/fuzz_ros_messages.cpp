// PointCloud2 and FluidPressure from a message's bytes, read as ROS1's wire
// format and as CDR.
#include "fuzz_input.hpp"
#include "munes/io/point_cloud2.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (auto encoding : {munes::io::MessageEncoding::kRos1, munes::io::MessageEncoding::kCdr}) {
    munes::io::PointCloud2View view;
    std::string why;
    if (munes::io::parse_point_cloud2(data, size, view, why, encoding)) {
      munes::Scan scan;
      munes::io::decode_point_cloud2(view, scan);
    }
    munes::PressureSample sample;
    munes::io::parse_fluid_pressure(data, size, sample, why, encoding);
  }
  return 0;
}
