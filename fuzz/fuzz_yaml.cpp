// The YAML inputs: the first byte picks building spec, route or config.
#include "fuzz_input.hpp"
#include "munes/config/parameters.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  munes::fuzz::expect_input_error_at_most([&] {
    switch (data[0] % 3) {
      case 0:
        munes::sim::parse_building_yaml(text);
        break;
      case 1:
        munes::sim::parse_route_yaml(text);
        break;
      default:
        munes::config::from_yaml(text, "fuzz");
    }
  });
  return 0;
}
