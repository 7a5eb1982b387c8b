// A whole MCAP file: its records, chunks (none, lz4, zstd), indexes and
// summary, then the CDR PointCloud2 and FluidPressure messages in it.
#include "fuzz_input.hpp"
#include "munes/core/error.hpp"
#include "munes/io/mcap_file.hpp"
#include "munes/io/point_cloud2.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using munes::io::MessageEncoding;
  try {
    munes::io::McapFile file(munes::io::memory_source({data, data + size}));
    munes::Scan scan;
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
