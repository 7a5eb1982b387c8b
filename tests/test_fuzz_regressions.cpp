// Every input a fuzz target once crashed on (fuzz/regressions/<target>/),
// fed to the same readers as the target does: each now ends in a result or
// an InputError, never in another exception.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "munes/config/parameters.hpp"
#include "munes/core/error.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/scenario.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> inputs(const std::string& target) {
  std::vector<std::string> out;
  const fs::path dir = fs::path(MUNES_SOURCE_DIR) / "fuzz" / "regressions" / target;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    out.push_back(s.str());
  }
  return out;
}

TEST(FuzzRegressions, YamlInputsEndInAResultOrAnInputError) {
  const std::vector<std::string> found = inputs("fuzz_yaml");
  ASSERT_FALSE(found.empty());
  for (const std::string& data : found) {
    ASSERT_FALSE(data.empty());
    const std::string text = data.substr(1);
    try {
      switch (static_cast<unsigned char>(data[0]) % 3) {  // as fuzz/fuzz_yaml.cpp picks
        case 0:
          munes::sim::parse_building_yaml(text);
          break;
        case 1:
          munes::sim::parse_route_yaml(text);
          break;
        default:
          munes::config::from_yaml(text, "fuzz");
      }
    } catch (const munes::InputError&) {
    }
  }
}

}  // namespace
