#include <gtest/gtest.h>

#include <cmath>

#include "munes/core/error.hpp"
#include "munes/planning/planner.hpp"
#include "munes/voxel/grid_building.hpp"

using namespace munes::planning;
using namespace munes::voxel;

namespace {

NavigationMap from_list(const std::vector<std::pair<VoxelIndex, VoxelKind>>& voxels,
                        VoxelSize size = {0.5, 0.5, 0.5}) {
  return NavigationMap::from_voxels(voxels, size);
}

// Five floors 4 m apart (1 m voxels), one shaft at (5, 5), floors 11 x 11.
NavigationMap tower(int floors = 5) {
  GridBuildingSpec spec;
  spec.floors = floors;
  spec.size_x = 11;
  spec.size_y = 11;
  spec.floor_height = 4;
  spec.elevators.push_back({5, 5});
  return make_grid_building(spec);
}

}  // namespace

TEST(RouteSearch, StraightWalkTakesDistanceOverSpeed) {
  std::vector<std::pair<VoxelIndex, VoxelKind>> voxels;
  for (int x = 0; x <= 10; ++x) voxels.push_back({{x, 0, 0}, VoxelKind::kFloor});
  const auto map = from_list(voxels);
  PlannerConfig config;
  config.robot_speed = 0.5;
  Planner planner(map, config);
  const Leg leg = planner.plan({0, 0.0, 0.0}, {0, 5.0, 0.0}, planner.map_cars());
  EXPECT_NEAR(leg.time_s, 10.0, 1e-5);  // 5 m at 0.5 m/s
  ASSERT_EQ(leg.segments.size(), 1u);
  EXPECT_EQ(leg.segments[0].mode, MoveMode::kWalk);
  EXPECT_NEAR(leg.segments[0].length_m, 5.0, 1e-5);
  EXPECT_EQ(leg.segments[0].points.size(), 11u);
}

TEST(RouteSearch, DiagonalOnlyWhenBothSideVoxelsAreFree) {
  std::vector<std::pair<VoxelIndex, VoxelKind>> square = {{{0, 0, 0}, VoxelKind::kFloor},
                                                          {{1, 0, 0}, VoxelKind::kFloor},
                                                          {{0, 1, 0}, VoxelKind::kFloor},
                                                          {{1, 1, 0}, VoxelKind::kFloor}};
  const auto open = from_list(square);
  Planner p_open(open, {});
  EXPECT_NEAR(p_open.plan({0, 0, 0}, {0, 0.5, 0.5}, {}).time_s, 0.5 * std::sqrt(2.0), 1e-6);
  square.erase(square.begin() + 1);  // (1, 0) becomes a wall corner
  const auto cornered = from_list(square);
  Planner p_corner(cornered, {});
  EXPECT_NEAR(p_corner.plan({0, 0, 0}, {0, 0.5, 0.5}, {}).time_s, 1.0, 1e-6);
}

TEST(RouteSearch, StairsMoveAlongTheSpaceDiagonalAtStairsSpeed) {
  // (0,0,0) floor -> (1,1,1) stairs -> (2,2,2) floor: two sqrt(3) moves of 0.5 m voxels.
  const auto map = from_list({{{0, 0, 0}, VoxelKind::kFloor},
                              {{1, 0, 0}, VoxelKind::kFloor},
                              {{0, 1, 0}, VoxelKind::kFloor},
                              {{1, 1, 1}, VoxelKind::kStairs},
                              {{2, 2, 2}, VoxelKind::kFloor},
                              {{2, 1, 2}, VoxelKind::kFloor},
                              {{1, 2, 2}, VoxelKind::kFloor}});
  PlannerConfig config;
  config.stairs_speed = 0.5;
  Planner planner(map, config);
  const Leg leg = planner.plan({0, 0, 0}, {1, 1.0, 1.0}, {});
  EXPECT_NEAR(leg.time_s, 2 * 0.5 * std::sqrt(3.0) / 0.5, 1e-5);
  ASSERT_EQ(leg.segments.size(), 1u);
  EXPECT_EQ(leg.segments[0].mode, MoveMode::kStairs);
  EXPECT_EQ(leg.segments[0].floor_start, 0);
  EXPECT_EQ(leg.segments[0].floor_end, 1);

  config.allow_stairs = false;
  Planner wheeled(map, config);
  try {
    wheeled.plan({0, 0, 0}, {1, 1.0, 1.0}, {});
    FAIL() << "expected no route";
  } catch (const NoRouteError& e) {
    EXPECT_STREQ(e.what(),
                 "no route: floor 1 is not connected to floor 0 (stairs are forbidden and no "
                 "elevator links them)");
  }
}

