// munes' MCAP against an independent implementation (Foxglove's @mcap/core
// and @foxglove/rosmsg2-serialization, under Node.js, tests/node/): a run
// written by it, uncompressed, zstd and lz4, maps exactly as the ROS1 bag
// of the same run; a run munes writes reads whole in it.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "munes/io/bag.hpp"
#include "munes/io/result_bag.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"
#include "support/small_recording.hpp"

namespace fs = std::filesystem;
using munes::test::run_cli;
using munes::test::run_shell;

namespace {

const std::string kNodeDir = std::string(MUNES_SOURCE_DIR) + "/tests/node";

// Runs a script of tests/node; its stdout.
std::string node(const std::string& script, const std::string& args) {
  if (!fs::exists(kNodeDir + "/node_modules/@mcap/core")) {
    ADD_FAILURE() << "the tests' npm packages are missing: run scripts/setup";
    return {};
  }
  const auto r = run_shell("node " + kNodeDir + "/" + script + " " + args + " 2>&1");
  EXPECT_EQ(r.code, 0) << r.out;
  return r.out;
}

std::string slurp(const fs::path& p) {
  const auto b = munes::test::bytes_of(p.string());
  return {b.begin(), b.end()};
}

}  // namespace

TEST(McapPeers, ARunWrittenByFoxglovesMcapMapsExactlyAsItsRos1Bag) {
  const fs::path& dir = munes::test::scratch_dir("mcap_peers");
  const std::string run = (dir / "run").string();
  ASSERT_EQ(munes::test::simulate_short_ride(run), 0);
  const std::string bag = run + "/run.bag";
  ASSERT_EQ(run_cli("odometry -q --bag " + bag + " --out " + run + "/odometry.tum").code, 0);
  const auto baro = run_cli("baro --json --bag " + bag);
  ASSERT_EQ(baro.code, 0) << baro.out;
  ASSERT_FALSE(nlohmann::json::parse(baro.out)["transitions"].empty()) << "a ride to compare";
  for (const char* compression : {"none", "zstd", "lz4"}) {
    SCOPED_TRACE(compression);
    const std::string mcap = (dir / (std::string(compression) + ".mcap")).string();
    node("bag_to_mcap.mjs", bag + " " + mcap + " " + compression);
    const auto info = run_cli("bag info --json " + mcap);
    EXPECT_NE(info.out.find(std::string("\"compression\": \"") + compression), std::string::npos)
        << info.out;
    const std::string trajectory = (dir / (std::string(compression) + ".tum")).string();
    ASSERT_EQ(run_cli("odometry -q --bag " + mcap + " --out " + trajectory).code, 0);
    EXPECT_EQ(slurp(trajectory), slurp(run + "/odometry.tum"));
    EXPECT_EQ(run_cli("baro --json --bag " + mcap).out, baro.out);
  }
}

TEST(McapPeers, FoxglovesReaderReadsEveryMessageMunesWrites) {
  const fs::path& dir = munes::test::scratch_dir("mcap_peers");
  const std::string run = (dir / "run").string();
  ASSERT_EQ(run_cli("simulate -q --building building1 --scenario stairs --seed 1 --duration 30 "
                    "--azimuth-step 1.0 --format mcap --out " +
                    run)
                .code,
            0);
  ASSERT_TRUE(fs::exists(run + "/metadata.yaml"));
  const auto peer = nlohmann::json::parse(node("read_mcap.mjs", run + "/run.mcap"));
  const auto ours = nlohmann::json::parse(run_cli("bag info --json " + run + "/run.mcap").out);
  EXPECT_EQ(peer["profile"], "ros2");
  EXPECT_EQ(peer["decoded"], ours["messages"]);
  EXPECT_EQ(peer["statistics_messages"], ours["messages"]);
  for (const auto& t : ours["topics"]) {
    const auto& p = peer["topics"][t["topic"].get<std::string>()];
    EXPECT_EQ(p["messages"], t["count"]);
    EXPECT_EQ(p["schema"], t["type"]);
    EXPECT_EQ(p["message_encoding"], "cdr");
  }
}

TEST(McapPeers, TheResultAsMcapDecodesWholeInFoxglovesReader) {
  // Every type the result bag holds (cloud, path, poses, floor, text,
  // markers) decoded by its ros2msg schema.
  munes::io::MapFolder map;
  for (int k = 0; k < 20; ++k) {
    munes::StampedPose p;
    p.stamp = 100 + 0.1 * k;
    p.position = {0.1 * k, 0, 0};
    map.trajectory.push_back(p);
    map.altitude.push_back({p.stamp, 101300.0, 0.0, k < 10 ? 0 : 1});
    map.map.push_back({0.1f * k, 1, 0, 5, 3, k < 10 ? 0 : 1});
  }
  map.transitions.push_back({100.5, 101.0, 0, 1, 3.5, "elevator"});
  munes::io::MapElevator e;
  e.id = "E0";
  e.x = 2, e.y = 3, e.z_max = 3.5, e.floors_served = {0, 1}, e.floor_z = {0, 3.5};
  e.width_m = 1.6, e.depth_m = 1.4;
  map.elevators.push_back(e);
  map.stairs.push_back({"S0", 0, 0, 2, 4, 0, 1, 100.2, 100.4});
  const std::string path = (munes::test::scratch_dir("mcap_peers") / "result.mcap").string();
  munes::io::write_result_bag(path, map);
  const auto peer = nlohmann::json::parse(node("read_mcap.mjs", path));
  const auto ours = munes::io::read_bag_info(path);
  EXPECT_EQ(peer["decoded"].get<std::uint64_t>(), ours.messages);
  EXPECT_EQ(peer["topics"]["/munes/objects"]["schema"], "visualization_msgs/msg/MarkerArray");
  EXPECT_EQ(peer["topics"]["/munes/path"]["messages"], 1);
  EXPECT_EQ(peer["topics"]["/munes/pose"]["messages"], 20);
}
