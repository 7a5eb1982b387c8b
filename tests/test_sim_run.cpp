// Ground truth consistent with the building, barometer model, and the
// `munes simulate` / `munes bag info` commands end to end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "munes/baro/pressure_altitude.hpp"
#include "munes/core/error.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/tum.hpp"
#include "munes/sim/barometer.hpp"
#include "munes/sim/scenario.hpp"
#include "support/run_cli.hpp"

using namespace munes;
using namespace munes::sim;
namespace fs = std::filesystem;

namespace {

bool blocks_walking(SolidKind k) {
  return k == SolidKind::Wall || k == SolidKind::StairWall || k == SolidKind::ShaftWall ||
         k == SolidKind::Clutter;
}

struct Case {
  const char* building;
  const char* scenario;
};

}  // namespace

class GroundTruth : public ::testing::TestWithParam<Case> {};

TEST_P(GroundTruth, TransitionsChangeAltitudeByStoreysAndNoWallIsCrossed) {
  const BuildingSpec spec = building_preset(GetParam().building);
  const BuildingGeometry geo = build_geometry(spec);
  for (std::uint64_t seed : {1u, 2u}) {
    const Motion m = plan_scenario(spec, geo, GetParam().scenario, seed);
    ASSERT_GT(m.duration, 20.0);
    int transitions = 0;
    for (const MotionSegment& s : m.segments) {
      const double z0 = m.base.pose_at(s.t_start).position.z();
      const double z1 = m.base.pose_at(s.t_end).position.z();
      if (s.kind == "floor") {
        EXPECT_NEAR(z0, spec.floor_z(s.floor), 0.01);
        EXPECT_NEAR(z1, spec.floor_z(s.floor), 0.01);
        continue;
      }
      ++transitions;
      EXPECT_NEAR(z1 - z0, spec.floor_z(s.to_floor) - spec.floor_z(s.from_floor), 0.01)
          << s.kind << " " << s.from_floor << "->" << s.to_floor;
    }
    if (std::string(GetParam().scenario) != "same-floor") EXPECT_GE(transitions, 1);
    // The robot centre never enters a wall, a pillar or furniture.
    for (const StampedPose& p : m.base.poses()) {
      const Eigen::Vector3d probe = p.position + Eigen::Vector3d(0, 0, 0.3);
      for (const Box& b : geo.solids)
        if (blocks_walking(b.kind)) ASSERT_FALSE(b.contains(probe)) << "at t=" << p.stamp;
    }
    // Time only moves forward and speeds stay physical.
    const auto& poses = m.base.poses();
    for (size_t i = 1; i < poses.size(); ++i) {
      const double dt = poses[i].stamp - poses[i - 1].stamp;
      ASSERT_GT(dt, 0);
      EXPECT_LT((poses[i].position - poses[i - 1].position).norm() / dt, 1.8);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, GroundTruth,
                         ::testing::Values(Case{"building1", "stairs"},
                                           Case{"building1", "elevator"},
                                           Case{"building1", "same-floor"},
                                           Case{"building1", "tour"}, Case{"tower5", "elevator"},
                                           Case{"campus", "stairs"}, Case{"campus", "elevator"}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = std::string(i.param.building) + "_" + i.param.scenario;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(GroundTruth, TourVisitsEveryFloorAndUsesStairsAndElevators) {
  for (const char* name : {"building1", "tower5"}) {
    const BuildingSpec spec = building_preset(name);
    const Motion m = plan_scenario(spec, build_geometry(spec), "tour", 3);
    std::map<int, int> visits;
    bool stairs = false, elevator = false;
    for (const auto& s : m.segments) {
      if (s.kind == "floor") visits[s.floor]++;
      stairs |= s.kind == "stairs";
      elevator |= s.kind == "elevator";
    }
    EXPECT_TRUE(stairs && elevator) << name;
    for (int f = spec.lowest_floor; f <= spec.highest_floor(); ++f) {
      // The top floor is passed once (with a revisit of a place within it).
      EXPECT_GE(visits[f], f == spec.highest_floor() ? 1 : 2) << name << " floor " << f;
    }
  }
}

TEST(Barometer, CleanPressureInvertsEquationOne) {
  BarometerConfig c;
  c.clean = true;
  c.white_sigma_pa = 0;
  c.correlated_sigma_pa = 0;
  c.quantization_pa = 0;
  BarometerInput in;
  in.altitude_at = [](double t) { return t < 10 ? 0.0 : 3.64; };
  const auto samples = simulate_barometer(c, in, 0, 20, 1);
  ASSERT_EQ(samples.size(), 1001u);  // 50 Hz over 20 s, both ends
  EXPECT_NEAR(baro::altitude_from_pressure(samples.front().pressure_pa, c.reference_pa), 0.0, 1e-6);
  EXPECT_NEAR(baro::altitude_from_pressure(samples.back().pressure_pa, c.reference_pa), 3.64, 1e-3);
}

TEST(Barometer, NoiseDriftAndZonesAreThere) {
  BarometerConfig c;  // defaults: realistic
  BarometerInput in;
  in.altitude_at = [](double) { return 0.0; };
  in.zone_at = [](double t) { return t > 600 ? PressureZone::Stairwell : PressureZone::Open; };
  const auto s = simulate_barometer(c, in, 0, 1200, 5);
  // White noise: sample-to-sample differences about sqrt(2) * 2.5 Pa.
  double sq = 0;
  for (size_t i = 1; i < 5000; ++i) sq += std::pow(s[i].pressure_pa - s[i - 1].pressure_pa, 2);
  const double sd = std::sqrt(sq / 4999) / std::sqrt(2.0);
  EXPECT_GT(sd, 2.0);
  EXPECT_LT(sd, 3.5);
  // Weather drift over 10 minutes: at least a few Pa (0.5 to 1.5 hPa/h).
  auto mean = [&](double t0, double t1) {
    double a = 0;
    int n = 0;
    for (const auto& p : s)
      if (p.stamp >= t0 && p.stamp < t1) a += p.pressure_pa, ++n;
    return a / n;
  };
  EXPECT_GT(std::abs(mean(540, 600) - mean(0, 60)), 4.0);
  // The stairwell is pressurised: about +10..30 Pa after entering.
  const double jump = mean(620, 640) - mean(580, 600);
  EXPECT_GT(jump, 5.0);
  EXPECT_LT(jump, 40.0);
  EXPECT_DOUBLE_EQ(s[0].variance, 2.5 * 2.5 + 0.8 * 0.8);
}

namespace {

int run(const std::string& args, std::string* output = nullptr) {
  const test::CliRun r = test::run_cli(args);
  if (output) *output = r.out;
  return r.code;
}

}  // namespace

TEST(SimulateCli, WritesBagGroundTruthSegmentsAndSpec) {
  const fs::path out = fs::temp_directory_path() / "munes_sim_cli";
  fs::remove_all(out);
  std::string text;
  ASSERT_EQ(run("simulate --scenario elevator --building building1 --seed 4 --duration 40 "
                "--azimuth-step 2 -q --out " +
                    out.string(),
                &text),
            0)
      << text;
  for (const char* f : {"run.bag", "groundtruth.tum", "segments.json", "building.yaml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const io::BagInfo info = io::read_bag_info((out / "run.bag").string());
  ASSERT_EQ(info.topics.size(), 2u);
  EXPECT_EQ(info.topics[0].topic, "/pressure");
  EXPECT_EQ(info.topics[0].count, 2001u);
  EXPECT_EQ(info.topics[1].topic, "/velodyne_points");
  EXPECT_EQ(info.topics[1].count, 400u);
  EXPECT_NEAR(info.topics[1].rate_hz(), 10.0, 1e-6);
  // Ground truth at 200 Hz over the same span, stamped like the bag.
  const Trajectory gt = io::read_tum((out / "groundtruth.tum").string());
  EXPECT_EQ(gt.poses().size(), 8001u);
  EXPECT_NEAR(gt.start_time(), info.start, 1e-6);
  std::ifstream js(out / "segments.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["building"], "building1");
  EXPECT_FALSE(j["segments"].empty());
  // The spec it wrote reads back; a map folder inside the recording's is
  // written with it.
  std::string spec_text;
  ASSERT_EQ(run("simulate --scenario same-floor --building " + (out / "building.yaml").string() +
                    " --duration 2 --azimuth-step 4 -q --out " + (out / "again").string() +
                    " --map-out " + (out / "again" / "truth").string(),
                &spec_text),
            0)
      << spec_text;
  EXPECT_TRUE(fs::exists(out / "again" / "segments.json"));
  EXPECT_TRUE(fs::exists(out / "again" / "truth" / "map.pcd"));
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_NE(e.path().filename().string()[0], '.') << "a staging folder left: " << e.path();
  ASSERT_EQ(run("bag info " + (out / "run.bag").string(), &text), 0);
  EXPECT_NE(text.find("sensor_msgs/PointCloud2"), std::string::npos);
  ASSERT_EQ(run("bag info --json " + (out / "run.bag").string(), &text), 0);
  EXPECT_NE(text.find("\"format\": \"munes.bag_info/1\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"start_s\""), std::string::npos) << text;
}

TEST(SimulateCli, BadInputGetsOneLineAndNonZeroExit) {
  std::string text;
  EXPECT_EQ(run("simulate --building castle --out /tmp/munes_x", &text), 2);
  EXPECT_NE(text.find("unknown building preset 'castle' (presets: building1, tower5, campus"),
            std::string::npos)
      << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_EQ(run("simulate --scenario dance --out /tmp/munes_x", &text), 2);
  EXPECT_NE(text.find("unknown scenario 'dance'"), std::string::npos) << text;
  const fs::path bad = fs::temp_directory_path() / "munes_bad_spec.yaml";
  std::ofstream(bad) << "name: bad\nfloors: {count: 2, height: 3.0}\nfootprint: [0, 0, 10, 10]\n"
                        "elevators:\n  - {center: [50, 5]}\n";
  EXPECT_EQ(run("simulate --building " + bad.string() + " --out /tmp/munes_x", &text), 2);
  EXPECT_NE(text.find("'elevators[0].center'"), std::string::npos) << text;
  EXPECT_EQ(run("simulate --building building1 --out /proc/munes_cannot", &text), 2);
  EXPECT_NE(text.find("output folder"), std::string::npos) << text;
  EXPECT_EQ(run("bag info /nonexistent.bag", &text), 2);
  EXPECT_NE(text.find("does not exist"), std::string::npos) << text;
  const fs::path junk = fs::temp_directory_path() / "munes_junk.bag";
  std::ofstream(junk) << "#ROSBAG V2.0\ngarbage";
  EXPECT_EQ(run("bag info " + junk.string(), &text), 2);
  EXPECT_NE(text.find("no record after its '#ROSBAG V2.0' line"), std::string::npos) << text;
  EXPECT_EQ(run("--version", &text), 0);
  EXPECT_NE(text.find("munes 0."), std::string::npos);
}

// A run that fails at its end (here: the map folder's map.pcd is a folder)
// leaves no folder, and an earlier run's folder as it was: each folder is
// written under a hidden name and put in place when all of it is written.
TEST(SimulateCli, AFailedRunLeavesNothingAndAnEarlierRunAsItWas) {
  const fs::path dir =
      fs::temp_directory_path() / ("munes_sim_failed_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "truth" / "map.pcd");
  const std::string args =
      "simulate -q --scenario same-floor --duration 2 --azimuth-step 4 --map-out " +
      (dir / "truth").string() + " --out ";
  auto entries = [](const fs::path& p) {
    return std::distance(fs::directory_iterator(p), fs::directory_iterator());
  };
  std::string text;
  EXPECT_EQ(run(args + (dir / "new" / "run").string(), &text), 2) << text;
  EXPECT_NE(text.find("map.pcd': a folder of that name is there"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir / "new")) << "the parent folder made for it is removed too";
  fs::create_directories(dir / "old");
  std::ofstream(dir / "old" / "run.bag") << "an earlier run";
  EXPECT_EQ(run(args + (dir / "old").string(), &text), 2) << text;
  std::ifstream bag(dir / "old" / "run.bag");
  const std::string earlier(std::istreambuf_iterator<char>(bag), {});
  EXPECT_TRUE(earlier == "an earlier run") << "run.bag replaced: " << earlier.size() << " bytes";
  EXPECT_EQ(entries(dir / "old"), 1);
  EXPECT_EQ(entries(dir / "truth"), 1);
  EXPECT_EQ(entries(dir), 2) << "a staging folder left";
  fs::remove_all(dir);
}

TEST(Route, StepsAreFollowedInOrder) {
  const BuildingSpec spec = building_preset("building1");
  const BuildingGeometry geo = build_geometry(spec);
  const RouteSpec r = parse_route_yaml(
      "start: {floor: 1, x: 30.0, y: 8.0, yaw_deg: 180}\n"
      "steps:\n"
      "  - walk: [15.0, 8.0]\n"
      "  - pause: 3\n"
      "  - stairs: {to: 2}\n"
      "  - walk: [20.0, 8.5]\n"
      "  - elevator: {to: 1, via: E0}\n"
      "  - walk: [5.5, 4.5]\n");
  const Motion m = plan_route(spec, geo, r);
  std::vector<std::string> kinds;
  for (const auto& s : m.segments) kinds.push_back(s.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{"floor", "stairs", "floor", "elevator", "floor"}));
  const StampedPose end = m.base.poses().back();
  EXPECT_NEAR(end.position.x(), 5.5, 1e-6);
  EXPECT_NEAR(end.position.y(), 4.5, 1e-6);
  EXPECT_NEAR(end.position.z(), spec.floor_z(1), 1e-6);
}

TEST(Route, BadRoutesNameTheStep) {
  const BuildingSpec spec = building_preset("building1");
  const BuildingGeometry geo = build_geometry(spec);
  auto error = [&](const std::string& yaml) -> std::string {
    try {
      plan_route(spec, geo, parse_route_yaml(yaml, "test"));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string start = "start: {floor: 1, x: 30.0, y: 8.0}\nsteps:\n";
  EXPECT_NE(error(start + "  - walk: [7.2, 3.0]\n").find("route step 0: cannot walk"),
            std::string::npos);
  EXPECT_NE(error(start + "  - stairs: {to: 3}\n").find("route step 0: no stairs"),
            std::string::npos);
  EXPECT_NE(error(start + "  - elevator: {to: 2, via: E9}\n").find("no elevator named 'E9'"),
            std::string::npos);
  EXPECT_NE(error(start + "  - fly: 2\n").find("'steps[0]'"), std::string::npos);
  EXPECT_NE(error("steps:\n  - pause: 1\n").find("'start'"), std::string::npos);
}
