// `munes map` as a user runs it: a simulated bag in, a map folder out that
// reads back, evaluates against the ground truth and plans like the
// simulator's ground-truth folder; bad input gets one clear line.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "munes/core/trajectory.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/map_folder.hpp"
#include "munes/io/pcd.hpp"
#include "munes/io/tum.hpp"
#include "munes/mapping/mapper.hpp"
#include "munes/sim/simulate.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"
#include "support/tour_run.hpp"

namespace {

using namespace munes;
namespace fs = std::filesystem;

const fs::path& work_dir() { return munes::test::scratch_dir("test_map_cli"); }

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

const test::TourRun& tour() { return test::tour_run(); }

TEST(MapCli, WritesEveryFileAndTheyReadBack) {
  const fs::path d = tour().map();
  for (const char* f :
       {"map.pcd", "ground.pcd", "trajectory.tum", "keyframes.tum", "floors.json",
        "transitions.json", "elevators.json", "stairs.json", "summary.json", "altitude.csv"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  for (const auto& entry : fs::directory_iterator(d))
    EXPECT_NE(entry.path().extension(), ".part") << "a temporary file was left: " << entry.path();
  const nlohmann::json summary = read_json(d / "summary.json");
  EXPECT_EQ(summary["format"], "munes.map-summary/1");
  EXPECT_TRUE(summary["used_pressure"].get<bool>());
  EXPECT_EQ(summary["factors"]["altitude_difference"].get<int>(), 2);  // one per floor change
  EXPECT_GT(summary["real_time_factor"].get<double>(), 1.0);
  EXPECT_NEAR(summary["sensor_height_m"].get<double>(), 0.75, 0.02);  // the simulator's mount

  const io::PcdCloud cloud = io::read_pcd((d / "map.pcd").string());
  for (const char* f : {"x", "y", "z", "intensity", "ring", "floor"})
    EXPECT_TRUE(cloud.find(f)) << f;
  EXPECT_EQ(cloud.size(), summary["map_points"].get<std::size_t>());

  const io::MapFolder folder = io::read_map_folder(d.string());
  ASSERT_EQ(folder.floors.size(), 2u);
  EXPECT_EQ(folder.floors[0].index, 1);
  EXPECT_NEAR(folder.floors[1].altitude_m, 3.64, 0.12);
  EXPECT_NEAR(folder.floors[0].ground_z_m, 3.64,
              0.05);  // the building's frame, from --initial-pose
  ASSERT_EQ(folder.elevators.size(), 1u);
  EXPECT_EQ(folder.elevators[0].floors_served, (std::vector<int>{1, 2}));
  EXPECT_NEAR(folder.elevators[0].x, 12.3, 0.2);  // building1's E0
  EXPECT_NEAR(folder.elevators[0].y, 4.95, 0.2);
  ASSERT_EQ(folder.stairs.size(), 1u);
  EXPECT_EQ(folder.stairs[0].from_floor, 1);
  EXPECT_EQ(folder.stairs[0].to_floor, 2);
  EXPECT_EQ(folder.trajectory.size(), summary["scans"].get<std::size_t>());

  // The trajectory in evo's format, through munes eval traj.
  const auto ate = test::run_cli("eval traj --json --gt " + tour().groundtruth().string() +
                                 " --est " + (d / "trajectory.tum").string());
  ASSERT_EQ(ate.code, 0) << ate.out;
  EXPECT_LT(nlohmann::json::parse(ate.out)["ate"]["rmse_m"].get<double>(), 0.15);
}

// The result bag as Debian's rosbag reads it (tests/support/read_result_bag.py).
TEST(MapCli, TheResultBagReadsBackWithRosbag) {
  const fs::path map = tour().map();
  const auto r =
      test::run_shell("/usr/bin/python3 " MUNES_SOURCE_DIR "/tests/support/read_result_bag.py " +
                      tour().result_bag().string() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& topics = j["topics"];
  const io::MapFolder folder = io::read_map_folder(map.string());
  auto expect = [&](const char* topic, const char* type, bool latched) {
    ASSERT_TRUE(topics.contains(topic)) << topic;
    EXPECT_EQ(topics[topic]["type"], type) << topic;
    EXPECT_EQ(topics[topic]["latched"].get<bool>(), latched) << topic;
    if (topics[topic].contains("frames"))
      EXPECT_EQ(topics[topic]["frames"], nlohmann::json::array({"map"})) << topic;
  };
  expect("/munes/map", "sensor_msgs/PointCloud2", true);
  expect("/munes/path", "nav_msgs/Path", true);
  expect("/munes/objects", "visualization_msgs/MarkerArray", true);
  expect("/munes/pose", "geometry_msgs/PoseStamped", false);
  expect("/munes/floor", "std_msgs/Int32", false);
  expect("/munes/transitions", "std_msgs/String", false);
  EXPECT_EQ(topics["/munes/map"]["width"].get<std::size_t>(), folder.map.size());
  EXPECT_EQ(topics["/munes/map"]["fields"],
            nlohmann::json::array({"x", "y", "z", "intensity", "ring", "floor"}));
  EXPECT_EQ(topics["/munes/path"]["poses"].get<std::size_t>(), folder.trajectory.size());
  EXPECT_EQ(topics["/munes/pose"]["count"].get<std::size_t>(), folder.trajectory.size());
  EXPECT_EQ(j["floors"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(topics["/munes/transitions"]["kinds"], nlohmann::json::array({"stairs", "elevator"}));
  EXPECT_EQ(topics["/munes/objects"]["markers"], nlohmann::json::array({"elevators", "stairs"}));
  // About one floor label a second over the recording.
  const double duration = folder.trajectory.back().stamp - folder.trajectory.front().stamp;
  EXPECT_NEAR(topics["/munes/floor"]["count"].get<double>(), duration, 0.05 * duration + 3);
}

TEST(MapCli, TheResultBagNeverOverwritesTheRecording) {
  const fs::path bag = tour().bag();
  const auto size = fs::file_size(bag);
  const auto r = test::run_cli("map -q --bag " + bag.string() + " --out " +
                               (work_dir() / "never").string() + " --out-bag " + bag.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--out-bag must not be the input bag"), std::string::npos) << r.out;
  EXPECT_EQ(fs::file_size(bag), size);
}

// Total time and whether a ride is in an itinerary, from `plan --json`.
std::pair<double, bool> plan(const fs::path& map, const std::string& car_floor) {
  const auto r = test::run_cli("plan --json --map " + map.string() +
                               " --from 1:6,8 --to 2:6,8 --elevator E0=" + car_floor);
  EXPECT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  bool ride = false;
  double time = 0;
  for (const auto& leg : j["legs"]) {
    time += leg["time_s"].get<double>();
    for (const auto& s : leg["segments"]) ride = ride || s["mode"] == "elevator";
  }
  return {time, ride};
}

TEST(MapCli, PlansOnTheMappedFolderAsOnTheGroundTruth) {
  // The paper's example as the demo plans it: the same trip, the car waiting
  // on one floor or the other.
  for (const char* car : {"1", "2"}) {
    const auto truth = plan(tour().truth(), car);
    const auto mapped = plan(tour().map(), car);
    EXPECT_EQ(mapped.second, truth.second) << "car on floor " << car;
    EXPECT_NEAR(mapped.first, truth.first, 0.05 * truth.first) << "car on floor " << car;
  }
  EXPECT_TRUE(plan(tour().truth(), "1").second);   // the car at hand: ride
  EXPECT_FALSE(plan(tour().truth(), "2").second);  // the car upstairs: stairs
}

// 15 s of building1 at a coarse azimuth.
sim::SimulationConfig short_run() {
  sim::SimulationConfig c;
  c.scenario = "same-floor";
  c.seed = 3;
  c.duration = 15;
  c.lidar.azimuth_step_deg = 0.8;
  return c;
}

// The short recording written to a bag by the library, `extra` on the scan topic.
fs::path short_bag(const std::string& name, bool with_pressure,
                   const std::function<void(io::BagWriter&)>& extra = {},
                   double pressure_gap_from_s = -1) {
  const fs::path bag = work_dir() / (name + ".bag");
  io::BagWriter writer(bag.string());
  const sim::SimulationConfig c = short_run();
  sim::SimulationSink sink;
  sink.on_scan = [&](const Scan& s) { writer.write_scan("/velodyne_points", s); };
  if (with_pressure)
    sink.on_pressure = [&](const PressureSample& p) {
      const double t = p.stamp - c.epoch;
      if (pressure_gap_from_s < 0 || t < pressure_gap_from_s || t >= pressure_gap_from_s + 4)
        writer.write_pressure("/pressure", p);
    };
  sim::simulate(sim::building_preset("building1"), c, sink);
  if (extra) extra(writer);
  writer.close();
  return bag;
}

TEST(MapCli, OneCorruptScanStampCostsOneScan) {
  // The header of one scan says 4294967295 s; the recorder received it in turn.
  const fs::path bag = work_dir() / "bad-stamp.bag";
  {
    io::BagWriter writer(bag.string());
    std::size_t n = 0;
    sim::SimulationSink sink;
    sink.on_scan = [&](Scan s) {
      const double received = s.stamp;
      if (n++ == 40) s.stamp = 4294967295.0;
      writer.write_scan("/velodyne_points", s, received);
    };
    sink.on_pressure = [&](const PressureSample& p) { writer.write_pressure("/pressure", p); };
    sim::simulate(sim::building_preset("building1"), short_run(), sink);
    writer.close();
  }
  const fs::path out = work_dir() / "bad-stamp-map";
  const auto r = test::run_cli("map -q --bag " + bag.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 scans dropped: stamp ahead of the scans after it"), std::string::npos)
      << r.out;
  const nlohmann::json summary = read_json(out / "summary.json");
  const auto info = io::read_bag_info(bag.string());
  EXPECT_EQ(summary["scans"].get<std::size_t>() + 1, info.topics.front().topic == "/velodyne_points"
                                                         ? info.topics.front().count
                                                         : info.topics.back().count);
  EXPECT_EQ(summary["skipped_scans"].get<std::size_t>(), 0u);
}

TEST(MapCli, TheBagPathAndTheInMemoryPathGiveTheSameTrajectory) {
  const sim::SimulationConfig c = short_run();
  mapping::Mapper mapper;
  sim::SimulationSink sink;
  sink.on_scan = [&](const Scan& s) { mapper.add_scan(s); };
  sink.on_pressure = [&](const PressureSample& p) { mapper.add_pressure(p); };
  sim::simulate(sim::building_preset("building1"), c, sink);
  const std::vector<StampedPose> memory = mapper.finish().folder.trajectory;

  const fs::path out = work_dir() / "short-map";
  const auto r =
      test::run_cli("map -q --bag " + short_bag("short", true).string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::vector<StampedPose> bag = io::read_tum((out / "trajectory.tum").string()).poses();
  ASSERT_EQ(bag.size(), memory.size());
  for (std::size_t i = 0; i < bag.size(); ++i) {
    EXPECT_NEAR(bag[i].stamp, memory[i].stamp, 1e-6);
    EXPECT_LT((bag[i].position - memory[i].position).norm(), 1e-4) << i;
  }
}

TEST(MapCli, BadInputGetsOneLineAndLosesNothing) {
  const fs::path bag = short_bag("bad", true);
  // No scans on the topic asked for.
  const auto no_scans = test::run_cli("map --bag " + bag.string() + " --scan-topic /none --out " +
                                      (work_dir() / "none").string());
  EXPECT_EQ(no_scans.code, 2);
  EXPECT_NE(no_scans.out.find("no messages on /none"), std::string::npos) << no_scans.out;
  EXPECT_EQ(std::count(no_scans.out.begin(), no_scans.out.end(), '\n'), 1) << no_scans.out;
  EXPECT_FALSE(fs::exists(work_dir() / "none"));

  // An existing folder is refused without --force and left alone.
  const fs::path taken = work_dir() / "taken";
  fs::create_directories(taken);
  std::ofstream(taken / "notes.txt") << "mine\n";
  const auto refused = test::run_cli("map --bag " + bag.string() + " --out " + taken.string());
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.out.find("--force"), std::string::npos) << refused.out;
  EXPECT_EQ(std::count(refused.out.begin(), refused.out.end(), '\n'), 1) << refused.out;
  EXPECT_FALSE(fs::exists(taken / "map.pcd"));
  const auto forced =
      test::run_cli("map -q --force --bag " + bag.string() + " --out " + taken.string());
  EXPECT_EQ(forced.code, 0) << forced.out;
  EXPECT_TRUE(fs::exists(taken / "notes.txt"));
  // --out naming the bag itself.
  EXPECT_EQ(test::run_cli("map --bag " + bag.string() + " --out " + bag.string()).code, 2);
  EXPECT_TRUE(fs::exists(bag));
}

TEST(MapCli, NoPressureMapsWithTheLidarAloneAndSaysSo) {
  const fs::path bag = short_bag("no-pressure", false);
  const fs::path out = work_dir() / "lidar-only";
  const auto r = test::run_cli("map -q --bag " + bag.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("no messages on /pressure"), std::string::npos) << r.out;
  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_FALSE(summary["used_pressure"].get<bool>());
  ASSERT_FALSE(summary["warnings"].empty());
  EXPECT_NE(summary["warnings"][0].get<std::string>().find("LiDAR alone"), std::string::npos);
}

TEST(MapCli, AnInterruptedRunWritesWhatWasMapped) {
  const fs::path out = work_dir() / "interrupted";
  const std::string bag = tour().bag().string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    execl(MUNES_CLI, MUNES_CLI, "map", "-q", "--bag", bag.c_str(), "--out", out.c_str(), nullptr);
    _exit(127);
  }
  // Long enough to have mapped some scans, well short of the whole tour.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the run finished before the signal";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_GT(summary["scans"].get<int>(), 0);
  EXPECT_EQ(io::read_tum((out / "trajectory.tum").string()).poses().size(),
            summary["scans"].get<std::size_t>());
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_NE(entry.path().extension(), ".part") << entry.path();
}

TEST(MapCli, APressureGapIsBridgedAndCounted) {
  const fs::path bag = short_bag("gap", true, {}, 6.0);  // 4 s without the barometer
  const fs::path out = work_dir() / "gap-map";
  const auto r = test::run_cli("map -q --bag " + bag.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 gaps in the pressure stream were bridged"), std::string::npos) << r.out;
  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["pressure_gaps"].get<int>(), 1);
  EXPECT_TRUE(summary["used_pressure"].get<bool>());
  EXPECT_EQ(io::read_map_folder(out.string()).floors.size(), 1u);  // no floor change made up
}

TEST(MapCli, AnUnreadableMessageIsSkippedAndCounted) {
  // A pressure message where a scan belongs cannot be read as a PointCloud2.
  const fs::path bag = short_bag("foreign", true, [](io::BagWriter& w) {
    w.write_pressure("/velodyne_points", {1700000020.0, 101325.0, 0.0});
  });
  const fs::path out = work_dir() / "foreign-map";
  const auto r = test::run_cli("map -q --bag " + bag.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 corrupt or unreadable messages skipped"), std::string::npos) << r.out;
  EXPECT_EQ(read_json(out / "summary.json")["skipped_messages"].get<int>(), 1);
}

}  // namespace

TEST(MapCli, LoopsAreOnByDefaultAndOnlyTrueOnesAccepted) {
  // The shared tour's map was made with the defaults: loops on.
  std::ifstream in(tour().map() / "loops.json");
  ASSERT_TRUE(in) << "no loops.json with the defaults";
  const nlohmann::json loops = nlohmann::json::parse(in);
  EXPECT_EQ(loops["format"], "munes.loops/2");
  const Trajectory truth(io::read_tum(tour().groundtruth().string()));
  int accepted = 0;
  for (const auto& l : loops["loops"]) {
    const std::string source = l["source"].get<std::string>();
    EXPECT_TRUE(source == "position" || source == "scan_context") << l.dump();
    EXPECT_GT(l["search_radius_m"].get<double>(), 0.0) << l.dump();
    if (!l["accepted"].get<bool>()) continue;
    ++accepted;
    const Eigen::Vector3d a = truth.pose_at(l["t_query_s"].get<double>()).position;
    const Eigen::Vector3d b = truth.pose_at(l["t_match_s"].get<double>()).position;
    EXPECT_LT((a - b).head<2>().norm(), 2.0) << l.dump();  // a return to the same place
    EXPECT_LT(std::abs(a.z() - b.z()), 1.0) << l.dump();   // on the same floor
  }
  EXPECT_GT(accepted, 5);  // building1's tour walks its floors twice
  const nlohmann::json summary = read_json(tour().map() / "summary.json");
  EXPECT_TRUE(summary["loops"]["enabled"].get<bool>());
  EXPECT_EQ(summary["loops"]["accepted"].get<int>(), accepted);

  // --no-loops: none searched, and the loops leave the map at least as close
  // to the truth as without them.
  const fs::path out = work_dir() / "map_no_loops";
  const auto r =
      test::run_cli("map -q --no-loops --bag " + tour().bag().string() + " --out " + out.string() +
                    " --start-floor 1 --initial-pose " + test::initial_pose(tour().groundtruth()));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(out / "loops.json"));
  EXPECT_FALSE(read_json(out / "summary.json")["loops"]["enabled"].get<bool>());
  const auto ate = [&](const fs::path& map) {
    const auto e = test::run_cli("eval traj --json --gt " + tour().groundtruth().string() +
                                 " --est " + (map / "trajectory.tum").string());
    return nlohmann::json::parse(e.out)["ate"]["rmse_m"].get<double>();
  };
  EXPECT_LE(ate(tour().map()), ate(out) + 0.005);
}
