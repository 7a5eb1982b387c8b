// Planning speed: one query on a 10-floor building (100 m x 60 m, 0.25 m
// voxels), warm (search reused, as by a planner answering many queries) and
// cold (fresh search), legs on a 5-floor map at 1 m voxels, and tours of 10
// and 50 stops (a fresh solver each, so the ride overlay's walk tables are included).
#include <benchmark/benchmark.h>

#include <random>

#include "munes/planning/tour.hpp"
#include "munes/voxel/grid_building.hpp"

using namespace munes::planning;
using namespace munes::voxel;

namespace {

// A building with a corridor grid: walls every `room` voxels with door gaps,
// two stairwells at the ends and two lifts in the middle.
GridBuildingSpec office(int floors, int nx, int ny, int floor_height, double voxel, int room) {
  GridBuildingSpec spec;
  spec.floors = floors;
  spec.size_x = nx;
  spec.size_y = ny;
  spec.floor_height = floor_height;
  spec.voxel_size = {voxel, voxel, voxel};
  const int stair_w = std::max(2, ny / 40);
  spec.stairs.push_back({2, 2, stair_w});
  spec.stairs.push_back({nx - 3, ny - 2 - stair_w, stair_w, true});
  spec.elevators = {{nx / 2 - 4, ny / 2 + 1}, {nx / 2 + 4, ny / 2 + 1}};
  // Walls across the building every `room` voxels, with a door gap near the middle corridor.
  for (int x = room; x < nx - room; x += room) {
    spec.walls.push_back({x, floor_height + 4, x, ny / 2 - 3});
    spec.walls.push_back({x, ny / 2 + 3, x, ny - floor_height - 4});
  }
  return spec;
}

struct Fixture {
  NavigationMap map;
  Planner planner;
  Fixture(const GridBuildingSpec& spec) : map(make_grid_building(spec)), planner(map, {}) {}
};

Fixture& ten_floors() {
  static Fixture f(office(10, 400, 240, 14, 0.25, 40));
  return f;
}

Fixture& five_floors() {
  static Fixture f(office(5, 60, 40, 4, 1.0, 10));
  return f;
}

std::vector<Location> random_stops(const Fixture& f, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Location> stops;
  const double sx = f.map.voxel_size().x;
  while (static_cast<int>(stops.size()) < count) {
    const Voxel& v = f.map.voxels()[rng() % f.map.voxels().size()];
    if (v.kind == VoxelKind::kFloor) stops.push_back({v.floor, v.index.x * sx, v.index.y * sx});
  }
  return stops;
}

void BM_Query10Floors100x60m025(benchmark::State& state) {
  Fixture& f = ten_floors();
  // Corner of floor 0 to the opposite corner of floor 9, cars mid-building.
  const int from = f.planner.node_at({0, 1.0, 58.0}, "start");
  const int to = f.planner.node_at({9, 98.0, 2.0}, "goal");
  const CarFloors cars{5, 2};
  double time = 0;
  for (auto _ : state) {
    auto path = f.planner.search().shortest(from, to, cars);
    time = path->time_s();
    benchmark::DoNotOptimize(time);
  }
  state.counters["voxels"] = static_cast<double>(f.map.voxels().size());
  state.counters["expanded"] = static_cast<double>(f.planner.search().expanded());
  state.counters["route_s"] = time;
}
BENCHMARK(BM_Query10Floors100x60m025)->Unit(benchmark::kMillisecond);

// The first query of a fresh search: building the portal heuristic's tables
// and allocating the per-node search states are part of it.
void BM_Query10FloorsCold(benchmark::State& state) {
  Fixture& f = ten_floors();
  const int from = f.planner.node_at({0, 1.0, 58.0}, "start");
  const int to = f.planner.node_at({9, 98.0, 2.0}, "goal");
  double time = 0;
  for (auto _ : state) {
    RouteSearch search(f.planner.graph());
    time = search.shortest(from, to, {5, 2})->time_s();
    benchmark::DoNotOptimize(time);
  }
  state.counters["route_s"] = time;
}
BENCHMARK(BM_Query10FloorsCold)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_PortalHeuristicBuild10Floors(benchmark::State& state) {
  Fixture& f = ten_floors();
  int portals = 0;
  for (auto _ : state) {
    PortalHeuristic heuristic(f.planner.graph());
    portals = heuristic.portal_count();
    benchmark::DoNotOptimize(portals);
  }
  state.counters["portals"] = portals;
}
BENCHMARK(BM_PortalHeuristicBuild10Floors)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_Leg5Floors1m(benchmark::State& state) {
  Fixture& f = five_floors();
  const auto stops = random_stops(f, 64, 3);
  std::vector<int> nodes;
  for (const auto& s : stops) nodes.push_back(f.planner.node_at(s, "stop"));
  std::size_t i = 0;
  for (auto _ : state) {
    auto path = f.planner.search().shortest(nodes[i % 64], nodes[(i * 7 + 3) % 64],
                                            {static_cast<int>(i % 5), 4});
    benchmark::DoNotOptimize(path);
    ++i;
  }
  state.counters["voxels"] = static_cast<double>(f.map.voxels().size());
}
BENCHMARK(BM_Leg5Floors1m)->Unit(benchmark::kMicrosecond);

void BM_Tour(benchmark::State& state) {
  Fixture& f = five_floors();
  const int k = static_cast<int>(state.range(0));
  const auto stops = random_stops(f, k + 1, 17);
  double total = 0;
  for (auto _ : state) {
    TourSolver solver(f.planner, stops, {0, 4});  // fresh: no leg cache carried over
    TourOptions options;
    options.return_to_start = true;
    total = solver.solve(options).total_time_s;
    benchmark::DoNotOptimize(total);
  }
  state.counters["tour_s"] = total;
}
BENCHMARK(BM_Tour)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

void BM_BuildGraph10Floors(benchmark::State& state) {
  Fixture& f = ten_floors();
  for (auto _ : state) {
    NavGraph graph(f.map, {});
    benchmark::DoNotOptimize(graph.edge_count());
  }
}
BENCHMARK(BM_BuildGraph10Floors)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
