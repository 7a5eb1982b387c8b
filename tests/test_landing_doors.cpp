// The floors a lift serves beyond its rides: landing doors seen in the
// shaft's door-side wall make a floor served, a wall seen whole without them
// (an express car passing) does not, nor a floor whose wall was never seen;
// the navigation map's car then stops only where it serves.
#include <gtest/gtest.h>

#include "munes/core/error.hpp"
#include "munes/mapping/landing_doors.hpp"
#include "munes/planning/planner.hpp"
#include "munes/voxel/navigation_map.hpp"

using namespace munes;

namespace {

constexpr double kStorey = 3.64;

// A car 1.6 m wide and 1.4 m deep at the origin, doors to +y (north).
io::MapElevator car() {
  io::MapElevator e;
  e.id = "E0";
  e.width_m = 1.6, e.depth_m = 1.4;
  e.door_yaw_deg = {90};
  return e;
}

// What the landing of one floor looks like in the map: the shaft's wall face
// 0.4 m beyond the car's side, across 2.6 m; where the door is, a leaf 0.17
// m behind the face over door_x0..door_x1 (nothing there when the leaf was
// not seen), points every 5 cm.
void add_landing(std::vector<io::MapPoint>& points, double ground_z, double door_x0, double door_x1,
                 double leaf_x1) {
  constexpr double kFace = 0.7 + 0.4, kLeaf = kFace - 0.17;
  for (double x = -1.3; x <= 1.3; x += 0.05)
    for (double z = 0.3; z <= 1.9; z += 0.05) {
      const bool door = x >= door_x0 && x <= door_x1;
      if (door && x > leaf_x1) continue;  // part of the leaf not seen
      points.push_back({static_cast<float>(x), static_cast<float>(door ? kLeaf : kFace),
                        static_cast<float>(ground_z + z), 0, 0, 0});
    }
}

// The car's own walls seen from inside it while it passed (the map keeps the scans of the ride).
void add_car_inside(std::vector<io::MapPoint>& points, double ground_z) {
  for (double x = -0.8; x <= 0.8; x += 0.05)
    for (double z = 0.3; z <= 1.9; z += 0.1)
      points.push_back({static_cast<float>(x), 0.72f, static_cast<float>(ground_z + z), 0, 0, 0});
}

}  // namespace

TEST(LandingDoors, ADoorInTheWallIsSeenAFlatWallIsNoStopAndNoWallIsUnknown) {
  std::vector<io::MapPoint> points;
  add_landing(points, 0, -0.5, 0.5, 0.5);             // a closed door, whole leaf seen
  add_landing(points, kStorey, 2, 2, 2);              // the wall without a door
  add_car_inside(points, kStorey);                    // ... and the car passing behind it
  add_landing(points, 2 * kStorey, -0.5, 0.5, -0.1);  // a door seen askew: part of its leaf
  add_landing(points, 4 * kStorey, -0.5, 0.5, -1);    // a door whose leaf no scan saw
  add_landing(points, 5 * kStorey, -0.5, -0.2, -1);   // a gap narrower than a door
  const io::MapElevator e = car();
  const Eigen::Vector2d north(0, 1), east(1, 0);
  EXPECT_EQ(mapping::landing_evidence(e, north, 0, points), "doors");
  EXPECT_EQ(mapping::landing_evidence(e, north, kStorey, points), "no_doors");
  EXPECT_EQ(mapping::landing_evidence(e, north, 2 * kStorey, points), "doors");
  EXPECT_EQ(mapping::landing_evidence(e, north, 3 * kStorey, points), "not_seen");
  EXPECT_EQ(mapping::landing_evidence(e, north, 4 * kStorey, points), "doors");
  EXPECT_EQ(mapping::landing_evidence(e, north, 5 * kStorey, points), "no_doors");
  // The side without doors shows no wall here at all.
  EXPECT_EQ(mapping::landing_evidence(e, east, 0, points), "not_seen");
  // Without the car's footprint there is no wall to look at.
  io::MapElevator unsized = e;
  unsized.width_m = 0;
  EXPECT_EQ(mapping::landing_evidence(unsized, north, 0, points), "not_seen");
}

TEST(LandingDoors, FloorsServedAreTheRidesAndTheDoorsSeen) {
  // Five floors: rides between 0 and 2; floor 1 passed without doors (an
  // express car), floor 3's doors seen, floor 4's wall never seen.
  std::vector<io::MapPoint> points;
  add_landing(points, 0, -0.5, 0.5, 0.5);
  add_landing(points, kStorey, 2, 2, 2);
  add_landing(points, 2 * kStorey, -0.5, 0.5, 0.5);
  add_landing(points, 3 * kStorey, -0.4, 0.6, 0.6);
  io::MapElevator e = car();
  e.rides = {{10, 40, 0, 2}, {100, 130, 2, 0}};
  std::map<int, double> ground_z;
  for (int f = 0; f < 5; ++f) ground_z[f] = f * kStorey;
  mapping::find_floors_served(e, ground_z, points);
  ASSERT_EQ(e.floors.size(), 5u);
  const char* expected[] = {"ride", "no_doors", "ride", "doors", "not_seen"};
  for (int f = 0; f < 5; ++f) EXPECT_EQ(e.floors[f].evidence, expected[f]) << "floor " << f;
  EXPECT_EQ(e.floors_served, (std::vector<int>{0, 2, 3}));
  EXPECT_DOUBLE_EQ(e.z_min, 0);
  EXPECT_DOUBLE_EQ(e.z_max, 3 * kStorey);
}

TEST(LandingDoors, AnExpressCarStopsOnlyWhereItServes) {
  // Three floors, 7 voxels apart, each a corridor x = 0..4 beside a shaft at x = 5.
  std::vector<std::pair<voxel::VoxelIndex, voxel::VoxelKind>> voxels;
  for (int z : {0, 7, 14})
    for (int x = 0; x < 5; ++x) voxels.push_back({{x, 0, z}, voxel::VoxelKind::kFloor});
  for (int z = 0; z <= 14; ++z) voxels.push_back({{5, 0, z}, voxel::VoxelKind::kElevator});
  voxel::NavigationMap map = voxel::NavigationMap::from_voxels(voxels, {0.5, 0.5, 0.52});
  ASSERT_EQ(map.elevators().size(), 1u);
  EXPECT_EQ(map.elevators()[0].floors_served, (std::vector<int>{0, 1, 2}));
  map.set_floors_served(0, {2, 0});
  EXPECT_EQ(map.elevators()[0].floors_served, (std::vector<int>{0, 2}));
  EXPECT_EQ(map.elevators()[0].stop_z, (std::vector<int>{0, 14}));

  planning::PlannerConfig config;
  config.allow_stairs = false;
  planning::Planner planner(map, config);
  const planning::Leg leg = planner.plan({0, 0.0, 0.0}, {2, 0.0, 0.0}, planner.map_cars());
  EXPECT_NEAR(leg.time_s, 2 * 2.5 + 14 * 0.52, 1e-6) << "walk 2.5 m each way, ride 7.28 m";
  EXPECT_THROW(planner.plan({0, 0.0, 0.0}, {1, 0.0, 0.0}, planner.map_cars()),
               planning::NoRouteError);

  EXPECT_THROW(map.set_floors_served(0, {0}), InputError);
  EXPECT_THROW(map.set_floors_served(0, {0, 3}), InputError);
}
