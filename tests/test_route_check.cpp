// `munes eval routes` (issues 33 and 35): the places a recording stood on,
// the routes between them on a map against the building's spec, and one
// clear line for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "munes/core/error.hpp"
#include "munes/eval/route_check.hpp"
#include "munes/io/tum.hpp"
#include "munes/sim/building.hpp"
#include "munes/voxel/building_raster.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"

namespace {

using namespace munes;
namespace fs = std::filesystem;

const fs::path& work_dir() { return test::scratch_dir("test_route_check"); }

// A short stairs run of building1 (floor 2 down to 1) and the map folder at
// its true poses, made once per test process.
const fs::path& stairs_run() {
  static const fs::path dir = [] {
    const fs::path d = work_dir() / "stairs";
    const test::CliRun r = test::run_cli(
        "simulate --scenario stairs --building building1 --seed 1 "
        "--azimuth-step 0.8 -q --out " +
        d.string() + " --map-out " + (d / "map").string());
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }();
  return dir;
}

StampedPose pose_at(double t, double x, double y) {
  StampedPose p;
  p.stamp = t;
  p.position = {x, y, 0.75};
  return p;
}

// Stands still for `seconds` at (x, y), sampled at 10 Hz.
void stand(std::vector<StampedPose>& poses, double seconds, double x, double y) {
  const double t0 = poses.empty() ? 0 : poses.back().stamp + 0.1;
  for (double t = 0; t <= seconds + 1e-9; t += 0.1) poses.push_back(pose_at(t0 + t, x, y));
}

// Walks at 1 m/s in a straight line to (x, y).
void walk(std::vector<StampedPose>& poses, double x, double y) {
  const Eigen::Vector2d a = poses.back().position.head<2>(), b(x, y);
  const int steps = static_cast<int>(std::ceil((b - a).norm() / 0.1));
  const double t0 = poses.back().stamp;
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
    poses.push_back(pose_at(t0 + 0.1 * k, p.x(), p.y()));
  }
}

// A stay's place is a sample of where it stood; a path's, one of its points
// kept about every 0.25 m. A stay's length counts the samples within the
// still radius on either side.
bool has_place(const std::vector<eval::RoutePlace>& places, int floor, double x, double y,
               double stay_s) {
  const double tolerance_m = stay_s > 0 ? 0.01 : 0.35;
  for (const eval::RoutePlace& p : places)
    if (p.floor == floor && std::hypot(p.x_m - x, p.y_m - y) < tolerance_m &&
        (stay_s > 0 ? std::abs(p.stay_s - stay_s) < 0.3 : p.stay_s == 0))
      return true;
  return false;
}

}  // namespace

TEST(RouteCheck, PlacesAreTheLongestStaysApartThenTheFarthestOfThePath) {
  std::vector<StampedPose> poses;
  stand(poses, 5, 0, 0);  // floor 1
  walk(poses, 10, 0);
  stand(poses, 2, 10, 0);
  walk(poses, 11, 0);
  stand(poses, 3, 11, 0);  // longer than the stay 1 m before it, which is too close
  walk(poses, 11, 10);
  const double floor1_end = poses.back().stamp;
  stand(poses, 20, 11, 10);  // in a floor change: no place
  const double floor2_start = poses.back().stamp;
  walk(poses, 31, 10);  // floor 2: no stay at all
  const std::vector<eval::FloorStretch> stretches{{1, 0, floor1_end},
                                                  {2, floor2_start, poses.back().stamp}};
  eval::PlaceRule rule;
  rule.per_floor = 3;
  const auto places = eval::choose_places(Trajectory(poses), stretches, rule);
  ASSERT_EQ(places.size(), 6u);
  EXPECT_TRUE(has_place(places, 1, 0, 0, 5));
  EXPECT_TRUE(has_place(places, 1, 11, 0, 3));
  EXPECT_TRUE(has_place(places, 1, 11, 10, 0));  // the path's farthest from both
  EXPECT_TRUE(has_place(places, 2, 21, 10, 0));  // the middle of the path, then its ends
  EXPECT_TRUE(has_place(places, 2, 11, 10, 0));
  EXPECT_TRUE(has_place(places, 2, 31, 10, 0));
  for (std::size_t i = 0; i < places.size(); ++i)
    for (std::size_t j = i + 1; j < places.size(); ++j)
      if (places[i].floor == places[j].floor)
        EXPECT_GE(std::hypot(places[i].x_m - places[j].x_m, places[i].y_m - places[j].y_m), 2.0);
  rule.per_floor = 0;
  EXPECT_THROW(eval::choose_places(Trajectory(poses), stretches, rule), InputError);
}

