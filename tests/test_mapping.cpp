// The multifloor map: the pose graph's barometer factors, elevators and
// stairs as objects, and whole simulated runs mapped in memory against the
// simulator's truth.
#include <gtest/gtest.h>

#include <cmath>

#include "munes/eval/mapping_evaluation.hpp"
#include "munes/mapping/graph_builder.hpp"
#include "munes/mapping/map_objects.hpp"
#include "munes/mapping/mapper.hpp"
#include "munes/mapping/wall_direction.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/raycast.hpp"
#include "support/still_scan.hpp"

namespace {

using namespace munes;
using transit::TransitionKind;

baro::Transition transition(double t0, double t1, int from, int to, double dz,
                            TransitionKind kind) {
  baro::Transition t;
  t.t_start = t0, t.t_end = t1;
  t.t_motion_start = t0 + 0.25 * (t1 - t0), t.t_motion_end = t0 + 0.75 * (t1 - t0);
  t.from_floor = from, t.to_floor = to;
  t.dz_m = dz;
  t.kind = kind;
  return t;
}

// A robot walking 1 m a keyframe along x, one scan a keyframe, that the
// odometry saw stay at z = 0.75 all along (it rides between t = 10 and 20).
struct StraightRun {
  std::vector<mapping::KeyframeRecord> keyframes;
  std::vector<mapping::ScanRecord> scans;
  explicit StraightRun(int n) {
    for (int i = 0; i < n; ++i) {
      mapping::ScanRecord s;
      s.stamp = i;
      s.odometry = Eigen::Translation3d(i, 0, 0.75) * Eigen::Isometry3d::Identity();
      s.information = 0.3 * Eigen::Matrix3d::Identity();
      scans.push_back(s);
      keyframes.push_back({s.stamp, s.odometry, static_cast<std::size_t>(i), {}});
    }
  }
};

TEST(GraphBuilder, ARidesDzEntersOnceAndLiftsTheFloorAboveByIt) {
  const StraightRun run(30);
  baro::FloorTrack track;
  track.start_floor = 1;
  track.transitions = {transition(10.5, 19.5, 1, 2, 3.64, TransitionKind::kElevator)};
  const auto places = mapping::place_keyframes(run.keyframes, track, 2.0);
  EXPECT_TRUE(places[5].on_floor);
  EXPECT_EQ(places[5].floor, 1);
  EXPECT_FALSE(places[15].on_floor);
  EXPECT_FALSE(places[21].on_floor);  // within the guard
  EXPECT_TRUE(places[25].on_floor);
  EXPECT_EQ(places[25].floor, 2);
  mapping::BuiltGraph built =
      mapping::build_graph(run.keyframes, run.scans, track, places, 0.75, true, {});
  EXPECT_EQ(built.graph.counts().altitude_difference, 1u);
  EXPECT_EQ(built.graph.counts().relative, 29u);
  built.graph.optimize();
  built.graph.optimize();  // a second optimisation adds nothing
  EXPECT_EQ(built.graph.counts().altitude_difference, 1u);
  const double f1 = built.graph.floor_altitude(built.floor_variable.at(1));
  const double f2 = built.graph.floor_altitude(built.floor_variable.at(2));
  EXPECT_NEAR(f2 - f1, 3.64, 1e-3);
  // z moved, x and heading did not.
  EXPECT_NEAR(built.graph.pose(29).translation().z() - built.graph.pose(0).translation().z(), 3.64,
              1e-3);
  EXPECT_NEAR(built.graph.pose(29).translation().x(), 29.0, 1e-6);
  EXPECT_NEAR(Eigen::AngleAxisd(built.graph.pose(29).linear()).angle(), 0.0, 1e-6);
  // Without the barometer the LiDAR's flat z stands: no floor change.
  mapping::BuiltGraph lidar =
      mapping::build_graph(run.keyframes, run.scans, track, places, 0.75, false, {});
  EXPECT_EQ(lidar.graph.counts().altitude_difference, 0u);
}

TEST(MapObjects, TwoRidesInOneShaftAreOneElevatorWithEveryFloorItServed) {
  mapping::RideObservation a, b, c;
  a.ride = {10, 20, 0, 1}, a.centre = {5.0, 2.0}, a.width_m = 1.6, a.depth_m = 1.4;
  b.ride = {50, 60, 1, -1}, b.centre = {5.2, 1.9}, b.width_m = 1.6, b.depth_m = 1.4;
  c.ride = {80, 90, 1, 2}, c.centre = {25.0, 2.0}, c.width_m = 1.6, c.depth_m = 1.4;
  const std::map<int, double> ground{{-1, -4.0}, {0, 0.0}, {1, 4.0}, {2, 8.0}};
  const std::vector<io::MapElevator> e = mapping::group_elevators({a, b, c}, ground, 0.75);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].rides.size(), 2u);
  EXPECT_EQ(e[0].floors_served, (std::vector<int>{-1, 0, 1}));
  EXPECT_EQ(e[0].floor_z, (std::vector<double>{-4.0, 0.0, 4.0}));
  EXPECT_DOUBLE_EQ(e[0].z_min, -4.0);
  EXPECT_DOUBLE_EQ(e[0].z_max, 4.0);
  EXPECT_EQ(e[1].floors_served, (std::vector<int>{1, 2}));
  EXPECT_NE(e[0].id, e[1].id);
}

