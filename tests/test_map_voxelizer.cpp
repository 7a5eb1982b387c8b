// The navigation map of a map folder, built from building1's simulated tour
// at the true poses, against the building spec it was scanned in.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <queue>

#include "munes/io/map_folder.hpp"
#include "munes/planning/nav_graph.hpp"
#include "munes/planning/planner.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/voxel/building_raster.hpp"
#include "munes/voxel/map_voxelizer.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"
#include "support/tour_run.hpp"

namespace {

using namespace munes;
namespace fs = std::filesystem;

const sim::BuildingSpec& building1() {
  static const sim::BuildingSpec spec = sim::building_preset("building1");
  return spec;
}

// building1's tour, floors 1 -> 2 -> 1 by stairs and elevator: the
// simulator's ground-truth map folder (support/tour_run.hpp).
std::string tour_folder() { return munes::test::tour_run().truth().string(); }

const io::MapFolder& tour_map() {
  static const io::MapFolder folder = io::read_map_folder(tour_folder());
  return folder;
}

const voxel::NavigationMap& tour_navigation() {
  static const voxel::NavigationMap map = voxel::voxelize_map_folder(tour_map());
  return map;
}

double feet_distance_to_trajectory(const io::MapFolder& folder, const Eigen::Vector3d& p) {
  double best = 1e9;
  for (const StampedPose& k : folder.trajectory)
    if (std::abs(k.position.z() - 0.75 - p.z()) < 0.3)
      best = std::min(best, (k.position.head<2>() - p.head<2>()).norm());
  return best;
}

}  // namespace

TEST(MapVoxelizer, FloorsOneAndTwoAtTheirLevels) {
  const voxel::NavigationMap& map = tour_navigation();
  ASSERT_EQ(map.floor_count(), 2);
  EXPECT_EQ(map.lowest_floor(), 1);
  // building1's floors are 3.64 m apart: 7 voxels of 0.52 m, as the rasteriser makes them.
  EXPECT_NEAR(map.voxel_size().z, 0.52, 1e-3);
  EXPECT_EQ(map.floor_z(0), 7);
  EXPECT_EQ(map.floor_z(1), 14);
  int per_floor[2] = {0, 0};
  for (const voxel::Voxel& v : map.voxels())
    if (v.kind == voxel::VoxelKind::kFloor) ++per_floor[v.floor];
  EXPECT_GT(per_floor[0], 500);
  EXPECT_GT(per_floor[1], 500);
}

TEST(MapVoxelizer, CorridorsSeenAreFreeAndNothingIsInsideAWall) {
  const voxel::NavigationMap& map = tour_navigation();
  const voxel::NavigationMap raster = voxel::rasterize_building(building1());
  ASSERT_NEAR(raster.voxel_size().z, map.voxel_size().z, 1e-3);  // same voxel levels
  // Corridor voxels of the spec within 3 m of where the robot walked on that floor.
  const sim::Rect corridor = building1().spaces.front().rect;
  int seen = 0, present = 0;
  for (const voxel::Voxel& v : raster.voxels()) {
    if (v.kind != voxel::VoxelKind::kFloor) continue;
    const Eigen::Vector3d p = raster.position(v.index);
    if (!corridor.contains(p.head<2>())) continue;
    if (feet_distance_to_trajectory(tour_map(), p) > 3.0) continue;
    ++seen;
    present += map.contains(v.index);
  }
  ASSERT_GT(seen, 100);
  EXPECT_GE(present, 0.9 * seen) << present << " of " << seen;
  // No floor or stairs voxel centre lies in a wall at standing height.
  const sim::BuildingGeometry geometry = sim::build_geometry(building1());
  int inside = 0;
  for (const voxel::Voxel& v : map.voxels()) {
    if (v.kind == voxel::VoxelKind::kElevator) continue;
    const Eigen::Vector3d p = map.position(v.index) + Eigen::Vector3d(0, 0, 0.5);
    for (const sim::Box& b : geometry.solids) {
      const bool wall = b.kind == sim::SolidKind::Wall || b.kind == sim::SolidKind::ShaftWall ||
                        b.kind == sim::SolidKind::StairWall;
      if (wall && (p.array() > b.lo.array()).all() && (p.array() < b.hi.array()).all()) {
        ++inside;
        ADD_FAILURE() << "voxel " << v.index.x << "," << v.index.y << "," << v.index.z
                      << " lies in a wall";
      }
    }
  }
  EXPECT_EQ(inside, 0);
}

