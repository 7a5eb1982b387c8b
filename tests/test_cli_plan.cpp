#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/run_cli.hpp"

namespace {

using CliResult = munes::test::CliRun;

CliResult run_munes(const std::string& args) { return munes::test::run_cli(args); }

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("munes_cli_plan_" + name);
  std::ofstream(path) << text;
  return path.string();
}

// Two floors joined by nothing.
const char* kSplitMap =
    "x,y,z,kind\n0,0,0,floor\n1,0,0,floor\n2,0,0,floor\n0,0,4,floor\n1,0,4,floor\n";

}  // namespace

TEST(CliPlan, JsonItineraryOnAPreset) {
  const CliResult r = run_munes("plan --building building1 --from 1:6.5,8 --to 2:6.5,8 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["legs"].size(), 1u);
  EXPECT_EQ(j["order"], nlohmann::json({0, 1}));
  const auto& segments = j["legs"][0]["segments"];
  EXPECT_EQ(segments[1]["mode"], "elevator");
  EXPECT_EQ(segments[1]["board_floor"], 1);
  EXPECT_EQ(segments[1]["exit_floor"], 2);
  EXPECT_DOUBLE_EQ(segments.back()["t_end_s"].get<double>(), j["total_time_s"].get<double>());
}

TEST(CliPlan, NoRouteExitsWithThree) {
  const std::string csv = write_file("split.csv", kSplitMap);
  const CliResult r = run_munes("plan --voxels " + csv + " --voxel-size 1 --from 0:0,0 --to 1:1,0");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.out,
            "munes: error: no route: floor 1 is not connected to floor 0 (no stairs or elevator "
            "links them)\n");
}

TEST(CliPlan, BadInputIsOneLineAndExitsWithTwo) {
  const std::string csv = write_file("split2.csv", kSplitMap);
  const std::string empty = write_file("empty.csv", "x,y,z,kind\n");
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"plan --voxels " + csv + " --voxel-size 1 --from 0:9,0 --to 1:1,0",
       "munes: error: start 0:9,0 is not on a free floor voxel; the nearest is 0:2,0\n"},
      {"plan --voxels " + empty + " --from 0:0,0 --to 0:1,0",
       "munes: error: " + empty + " has no voxels\n"},
      {"plan --voxels " + csv + " --robot-speed -1 --from 0:0,0 --to 0:1,0",
       "munes: error: robot speed must be a positive speed, got -1.000000\n"},
      {"plan --map /tmp/munes_no_such_map_folder --from 0:0,0 --to 0:1,0",
       "munes: error: map folder '/tmp/munes_no_such_map_folder' does not exist\n"},
      {"plan --from 0:0,0 --to 0:1,0",
       "munes: error: give exactly one of --building, --map, --voxels\n"},
      {"plan --building building1 --from 1:6.5,8 --to 2:6.5,8 --elevator E9=1",
       "munes: error: no elevator E9 in the map (it has 1)\n"},
  };
  for (const Case& c : cases) {
    const CliResult r = run_munes(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_EQ(r.out, c.message) << c.args;
  }
}

TEST(CliPlan, WheeledRobotWithoutElevatorHasNoRoute) {
  // tower5 without stairs still has its lift; a stairs-only voxel map does not.
  const std::string csv =
      write_file("stairs.csv", "x,y,z,kind\n0,0,0,floor\n1,0,1,stairs\n2,0,2,floor\n");
  const CliResult r =
      run_munes("plan --voxels " + csv + " --voxel-size 1 --no-stairs --from 0:0,0 --to 1:2,0");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("stairs are forbidden and no elevator links them"), std::string::npos);
  EXPECT_EQ(run_munes("plan --voxels " + csv + " --voxel-size 1 --from 0:0,0 --to 1:2,0").code, 0);
}

TEST(CliTour, FixedOrderWithReturnAndSvg) {
  const std::string stops = write_file(
      "stops.yaml", "stops: [\"5:20,9\", \"4:20,9\", \"3:15,9\", \"2:10,9\", \"1:8,9\"]\n");
  const auto svg = std::filesystem::temp_directory_path() / "munes_cli_plan_svg";
  std::filesystem::remove_all(svg);
  const CliResult r =
      run_munes("tour --building tower5 --stops " + stops +
                " --order fixed --return --elevator E0=1 --json --svg " + svg.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["order"], nlohmann::json({0, 1, 2, 3, 4, 0}));
  EXPECT_EQ(j["legs"].size(), 5u);
  for (int f = 1; f <= 5; ++f)
    EXPECT_TRUE(std::filesystem::exists(svg / ("floor_" + std::to_string(f) + ".svg")));
  EXPECT_EQ(run_munes("tour --building tower5 --stops " + stops + " --order random").code, 2);
  EXPECT_EQ(run_munes("tour --building tower5 --stops /nonexistent.yaml").code, 2);
}
