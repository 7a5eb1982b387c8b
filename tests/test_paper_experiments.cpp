// The paper's two planning experiments (Sec. IV-B-2) on the simulator's
// building specs, rasterised into navigation maps.
#include <gtest/gtest.h>

#include "munes/planning/tour.hpp"
#include "munes/sim/building.hpp"
#include "munes/voxel/building_raster.hpp"

using namespace munes;
using namespace munes::planning;

namespace {

bool rides(const Leg& leg) {
  for (const Segment& s : leg.segments)
    if (s.mode == MoveMode::kRide) return true;
  return false;
}

bool climbs_stairs(const Leg& leg) {
  for (const Segment& s : leg.segments)
    if (s.mode == MoveMode::kStairs && s.floor_start != s.floor_end) return true;
  return false;
}

}  // namespace

TEST(PaperExperiments, Building1ElevatorWhenTheCarWaitsHereStairsWhenItWaitsUpstairs) {
  const auto map = voxel::rasterize_building(sim::building_preset("building1"));
  ASSERT_EQ(map.lowest_floor(), 1);
  ASSERT_EQ(map.elevators().size(), 1u);
  EXPECT_EQ(map.elevators()[0].id, "E0");
  Planner planner(map, {});
  const Location from{1, 6.5, 8.0}, to{2, 6.5, 8.0};  // corridor, between stairwell and lift
  const Leg car_here =
      planner.plan(from, to, planner.with_assignments(planner.map_cars(), {"E0=1"}));
  const Leg car_upstairs =
      planner.plan(from, to, planner.with_assignments(planner.map_cars(), {"E0=2"}));
  EXPECT_TRUE(rides(car_here));
  EXPECT_FALSE(climbs_stairs(car_here));
  EXPECT_TRUE(climbs_stairs(car_upstairs));
  EXPECT_FALSE(rides(car_upstairs));
  // The choice flips at the waiting time where both routes take equally long:
  // stairs time minus elevator time with no wait. It lies between 0 and one
  // storey of car travel (3.64 s), which is why the two car floors choose differently.
  const double flip = car_upstairs.time_s - car_here.time_s;
  EXPECT_GT(flip, 0.0);
  EXPECT_LT(flip, 3.64);
  RecordProperty("flip_wait_s", std::to_string(flip));
  std::printf("building1: elevator %.2f s (no wait), stairs %.2f s, flip at %.2f s wait\n",
              car_here.time_s, car_upstairs.time_s, flip);
}

TEST(PaperExperiments, Tower5TourTakesStairsDownFirstAndTheElevatorBackUp) {
  const auto map = voxel::rasterize_building(sim::building_preset("tower5"));
  Planner planner(map, {});
  const std::vector<Location> stops{{5, 20, 9}, {4, 20, 9}, {3, 15, 9}, {2, 10, 9}, {1, 8, 9}};
  TourSolver solver(planner, stops, planner.with_assignments(planner.map_cars(), {"E0=1"}));
  TourOptions fixed;
  fixed.order = TourOrder::kFixed;
  fixed.return_to_start = true;
  const Tour tour = solver.solve(fixed);
  ASSERT_EQ(tour.legs.size(), 5u);
  EXPECT_TRUE(climbs_stairs(tour.legs[0]));  // 5 -> 4: the car is four floors away
  EXPECT_FALSE(rides(tour.legs[0]));
  EXPECT_TRUE(rides(tour.legs[4]));  // 1 -> 5: the long way up by stairs loses
  EXPECT_FALSE(climbs_stairs(tour.legs[4]));
  EXPECT_EQ(tour.legs[4].from, "1:8,9");
  EXPECT_EQ(tour.legs[4].to, "5:20,9");
}