TEST(MapVoxelizer, StairsAloneConnectTheFloors) {
  const voxel::NavigationMap& map = tour_navigation();
  int stairs = 0;
  for (const voxel::Voxel& v : map.voxels()) stairs += v.kind == voxel::VoxelKind::kStairs;
  EXPECT_GT(stairs, 10);
  // Breadth-first over walking and stairs edges only (no rides).
  const planning::NavGraph graph(map, {});
  const int start = map.find(map.index_on_floor(0, 20.0, 8.0));
  ASSERT_GE(start, 0);
  std::vector<char> seen(graph.node_count(), 0);
  std::queue<int> open;
  open.push(start);
  seen[start] = 1;
  bool reached_floor2 = false;
  while (!open.empty()) {
    const int n = open.front();
    open.pop();
    if (!graph.is_exit(n) && map.voxel(n).kind == voxel::VoxelKind::kFloor &&
        map.voxel(n).floor == 1)
      reached_floor2 = true;
    for (const planning::Edge& e : graph.edges(n))
      if (e.mode != planning::MoveMode::kRide && !seen[e.to]) seen[e.to] = 1, open.push(e.to);
  }
  EXPECT_TRUE(reached_floor2);
}

namespace {

// The tour's folder moved `dx` along x, without its elevators: the same
// building on another phase of the voxel grid, stairs the only way up.
io::MapFolder shifted_without_lifts(double dx) {
  io::MapFolder f = tour_map();
  for (auto* cloud : {&f.map, &f.ground})
    for (io::MapPoint& p : *cloud) p.x += static_cast<float>(dx);
  for (auto* poses : {&f.trajectory, &f.keyframes})
    for (StampedPose& k : *poses) k.position.x() += dx;
  f.elevators.clear();
  return f;
}

}  // namespace

TEST(MapVoxelizer, TheFlightsStaySeparateWhateverTheGridsPhase) {
  // building1's stairwell: two flights side by side (x 1-2.3 and 2.3-3.6 m)
  // joined by a half landing at y 0.5-1.4. A voxel straddling the divide
  // let a route step from one flight to the other a level up, skipping the
  // landing, on some phases of the grid and not on others (loops that moved
  // the map by centimetres took the route from the lift to the stairs). Up
  // both flights and across the landing is at least 8 m: two runs of 3.0 m
  // and the landing's 1.35 m horizontally, 3.64 m up.
  // And on every phase, half a voxel's shift included, the flights connect
  // the floors (issue 35).
  int planned = 0;
  for (double dx = 0; dx < 0.499; dx += 0.05) {
    const voxel::NavigationMap map = voxel::voxelize_map_folder(shifted_without_lifts(dx));
    planning::Planner planner(map, {});
    planning::Leg leg;
    try {
      leg = planner.plan({1, 2.33 + dx, 6.9}, {2, 2.30 + dx, 6.9}, planner.map_cars());
    } catch (const planning::NoRouteError& e) {
      ADD_FAILURE() << "grid moved " << dx << " m: " << e.what();
      continue;
    }
    ++planned;
    double stairs = 0;
    for (const planning::Segment& s : leg.segments)
      if (s.mode == planning::MoveMode::kStairs) stairs += s.length_m;
    EXPECT_GE(stairs, 8.0) << "grid moved " << dx << " m";
  }
  EXPECT_EQ(planned, 10);
}

namespace {

// One floor of two rooms (x 0-5 and 5.2-10 m, y 0-5 m) parted by a wall
// with a 0.7 m door at y 2.15-2.85 m, walked through at a slant from (2, 0.5) to
// (8, 4.5), everything moved by `shift`.
io::MapFolder door_walked_at_a_slant(const Eigen::Vector2d& shift) {
  io::MapFolder f;
  f.floors.push_back({1, 0.0, 0.0, 10, 0.0});
  auto point = [&](double x, double y, double z, std::uint16_t ring) {
    return io::MapPoint{static_cast<float>(x + shift.x()),
                        static_cast<float>(y + shift.y()),
                        static_cast<float>(z),
                        0.f,
                        ring,
                        1};
  };
  for (double x = 0; x <= 10; x += 0.05)
    for (double y = 0; y <= 5; y += 0.05)
      if (x < 5.0 || x > 5.2 || (y > 2.15 && y < 2.85)) f.ground.push_back(point(x, y, 0, 2));
  for (double y = 0; y <= 5; y += 0.05)
    for (double z = 0.2; z <= 2.0; z += 0.1)
      if (y <= 2.15 || y >= 2.85)
        for (const double x : {5.0, 5.2}) f.map.push_back(point(x, y, z, 10));
  f.map.insert(f.map.end(), f.ground.begin(), f.ground.end());
  for (int k = 0; k <= 60; ++k) {
    StampedPose p;
    p.stamp = k * 0.1;
    p.position = Eigen::Vector3d(2 + 0.1 * k + shift.x(), 0.5 + 4.0 / 60 * k + shift.y(), 0.75);
    f.trajectory.push_back(p);
  }
  f.keyframes = f.trajectory;
  return f;
}

}  // namespace