TEST(MapObjects, ShaftColumnLeavesTheDoorSideOpen) {
  io::MapElevator e;
  e.x = 0, e.y = 0, e.width_m = 1.6, e.depth_m = 1.4;
  e.floors_served = {0, 1};
  e.floor_z = {0.0, 4.0};
  e.z_min = 0, e.z_max = 4.0;
  const std::map<int, double> ground{{0, 0.0}, {1, 4.0}};
  const auto column = mapping::shaft_column(e, {Eigen::Vector2d(0, 1)}, ground, 0.1, 2.4);
  ASSERT_FALSE(column.empty());
  for (const io::MapPoint& p : column) {
    if (p.y > 0.7 - 0.05)  // only the side walls' corner columns reach the door face
      EXPECT_NEAR(std::abs(p.x), 0.8, 1e-4) << "a point on the door (+y) face";
    EXPECT_GE(p.z, -1e-6);
    EXPECT_LE(p.z, 6.4 + 1e-6);
    EXPECT_EQ(p.floor, p.z < 4.0 - 1e-6 ? 0 : 1);
  }
}

TEST(MapObjects, CarFootprintFromTheWallsAround) {
  // A 1.6 x 1.4 m car turned 30 deg, the sensor 0.2 m off its centre.
  const double yaw = 30 * M_PI / 180;
  const Eigen::Isometry3d car =
      Eigen::Translation3d(0.2, -0.1, 0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  std::vector<sim::Box> walls;
  const double t = 0.1;
  for (const auto& [lo, hi] : std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>{
           {{-0.8 - t, -0.7, -1.2}, {-0.8, 0.7, 1.2}},
           {{0.8, -0.7, -1.2}, {0.8 + t, 0.7, 1.2}},
           {{-0.8, -0.7 - t, -1.2}, {0.8, -0.7, 1.2}},
           {{-0.8, 0.7, -1.2}, {0.8, 0.7 + t, 1.2}},
           {{-0.8, -0.7, -1.2 - t}, {0.8, 0.7, -1.2}},
           {{-0.8, -0.7, 1.2}, {0.8, 0.7, 1.2 + t}}}) {
    // Axis-aligned boxes in the car's frame: the caster sees them through the car's pose.
    walls.push_back({lo, hi});
  }
  const sim::RayCaster caster(walls);
  const Scan scan = test::still_scan(caster, car.inverse(), 0.01, 0.4, 1);
  mapping::CarFootprint f;
  ASSERT_TRUE(mapping::car_footprint(scan, 2.5, &f));
  // In the sensor's frame the car is at car's centre and yaw.
  const double size_a = std::max(f.width_m, f.depth_m), size_b = std::min(f.width_m, f.depth_m);
  EXPECT_NEAR(size_a, 1.6, 0.06);
  EXPECT_NEAR(size_b, 1.4, 0.06);
  EXPECT_NEAR((f.centre - Eigen::Vector2d(0.2, -0.1)).norm(), 0.0, 0.03);
  const double fold = std::fmod(f.yaw - yaw + 2 * M_PI, M_PI / 2);
  EXPECT_LT(std::min(fold, M_PI / 2 - fold), 2 * M_PI / 180);
}

// Whole runs, simulated in memory at a coarse azimuth (the eval uses 0.2 deg).
eval::MappingRunMetrics mapped(const std::string& building, const std::string& scenario,
                               std::uint64_t seed) {
  eval::MappingEvaluationOptions o;
  o.buildings = {building};
  o.scenarios = {scenario};
  o.seeds = 1;
  o.first_seed = seed;
  o.azimuth_step_deg = 1.0;
  return eval::evaluate_mapping(o).front();
}

TEST(Mapper, AnElevatorRunGetsItsStoreyFromTheBarometerAndNotWithoutIt) {
  const eval::MappingRunMetrics m = mapped("building1", "elevator", 1);
  EXPECT_EQ(m.munes.floors, 2u);
  EXPECT_TRUE(m.munes.floors_match);
  EXPECT_EQ(m.munes.elevators, 1u);
  EXPECT_LT(m.munes.elevation_error_m, 0.15);
  EXPECT_LT(m.munes.ate_m, 0.15);
  EXPECT_LT(m.munes.max_tilt_deg, 0.2);
  // The LiDAR alone saw no floor change: the failure the paper's Table 1 shows.
  EXPECT_EQ(m.lidar_only.floors, 1u);
  EXPECT_GT(m.lidar_only.elevation_error_m, 3.0);
}

TEST(Mapper, AStairsRunKeepsItsFloorsParallelAndFlat) {
  const eval::MappingRunMetrics m = mapped("building1", "stairs", 1);
  EXPECT_EQ(m.munes.floors, 2u);
  EXPECT_TRUE(m.munes.floors_match);
  EXPECT_EQ(m.munes.elevators, 0u);
  EXPECT_LT(m.munes.elevation_error_m, 0.12);
  EXPECT_LT(m.munes.max_tilt_deg, 0.2);
  EXPECT_LT(m.munes.max_ground_std_m, 0.04);
  EXPECT_EQ(m.lidar_only.floors, 2u);  // the LiDAR sees stairs
}

}  // namespace

