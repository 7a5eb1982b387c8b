// `munes eval traj` end to end: the binary, its output and its exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "munes/io/tum.hpp"
#include "support/run_cli.hpp"

using namespace munes;
namespace fs = std::filesystem;

namespace {

using test::CliRun;

CliRun run(const std::string& args) { return test::run_cli(args); }

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("munes_test_cli_eval_" + name)).string();
}

/// 30 m straight along x at 1 m/s, 10 Hz; `stretch` scales the positions.
std::string write_line(const std::string& name, double stretch, double t0 = 1e9) {
  std::vector<StampedPose> poses;
  for (int i = 0; i <= 300; ++i) {
    StampedPose p;
    p.stamp = t0 + 0.1 * i;
    p.position = {stretch * 0.1 * i, 0.5, 0};
    poses.push_back(p);
  }
  const std::string path = temp_path(name);
  io::write_tum(path, poses);
  return path;
}

}  // namespace

TEST(CliEvalTraj, PrintsAteAndRpeAsJson) {
  const std::string gt = write_line("gt.tum", 1.0);
  const std::string est = write_line("est.tum", 1.02);
  const CliRun r = run("eval traj --gt " + gt + " --est " + est + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["matched_poses"], 301);
  // 2 % too long over any segment: KITTI's error is 2 % of the segment that
  // ends beyond 10 m: 10.1 m at 0.1 m spacing, or 10.0 m where the summed
  // path distance rounds a hair above 10.
  const double percent = j["rpe"]["translation_percent"].get<double>();
  EXPECT_GE(percent, 2.0 - 1e-9);
  EXPECT_LE(percent, 2.02 + 1e-9);
  EXPECT_NEAR(j["rpe"]["rotation_deg_per_m"].get<double>(), 0.0, 1e-9);
  // Aligned, the stretched line is off by 0.02 * |x - 15| at x: max 0.3 m.
  EXPECT_NEAR(j["ate"]["max_m"].get<double>(), 0.3, 1e-6);

  const CliRun text = run("eval traj --gt " + gt + " --est " + gt);
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("rmse 0.0000 m"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("translation 0.000 %"), std::string::npos) << text.out;
  fs::remove(gt);
  fs::remove(est);
}

TEST(CliEvalTraj, BadInputsExitWithCodeTwoAndOneLine) {
  const std::string gt = write_line("gt2.tum", 1.0);
  const std::string late = write_line("late.tum", 1.0, 2e9);
  const std::string empty = temp_path("empty.tum");
  std::ofstream(empty) << "# no poses\n";
  const std::string bad = temp_path("bad.tum");
  std::ofstream(bad) << "1 2 3 4 5 6 7 1\n1 2 3 oops\n";
  const std::pair<std::string, std::string> cases[] = {
      {"--gt " + gt + " --est " + temp_path("none.tum"), "does not exist"},
      {"--gt " + gt + " --est " + empty, "has no poses"},
      {"--gt " + bad + " --est " + gt, "line 2"},
      {"--gt " + gt + " --est " + late, "no time overlap"},
      {"--gt " + gt + " --est " + gt + " --segment 0", "--segment"},
  };
  for (const auto& [args, expected] : cases) {
    const CliRun r = run("eval traj " + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.out.find("munes: error: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << r.out;
  }
  for (const auto& p : {gt, late, empty, bad}) fs::remove(p);
}