TEST(MapVoxelizer, ADoorWalkedThroughAtASlantJoinsItsRoomsWhateverTheGridsPhase) {
  // The door is too narrow for the clearance but where the robot walked; the
  // walked cells must join the rooms as moves, not as lone diagonals.
  for (double dx = 0; dx < 0.5; dx += 0.1)
    for (double dy = 0; dy < 0.5; dy += 0.1) {
      const voxel::NavigationMap map =
          voxel::voxelize_map_folder(door_walked_at_a_slant(Eigen::Vector2d(dx, dy)));
      planning::Planner planner(map, {});
      EXPECT_NO_THROW(planner.plan({1, 1 + dx, 1 + dy}, {1, 9 + dx, 4 + dy}, planner.map_cars()))
          << "grid moved " << dx << ", " << dy << " m";
    }
}

TEST(MapVoxelizer, ElevatorE0ServesFloorsOneAndTwo) {
  const voxel::NavigationMap& map = tour_navigation();
  const int e = map.elevator_index("E0");
  ASSERT_GE(e, 0);
  const voxel::Elevator& elevator = map.elevators()[e];
  EXPECT_EQ(elevator.floors_served, (std::vector<int>{0, 1}));
  // building1's E0 car centre (12.3, 4.95) on the 0.5 m grid.
  EXPECT_EQ(elevator.x, 25);
  EXPECT_EQ(elevator.y, 10);
}

TEST(MapVoxelizer, PlanOnTheMapFolderMatchesTheBuildingSpec) {
  const std::string dir = tour_folder();
  for (const char* car : {"E0=1", "E0=2"}) {
    const std::string route =
        " --from 1:30,8 --to 2:6.5,8 --elevator " + std::string(car) + " --json";
    const auto on_map = test::run_cli("plan --map " + dir + route);
    const auto on_spec = test::run_cli("plan --building building1" + route);
    ASSERT_EQ(on_map.code, 0) << on_map.out;
    ASSERT_EQ(on_spec.code, 0) << on_spec.out;
    const auto a = nlohmann::json::parse(on_map.out), b = nlohmann::json::parse(on_spec.out);
    const double ta = a["total_time_s"], tb = b["total_time_s"];
    EXPECT_NEAR(ta, tb, 0.1 * tb) << car;
    auto modes = [](const nlohmann::json& j) {
      std::vector<std::string> m;
      for (const auto& s : j["legs"][0]["segments"]) m.push_back(s["mode"]);
      return m;
    };
    EXPECT_EQ(modes(a), modes(b)) << car;
  }
}

TEST(MapVoxelizer, MissingOrMalformedFolderIsOneLineNamingTheFile) {
  const fs::path bad = munes::test::scratch_dir("test_map_voxelizer") / "bad";
  fs::remove_all(bad);
  fs::create_directories(bad);
  for (const char* f : {"map.pcd", "ground.pcd", "trajectory.tum", "elevators.json", "floors.json"})
    fs::copy_file(fs::path(tour_folder()) / f, bad / f);
  std::ofstream(bad / "transitions.json") << "{\"transitions\": [{\"t_start_s\": ";
  const std::string route = " --from 1:30,8 --to 2:6.5,8";
  const auto malformed = test::run_cli("plan --map " + bad.string() + route);
  EXPECT_EQ(malformed.code, 2);
  EXPECT_NE(malformed.out.find((bad / "transitions.json").string()), std::string::npos)
      << malformed.out;
  EXPECT_EQ(std::count(malformed.out.begin(), malformed.out.end(), '\n'), 1) << malformed.out;

  // A record without a field names its file too.
  std::ofstream(bad / "transitions.json")
      << R"({"format": "munes.transitions/1", "transitions": [{"t_start_s": 1}]})";
  const auto incomplete = test::run_cli("plan --map " + bad.string() + route);
  EXPECT_EQ(incomplete.code, 2);
  EXPECT_NE(incomplete.out.find((bad / "transitions.json").string()), std::string::npos)
      << incomplete.out;

  const std::string missing = (fs::temp_directory_path() / "munes_no_such_map").string();
  const fs::path stops = bad / "stops.yaml";
  std::ofstream(stops) << "stops: [\"1:30,8\", \"2:6.5,8\"]\n";
  const auto absent = test::run_cli("tour --map " + missing + " --stops " + stops.string());
  EXPECT_EQ(absent.code, 2);
  EXPECT_EQ(absent.out.rfind("munes: error: ", 0), 0u) << absent.out;
  EXPECT_NE(absent.out.find(missing), std::string::npos) << absent.out;
  EXPECT_EQ(std::count(absent.out.begin(), absent.out.end(), '\n'), 1) << absent.out;
}
