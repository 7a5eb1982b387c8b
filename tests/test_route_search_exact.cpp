// The fast searches against plain Dijkstra on random buildings: A* with the
// portal heuristic, and the ride overlay the tours use. Several lifts with
// cars on random floors, call-ahead, doors, stairs forbidden, split floors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "munes/planning/planner.hpp"
#include "munes/planning/portal_heuristic.hpp"
#include "munes/planning/ride_overlay.hpp"
#include "munes/voxel/grid_building.hpp"

using namespace munes::planning;
using namespace munes::voxel;

namespace {

NavigationMap random_building(std::mt19937& rng, int trial) {
  GridBuildingSpec spec;
  spec.floors = 2 + trial % 3;
  spec.size_x = 24;
  spec.size_y = 16;
  spec.floor_height = 3;
  spec.stairs.push_back({2, 2, 2});
  spec.stairs.push_back({20, 12, 1, true});
  spec.elevators.push_back({12, 8});
  if (trial % 2) spec.elevators.push_back({22, 1});
  if (trial % 4 == 3) spec.elevators.push_back({3, 13});
  std::uniform_int_distribution<int> x(0, 23), y(0, 15), len(1, 6);
  for (int w = 0; w < 25; ++w) {
    const int x0 = x(rng), y0 = y(rng);
    // Keep the landings and shaft doors clear so the building stays connected mostly.
    if ((x0 < 7 && y0 < 5) || (x0 > 15 && y0 > 10) ||
        (std::abs(x0 - 12) < 2 && std::abs(y0 - 8) < 2))
      continue;
    spec.walls.push_back({x0, y0, x0 + (w % 2 ? len(rng) : 0), y0 + (w % 2 ? 0 : len(rng)),
                          static_cast<int>(rng() % spec.floors), -1});
  }
  // Now and then a wall across one floor, so parts of it are reached only via other floors.
  if (trial % 5 == 4) spec.walls.push_back({9, 0, 9, 15, 1, 1});
  return make_grid_building(spec);
}

PlannerConfig random_config(int trial) {
  PlannerConfig config;
  config.robot_speed = 0.8 + 0.1 * (trial % 4);
  config.elevator_speed = 0.6 + 0.3 * (trial % 3);
  config.stairs_speed = 0.5 + 0.2 * (trial % 5);
  config.call_ahead = trial % 4 == 3;
  config.elevator_door_time = trial % 3 == 2 ? 2.0 : 0.0;
  config.allow_stairs = trial % 3 != 1;
  return config;
}

CarFloors random_cars(std::mt19937& rng, const NavigationMap& map) {
  CarFloors cars;
  for (const auto& e : map.elevators())
    cars.push_back(e.floors_served[rng() % e.floors_served.size()]);
  return cars;
}

std::vector<int> floor_voxels(const NavigationMap& map) {
  std::vector<int> ids;
  for (std::size_t i = 0; i < map.voxels().size(); ++i)
    if (map.voxels()[i].kind == VoxelKind::kFloor) ids.push_back(static_cast<int>(i));
  return ids;
}

bool has_edge(const NavGraph& graph, int from, int to) {
  for (const Edge& e : graph.edges(from))
    if (e.to == to) return true;
  return false;
}

}  // namespace

