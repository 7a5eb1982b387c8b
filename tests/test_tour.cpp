#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "munes/planning/tour.hpp"
#include "munes/voxel/grid_building.hpp"

using namespace munes::planning;
using namespace munes::voxel;

namespace {

// Three floors, stairs at the west end, lifts in the middle and at the east end.
NavigationMap three_floors() {
  GridBuildingSpec spec;
  spec.floors = 3;
  spec.size_x = 30;
  spec.size_y = 8;
  spec.floor_height = 4;
  spec.stairs.push_back({1, 1, 2});
  spec.elevators = {{15, 7}, {29, 0}};
  return make_grid_building(spec);
}

std::vector<Location> random_stops(std::mt19937& rng, int count) {
  std::vector<Location> stops;
  std::uniform_int_distribution<int> floor(0, 2), x(8, 27), y(3, 6);
  for (int i = 0; i < count; ++i) stops.push_back({floor(rng), double(x(rng)), double(y(rng))});
  return stops;
}

}  // namespace

TEST(Tour, ExactOrderEqualsBruteForceUpToSevenDestinations) {
  const auto map = three_floors();
  Planner planner(map, {});
  std::mt19937 rng(11);
  for (int trial = 0; trial < 8; ++trial) {
    const int k = 3 + trial % 5;  // 3..7 destinations
    const bool back = trial % 2 == 1;
    const auto stops = random_stops(rng, k + 1);
    const CarFloors cars{static_cast<int>(rng() % 3), static_cast<int>(rng() % 3)};
    TourSolver solver(planner, stops, cars);
    std::vector<int> order(k + 1);
    for (int i = 0; i <= k; ++i) order[i] = i;
    double brute = std::numeric_limits<double>::infinity();
    do {
      std::vector<int> full = order;
      if (back) full.push_back(0);
      brute = std::min(brute, solver.evaluate(full));
    } while (std::next_permutation(order.begin() + 1, order.end()));
    TourOptions options;
    options.return_to_start = back;
    const Tour tour = solver.solve(options);
    EXPECT_TRUE(tour.exact);
    EXPECT_NEAR(tour.total_time_s, brute, 1e-9) << "trial " << trial;
    // The itinerary replays the same legs and its times add up.
    double sum = 0;
    for (const Leg& leg : tour.legs) {
      sum += leg.time_s;
      if (!leg.segments.empty()) EXPECT_DOUBLE_EQ(leg.segments.back().t_end_s, leg.time_s);
    }
    EXPECT_NEAR(sum, tour.total_time_s, 1e-9);
    EXPECT_EQ(tour.order.size(), static_cast<std::size_t>(k + 1 + back));
  }
}

TEST(Tour, CarsAreLeftWhereTheRobotGotOut) {
  const auto map = three_floors();
  Planner planner(map, {});
  // Two legs up the middle lift: the second sees the car on floor 1, not 0.
  const std::vector<Location> stops{{0, 14, 7}, {1, 14, 7}, {2, 14, 7}};
  TourSolver solver(planner, stops, {0, 0});
  TourOptions fixed;
  fixed.order = TourOrder::kFixed;
  const Tour tour = solver.solve(fixed);
  ASSERT_EQ(tour.legs.size(), 2u);
  EXPECT_EQ(tour.legs[0].cars_after, (CarFloors{1, 0}));
  const Segment& second_ride = tour.legs[1].segments[1];
  EXPECT_EQ(second_ride.elevator, "E0");
  EXPECT_EQ(second_ride.call_floor, 1);
  EXPECT_DOUBLE_EQ(second_ride.wait_s, 0.0);
  // 1 m in + 4 s ride + 1 m out per leg, no wait in either.
  EXPECT_NEAR(tour.total_time_s, 12.0, 1e-5);
}

TEST(Tour, HeuristicBeyondTheExactLimitIsNoWorseThanFixedOrder) {
  const auto map = three_floors();
  Planner planner(map, {});
  std::mt19937 rng(5);
  const auto stops = random_stops(rng, 14);
  TourSolver solver(planner, stops, {0, 2});
  TourOptions options;
  options.exact_max_destinations = 6;
  const Tour heuristic = solver.solve(options);
  EXPECT_FALSE(heuristic.exact);
  std::vector<int> identity(stops.size());
  for (std::size_t i = 0; i < identity.size(); ++i) identity[i] = static_cast<int>(i);
  EXPECT_LE(heuristic.total_time_s, solver.evaluate(identity) + 1e-9);
  std::vector<int> sorted = heuristic.order;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, identity);
}

TEST(Tour, UnreachableStopIsNoRoute) {
  GridBuildingSpec spec;
  spec.floors = 2;  // no stairs, no lift: floor 1 is cut off
  const auto map = make_grid_building(spec);
  Planner planner(map, {});
  TourSolver solver(planner, {{0, 1, 1}, {1, 2, 2}}, {});
  EXPECT_THROW(solver.solve({}), NoRouteError);
}