namespace {

TEST(Mapper, TwoRidesInOneCampusShaftAreOneElevatorWithTheFloorsTheyServed) {
  // Up one floor in E0, a walk, then down to the basement in the same car.
  const sim::BuildingSpec campus = sim::building_preset("campus");
  sim::SimulationConfig cfg;
  cfg.route = sim::parse_route_yaml(R"(
start: {floor: 0, x: 20.3, y: 8.0, yaw_deg: 90}
steps:
  - elevator: {to: 1, via: E0}
  - walk: [27.0, 8.0]
  - walk: [20.3, 8.0]
  - elevator: {to: -1, via: E0}
  - walk: [26.0, 8.0]
)");
  cfg.seed = 2;
  cfg.lidar.azimuth_step_deg = 1.0;
  mapping::MappingConfig mc;
  mc.baro.start_floor = 0;
  mapping::Mapper mapper(mc);
  sim::SimulationSink sink;
  sink.on_scan = [&](const Scan& s) { mapper.add_scan(s); };
  sink.on_pressure = [&](const PressureSample& p) { mapper.add_pressure(p); };
  sim::simulate(campus, cfg, sink);
  const io::MapFolder f = mapper.finish().folder;
  ASSERT_EQ(f.floors.size(), 3u);
  ASSERT_EQ(f.elevators.size(), 1u);
  const io::MapElevator& e = f.elevators[0];
  EXPECT_EQ(e.floors_served, (std::vector<int>{-1, 0, 1}));
  ASSERT_EQ(e.rides.size(), 2u);
  EXPECT_EQ(e.rides[0].from_floor, 0);
  EXPECT_EQ(e.rides[0].to_floor, 1);
  EXPECT_EQ(e.rides[1].to_floor, -1);
  ASSERT_EQ(e.floor_z.size(), 3u);
  // Campus storeys are 4 m; each ride's height is the barometer's alone
  // (0.07-0.12 m errors a storey on simulated runs, more over two).
  EXPECT_NEAR(e.floor_z[2] - e.floor_z[1], 4.0, 0.25);
  EXPECT_NEAR(e.floor_z[2] - e.floor_z[0], 8.0, 0.35);
  // The car is 1.6 x 1.4 m (either way round: its yaw is modulo 90 deg).
  EXPECT_NEAR(std::max(e.width_m, e.depth_m), 1.6, 0.15);
  EXPECT_NEAR(std::min(e.width_m, e.depth_m), 1.4, 0.15);
  EXPECT_TRUE(f.stairs.empty());
}

TEST(WallDirection, TheWallsOfARotatedRoomGiveItsTurnModulo90) {
  // A 6 x 4 m room turned 23 deg, seen from inside: its walls' normals are at
  // 23 deg modulo 90 whichever wall.
  const double turn = 23 * M_PI / 180;
  odometry::LocalMap map;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3d> points;
  for (double z = -1.0; z <= 1.0; z += 0.05)
    for (double a = -1; a <= 1; a += 0.01) {
      points.push_back(R * Eigen::Vector3d(3 * a, 2, z));
      points.push_back(R * Eigen::Vector3d(3 * a, -2, z));
      points.push_back(R * Eigen::Vector3d(3, 2 * a, z));
      points.push_back(R * Eigen::Vector3d(-3, 2 * a, z));
    }
  map.update(points, Eigen::Vector3d::Zero());
  const mapping::WallDirection w = mapping::wall_direction(map, Eigen::Vector3d::Zero());
  ASSERT_TRUE(w.valid);
  EXPECT_NEAR(mapping::quarter_turn_difference(w.angle_rad, turn), 0.0, 0.1 * M_PI / 180);
  EXPECT_GT(w.strength, 0.9);
  EXPECT_NEAR(mapping::quarter_turn_difference(0.1, 0.1 + M_PI / 2), 0.0, 1e-12);
  EXPECT_NEAR(mapping::quarter_turn_difference(0.3, 0.1 - M_PI / 2), 0.2, 1e-12);
}

}  // namespace
