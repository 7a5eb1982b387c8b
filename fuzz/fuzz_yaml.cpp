// The YAML inputs: building spec, route, config (yaml_input.hpp).
#include "yaml_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  munes::fuzz::read_yaml_input(data, size);
  return 0;
}
