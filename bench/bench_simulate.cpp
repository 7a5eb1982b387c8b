// Simulation speed: one VLP-16 sweep, and 60 s of building1's tour at full
// resolution (28,800 beams a scan, 10 Hz; 50 Hz barometer).
#include <benchmark/benchmark.h>

#include "munes/sim/simulate.hpp"

using namespace munes;
using namespace munes::sim;

static void BM_Vlp16Scan(benchmark::State& state) {
  const BuildingSpec spec = building_preset("building1");
  const BuildingGeometry geo = build_geometry(spec);
  RayCaster rc(geo.solids);
  Vlp16Config cfg;
  const Eigen::Isometry3d T =
      Eigen::Translation3d(12.3, 8.0, spec.floor_z(1) + 0.75) * Eigen::Isometry3d::Identity();
  std::uint64_t seed = 0;
  std::size_t points = 0;
  for (auto _ : state) {
    Scan s = simulate_vlp16_scan(
        rc, cfg, 0.0, [&](double) { return T; }, nullptr, ++seed);
    points = s.points.size();
    benchmark::DoNotOptimize(s.points.data());
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["beams_per_s"] =
      benchmark::Counter(28800.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Vlp16Scan)->Unit(benchmark::kMillisecond);

static void BM_SimulateTour60s(benchmark::State& state) {
  const BuildingSpec spec = building_preset("building1");
  SimulationConfig cfg;
  cfg.scenario = "tour";
  cfg.seed = 1;
  cfg.duration = 60;
  std::size_t scans = 0, points = 0;
  for (auto _ : state) {
    SimulationSink sink;
    sink.on_scan = [&](const Scan& s) { benchmark::DoNotOptimize(s.points.data()); };
    const SimulationResult r = simulate(spec, cfg, sink);
    scans = r.scans;
    points = r.points;
  }
  state.counters["scans"] = static_cast<double>(scans);
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_SimulateTour60s)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

BENCHMARK_MAIN();
