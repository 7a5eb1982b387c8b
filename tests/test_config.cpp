// The one configuration file: `munes config dump` writes every parameter
// with a comment, --config reads it back exactly, a value set in the file
// reaches its stage, a flag given overrides the file, and a wrong key or
// value is named in one line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "munes/config/parameters.hpp"
#include "munes/core/error.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using munes::config::from_yaml;
using munes::config::to_yaml;
using munes::test::run_cli;

fs::path file(const std::string& name, const std::string& text) {
  const fs::path& dir = munes::test::scratch_dir("test_config");
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(Config, TheDumpReadsBackToTheSameDefaults) {
  const std::string dump = to_yaml();
  EXPECT_EQ(to_yaml(from_yaml(dump, "dump")), dump);
  // Through the CLI as a user pipes it.
  const auto first = munes::test::run_shell(std::string(MUNES_CLI) + " config dump");
  ASSERT_EQ(first.code, 0);
  EXPECT_EQ(first.out, dump);
  const fs::path f = file("dump.yaml", first.out);
  const auto second =
      munes::test::run_shell(std::string(MUNES_CLI) + " config dump --config " + f.string());
  ASSERT_EQ(second.code, 0) << second.out;
  EXPECT_EQ(second.out, first.out);
}

TEST(Config, EveryParameterHasOneKeyAndAComment) {
  const std::vector<std::string> keys = munes::config::keys();
  EXPECT_GT(keys.size(), 150u);
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), keys.size());
  std::istringstream lines(to_yaml());
  std::size_t values = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("format:", 0) == 0 || line.back() == ':')
      continue;
    ++values;
    const std::size_t hash = line.find("  # ");
    ASSERT_NE(hash, std::string::npos) << line;
    EXPECT_GT(line.size() - hash, 8u) << "comment too short: " << line;
  }
  EXPECT_EQ(values, keys.size());
}

TEST(Config, AValueInTheFileReachesItsStageAndTheRestKeepTheirDefaults) {
  const munes::config::Parameters p = from_yaml(
      "graph:\n  z_sigma_m: 0.0125\nbaro:\n  method: threshold\n"
      "planner:\n  allow_stairs: false\nnavigation:\n  stairs_per_level: 7\n",
      "test");
  EXPECT_EQ(p.mapping.graph.z_sigma_m, 0.0125);
  EXPECT_EQ(p.mapping.baro.method, munes::baro::FloorMethod::kThreshold);
  EXPECT_FALSE(p.planner.allow_stairs);
  EXPECT_EQ(p.navigation.stairs_per_level, 7);
  const munes::config::Parameters d;
  EXPECT_EQ(p.mapping.graph.on_floor_sigma_m, d.mapping.graph.on_floor_sigma_m);
  EXPECT_EQ(p.planner.robot_speed, d.planner.robot_speed);
}

TEST(Config, WrongKeysAndValuesAreNamed) {
  auto error = [](const std::string& yaml) {
    try {
      from_yaml(yaml, "f.yaml");
    } catch (const munes::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("graph:\n  z_sigm: 1\n").find("unknown key 'graph.z_sigm'"), std::string::npos);
  EXPECT_NE(error("planner:\n  robot_speed: fast\n").find("'planner.robot_speed' must be a number"),
            std::string::npos);
  EXPECT_NE(error("navigation:\n  stairs_per_level: 2.5\n").find("an integer"), std::string::npos);
  EXPECT_NE(error("navigation:\n  min_ground_points: -3\n").find("in range"), std::string::npos);
  EXPECT_NE(error("planner:\n  call_ahead: maybe\n").find("true or false"), std::string::npos);
  EXPECT_NE(error("baro:\n  method: guess\n").find("unknown floor method"), std::string::npos);
  EXPECT_NE(error("format: munes.config/9\n").find("munes.config/1"), std::string::npos);
  EXPECT_NE(error("graph: [1, 2\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(error("graph:\n  z_sigma_m: [1, 2]\n").find("a list or a map"), std::string::npos);
  // Found by fuzz_yaml: a key that is a list threw out of yaml-cpp uncaught.
  EXPECT_NE(error("graph:\n  ? [1, 2]\n  : 3\n").find("is not a name"), std::string::npos);
}

TEST(Config, AFlagGivenOverridesTheFile) {
  const fs::path f = file("fast.yaml", "planner:\n  robot_speed: 2.0\n");
  auto total = [](const std::string& args) {
    const auto r = run_cli("plan --building building1 --from 1:7,8 --to 1:30,8 " + args);
    EXPECT_EQ(r.code, 0) << r.out;
    return std::stod(r.out.substr(r.out.rfind("total ") + 6));
  };
  const double plain = total("");
  EXPECT_NEAR(total("--config " + f.string()), plain / 2, 0.05);
  EXPECT_NEAR(total("--config " + f.string() + " --robot-speed 1"), plain, 1e-9);
  const auto bad =
      run_cli("map --config " + file("bad.yaml", "graf: {}\n").string() + " --bag x --out y");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("unknown key 'graf'"), std::string::npos) << bad.out;
}

}  // namespace