TEST(RouteCheck, TheSpecAgainstItselfIsTheBuildingsBestOnEveryRoute) {
  const fs::path run = stairs_run();
  const sim::BuildingSpec spec = sim::building_from_name_or_file((run / "building.yaml").string());
  const voxel::NavigationMap building = voxel::rasterize_building(spec);
  const auto places =
      eval::choose_places(io::read_tum((run / "groundtruth.tum").string()),
                          eval::read_floor_stretches((run / "segments.json").string()));
  ASSERT_EQ(places.size(), 8u);  // 4 on each of the run's two floors
  const eval::RouteCheck c = eval::check_routes(building, {{"spec", &building}}, places);
  EXPECT_EQ(c.left_out, 0);
  EXPECT_EQ(c.building_places_off_map, 0);
  ASSERT_EQ(c.cases.size(), 4u * 4u * 2u * 4u);  // 4 x 4 places, both ways, 4 variants
  ASSERT_EQ(c.maps.size(), 1u);
  const eval::MapRoutes& m = c.maps[0];
  EXPECT_EQ(m.found, static_cast<int>(c.cases.size()));
  EXPECT_EQ(m.within, static_cast<int>(c.cases.size()));
  EXPECT_EQ(m.worst_ratio, 1.0);
  EXPECT_EQ(m.best_ratio, 1.0);
  std::set<std::string> means;
  for (const auto& [key, count] : m.means) {
    EXPECT_EQ(key.first, key.second);
    means.insert(key.first);
  }
  // Both means are exercised: no-stairs rides, and some pair walks the stairs.
  EXPECT_TRUE(means.count("elevator"));
  EXPECT_TRUE(means.count("stairs"));
  for (std::size_t i = 0; i < c.cases.size(); ++i)
    if (c.cases[i].variant == eval::RouteVariant::kNoStairs)
      EXPECT_EQ(c.building[i].means, "elevator");
}

