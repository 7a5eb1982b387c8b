// Every input a fuzz target once crashed on (fuzz/regressions/<target>/),
// fed to the same reader as the target (fuzz/yaml_input.hpp): each now ends
// in a result or an InputError, never in another exception.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../fuzz/yaml_input.hpp"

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
    munes::fuzz::read_yaml_input(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
  }
}

}  // namespace