TEST(RouteSearch, ElevatorWaitIsChargedOnceAtBoarding) {
  const auto map = tower();
  Planner planner(map, {});
  // Car on floor 0 (z = 0 m); the robot boards on floor 2 (z = 8 m) and rides to floor 4 (16 m):
  // 1 m walk in + 8 s wait + 8 s ride + 1 m walk out. Charging the wait per vertical voxel (the
  // authors' code) would give far more.
  const Leg leg = planner.plan({2, 4.0, 5.0}, {4, 6.0, 5.0}, {0});
  EXPECT_NEAR(leg.time_s, 18.0, 1e-5);
  ASSERT_EQ(leg.segments.size(), 3u);
  const Segment& ride = leg.segments[1];
  EXPECT_EQ(ride.mode, MoveMode::kRide);
  EXPECT_EQ(ride.elevator, "E0");
  EXPECT_EQ(ride.call_floor, 0);
  EXPECT_EQ(ride.board_floor, 2);
  EXPECT_EQ(ride.exit_floor, 4);
  EXPECT_NEAR(ride.wait_s, 8.0, 1e-9);
  EXPECT_NEAR(ride.ride_s, 8.0, 1e-5);
  EXPECT_NEAR(ride.length_m, 8.0, 1e-5);
  EXPECT_EQ(leg.cars_after, CarFloors{4});
  // The same ride with the car already waiting on floor 2.
  EXPECT_NEAR(planner.plan({2, 4.0, 5.0}, {4, 6.0, 5.0}, {2}).time_s, 10.0, 1e-5);
}

TEST(RouteSearch, CallAheadDoorsAndAcceleration) {
  const auto map = tower();
  PlannerConfig config;
  config.call_ahead = true;  // called at t = 0, arrives at 8 s; the robot is there at 1 s
  EXPECT_NEAR(Planner(map, config).plan({2, 4, 5}, {4, 6, 5}, {0}).time_s, 17.0, 1e-5);
  config = {};
  config.elevator_door_time = 4.0;  // one door event at boarding, one at exit
  EXPECT_NEAR(Planner(map, config).plan({2, 4, 5}, {4, 6, 5}, {0}).time_s, 26.0, 1e-5);
  config = {};
  config.elevator_acceleration = 1.0;  // 8 m at 1 m/s and 1 m/s^2: 8 + 1 s, both wait and ride
  EXPECT_NEAR(Planner(map, config).plan({2, 4, 5}, {4, 6, 5}, {0}).time_s, 20.0, 1e-5);
  EXPECT_NEAR(elevator_travel_time(config, 0.25), 1.0, 1e-12);  // triangle: 2 sqrt(d / a)
}

TEST(RouteSearch, SeveralElevatorsEachWithItsOwnCar) {
  GridBuildingSpec spec;
  spec.floors = 3;
  spec.size_x = 21;
  spec.size_y = 3;
  spec.elevators = {{2, 1}, {18, 1}};  // E0 near x = 2, E1 near x = 18
  const auto map = make_grid_building(spec);
  Planner planner(map, {});
  // From (10, 1) on floor 0 to (10, 1) on floor 2: both cars are 8 m away.
  // E0's car on floor 2 (8 s wait), E1's on floor 0: take E1 for 8 + 8 + 8 = 24 s.
  const Leg leg = planner.plan({0, 10, 1}, {2, 10, 1}, {2, 0});
  EXPECT_NEAR(leg.time_s, 24.0, 1e-5);
  EXPECT_EQ(leg.segments[1].elevator, "E1");
  EXPECT_EQ(leg.cars_after, (CarFloors{2, 2}));
  EXPECT_EQ(planner.plan({0, 10, 1}, {2, 10, 1}, {0, 2}).segments[1].elevator, "E0");
}

TEST(RouteSearch, BadInputIsNamed) {
  const auto map = tower(2);
  Planner planner(map, {});
  try {
    planner.plan({0, 5.0, 5.0}, {1, 1, 1}, {0});  // (5, 5) is the shaft
    FAIL();
  } catch (const munes::InputError& e) {
    EXPECT_STREQ(e.what(), "start 0:5,5 is not on a free floor voxel; the nearest is 0:5,4");
  }
  EXPECT_THROW(planner.plan({3, 1, 1}, {0, 1, 1}, {0}), munes::InputError);
  EXPECT_THROW(planner.plan({0, 1, 1}, {0, 100, 1}, {0}), munes::InputError);
  EXPECT_THROW(planner.plan({0, 1, 1}, {1, 1, 1}, {7}), munes::InputError);
  EXPECT_THROW(planner.with_assignments({0}, {"E3=1"}), munes::InputError);
  EXPECT_THROW(planner.with_assignments({0}, {"E0=9"}), munes::InputError);
  EXPECT_THROW(planner.with_assignments({0}, {"E0"}), munes::InputError);
  EXPECT_EQ(planner.with_assignments({0}, {"E0=1"}), CarFloors{1});
  PlannerConfig negative;
  negative.robot_speed = -1;
  EXPECT_THROW(Planner(map, negative), munes::InputError);
  EXPECT_THROW(parse_location("1:2"), munes::InputError);
  EXPECT_THROW(parse_location("x:2,3"), munes::InputError);
  const Location l = parse_location("3:-1.5,2.25");
  EXPECT_EQ(l.floor, 3);
  EXPECT_DOUBLE_EQ(l.x, -1.5);
  EXPECT_EQ(to_string(l), "3:-1.5,2.25");
}

TEST(RouteSearch, StartEqualsGoalIsAnEmptyLeg) {
  const auto map = tower(2);
  Planner planner(map, {});
  const Leg leg = planner.plan({1, 2, 2}, {1, 2, 2}, {0});
  EXPECT_EQ(leg.time_s, 0.0);
  EXPECT_TRUE(leg.segments.empty());
}