TEST(RouteCheck, AMapFolderIsComparedAndARouteItLacksIsNotWithin) {
  const fs::path run = stairs_run();
  const test::CliRun r =
      test::run_shell(std::string(MUNES_CLI) + " eval routes --recording " + run.string() +
                      " --map " + (run / "map").string() + " --json 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "munes.route-check/1");
  EXPECT_EQ(j["places"].size(), 8u);
  const int planned = j["routes_planned"].get<int>();
  EXPECT_EQ(planned + j["routes_left_out"].get<int>(), 128);
  ASSERT_EQ(j["maps"].size(), 1u);
  const nlohmann::json& m = j["maps"][0];
  ASSERT_EQ(m["routes"].size(), static_cast<std::size_t>(planned));
  int found = 0, within = 0, no_stairs = 0, by_stairs = 0;
  double worst = 0;
  for (const nlohmann::json& route : m["routes"]) {
    ASSERT_TRUE(route["building"]["found"].get<bool>());
    if (route["map"]["found"].get<bool>()) {
      ++found;
      const double ratio = route["ratio"].get<double>();
      EXPECT_DOUBLE_EQ(
          ratio, route["map"]["time_s"].get<double>() / route["building"]["time_s"].get<double>());
      within += ratio <= 1.10;
      worst = std::max(worst, ratio);
      by_stairs += route["map"]["means"] == "stairs";
    }
    if (route["variant"] == "no-stairs") {
      // The run never rode the lift, so its map has none: no route without stairs.
      ++no_stairs;
      EXPECT_FALSE(route["map"]["found"].get<bool>()) << route;
      EXPECT_TRUE(route["ratio"].is_null());
    }
  }
  EXPECT_EQ(no_stairs, planned / 4);
  EXPECT_GT(by_stairs, 0) << "the map at the true poses joins the floors by the stairs";
  EXPECT_EQ(m["routes_found"].get<int>(), found);
  EXPECT_EQ(m["routes_within"].get<int>(), within);
  EXPECT_LE(within, planned - no_stairs);
  EXPECT_DOUBLE_EQ(m["worst_ratio"].get<double>(), worst);
  int means_total = 0;
  for (const nlohmann::json& e : m["means"]) means_total += e["routes"].get<int>();
  EXPECT_EQ(means_total, planned);

  const test::CliRun text =
      test::run_cli("eval routes --recording " + run.string() + " --map " + (run / "map").string());
  ASSERT_EQ(text.code, 0) << text.out;
  EXPECT_NE(text.out.find(std::to_string(within) + " within 1.10x"), std::string::npos) << text.out;
}

TEST(RouteCheck, BadInputIsOneLineWithCodeTwo) {
  const fs::path dir = work_dir() / "bad";
  const fs::path partial = dir / "partial", recording = dir / "recording";
  fs::create_directories(partial);
  fs::create_directories(recording);
  const std::string spec = sim::building_to_yaml(sim::building_preset("building1"));
  std::ofstream(partial / "building.yaml") << spec;
  std::ofstream(recording / "building.yaml") << spec;
  std::vector<StampedPose> poses;
  stand(poses, 2, 6.5, 8);
  stand(poses, 2, 6.5, 8);
  io::write_tum((partial / "groundtruth.tum").string(), poses);
  io::write_tum((recording / "groundtruth.tum").string(), poses);
  std::ofstream(recording / "segments.json")
      << R"({"segments": [{"kind": "floor", "floor": 1, "t_start_s": 0, "t_end_s": 2},)"
      << R"( {"kind": "floor", "floor": 2, "t_start_s": 2.1, "t_end_s": 4.1}]})";
  const std::string rec = recording.string();
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"--recording " + (dir / "none").string() + " --map " + rec,
       "recording '" + (dir / "none").string() + "' is not a folder (munes simulate --out)"},
      {"--recording " + partial.string() + " --map " + rec,
       "recording folder: '" + (partial / "segments.json").string() + "' does not exist"},
      {"--recording " + rec + " --map " + (dir / "none").string(),
       "map folder '" + (dir / "none").string() + "' does not exist"},
      {"--recording " + rec + " --map " + rec,
       "map folder '" + rec +
           "' has no map.pcd (munes map or munes simulate --map-out writes one)"},
      {"--recording " + rec + " --map " + rec + " --places 0", "--places must be at least 1"},
  };
  for (const Case& c : cases) {
    const test::CliRun r = test::run_cli("eval routes " + c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_EQ(r.out, "munes: error: " + c.message + "\n") << c.args;
  }
}

TEST(RouteCheck, EvalMapChecksTheRoutesOfEachRunsMap) {
  // A ride between building1's two floors: its map knows the lift it rode
  // (both floors' doors), so every route between the places it stood on
  // takes that lift about as fast as the building's.
  const test::CliRun r = test::run_cli(
      "eval map -q --json --routes --buildings building1 --scenarios elevator --seeds 1 "
      "--azimuth-step 2");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json routes = nlohmann::json::parse(r.out)["runs"][0]["routes"];
  const int planned = routes["routes_planned"].get<int>();
  EXPECT_GT(planned, 0);
  EXPECT_EQ(planned % 8, 0) << "pairs on two floors, both ways, four variants";
  EXPECT_EQ(routes["routes_found"].get<int>(), planned);
  EXPECT_EQ(routes["routes_within"].get<int>(), planned);
  EXPECT_LE(routes["worst_ratio"].get<double>(), 1.10);
  EXPECT_GE(routes["best_ratio"].get<double>(), 0.98);
  EXPECT_NE(routes["worst"].get<std::string>().find("map elevator"), std::string::npos) << routes;
  EXPECT_TRUE(routes["error"].is_null());
}