TEST(RouteSearchExact, AStarEqualsDijkstraOnRandomMaps) {
  std::mt19937 rng(7);
  int reached = 0, unreached = 0;
  for (int trial = 0; trial < 15; ++trial) {
    const auto map = random_building(rng, trial);
    const PlannerConfig config = random_config(trial);
    NavGraph graph(map, config);
    RouteSearch search(graph);
    PortalHeuristic heuristic(graph);
    const auto floor_ids = floor_voxels(map);
    std::uniform_int_distribution<std::size_t> pick(0, floor_ids.size() - 1);
    for (int q = 0; q < 15; ++q) {
      const CarFloors cars = random_cars(rng, map);
      const int a = floor_ids[pick(rng)], b = floor_ids[pick(rng)];
      const auto dijkstra = search.shortest(a, b, cars, false);
      const std::size_t dijkstra_expanded = search.expanded();
      const auto astar = search.shortest(a, b, cars, true);
      ASSERT_EQ(dijkstra.has_value(), astar.has_value()) << "trial " << trial;
      heuristic.prepare(b, boarding_waits(graph, cars));
      if (!astar) {
        ++unreached;
        continue;
      }
      ++reached;
      EXPECT_NEAR(astar->time_s(), dijkstra->time_s(), 1e-9 * (1 + dijkstra->time_s()));
      EXPECT_LE(search.expanded(), dijkstra_expanded);
      // Admissible along the route: never more than the time still to go.
      for (std::size_t i = 0; i < astar->nodes.size(); ++i)
        EXPECT_LE(heuristic(astar->nodes[i]), astar->time_s() - astar->times[i] + 1e-9);
      // The itinerary's times add up and chain.
      const Leg leg = make_leg(graph, *astar, cars, "a", "b");
      double t = 0;
      for (const Segment& s : leg.segments) {
        EXPECT_DOUBLE_EQ(s.t_start_s, t);
        EXPECT_GE(s.t_end_s, s.t_start_s);
        if (s.mode == MoveMode::kRide) {
          EXPECT_NEAR(s.wait_s + s.door_s + s.ride_s, s.t_end_s - s.t_start_s, 1e-9);
          EXPECT_GE(s.ride_s, 0.0);
        }
        t = s.t_end_s;
      }
      EXPECT_DOUBLE_EQ(t, leg.time_s);
    }
  }
  EXPECT_GT(reached, 150);
  EXPECT_GT(unreached, 0);  // the wheeled robot on split floors
}

TEST(RouteSearchExact, RideOverlayLegsEqualDijkstraOnRandomMaps) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 12; ++trial) {
    const auto map = random_building(rng, trial);
    const PlannerConfig config = random_config(trial);
    NavGraph graph(map, config);
    RouteSearch search(graph);
    const auto floor_ids = floor_voxels(map);
    std::vector<int> stops;
    for (int i = 0; i < 7; ++i) stops.push_back(floor_ids[rng() % floor_ids.size()]);
    stops.push_back(stops[2]);  // the same voxel twice
    RideOverlay overlay(graph, stops);
    for (int q = 0; q < 6; ++q) {
      const CarFloors cars = random_cars(rng, map);
      const int from = static_cast<int>(rng() % stops.size());
      const auto legs = overlay.legs_from(from, cars);
      const auto paths = search.shortest_to_each(stops[from], stops, cars);
      ASSERT_EQ(legs.size(), stops.size());
      for (std::size_t to = 0; to < stops.size(); ++to) {
        ASSERT_EQ(std::isfinite(legs[to].time_s), paths[to].has_value()) << "trial " << trial;
        if (!paths[to]) continue;
        const double exact = paths[to]->time_s();
        EXPECT_NEAR(legs[to].time_s, exact, 1e-9 * (1 + exact));
        // The full route: real edges, the same time, and the cars it reports.
        const auto route = overlay.path(from, static_cast<int>(to), cars);
        ASSERT_TRUE(route.has_value());
        EXPECT_EQ(route->nodes.front(), stops[from]);
        EXPECT_EQ(route->nodes.back(), stops[to]);
        EXPECT_DOUBLE_EQ(route->time_s(), legs[to].time_s);
        for (std::size_t i = 0; i + 1 < route->nodes.size(); ++i) {
          EXPECT_TRUE(has_edge(graph, route->nodes[i], route->nodes[i + 1]));
          EXPECT_LE(route->times[i], route->times[i + 1]);
        }
        EXPECT_EQ(cars_after(graph, *route, cars), legs[to].cars_after);
        EXPECT_NEAR(make_leg(graph, *route, cars, "a", "b").time_s, exact, 1e-9 * (1 + exact));
      }
    }
  }
}
