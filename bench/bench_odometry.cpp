// LiDAR odometry speed on one core: simulated full-resolution VLP-16 scans
// (28,800 beams, 0.2 deg, 10 Hz) of building1's tour, stage by stage. The
// scans are simulated once, before timing; each benchmark iteration runs the
// whole sequence through a fresh pipeline.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "munes/odometry/lidar_odometry.hpp"
#include "munes/sim/simulate.hpp"

using namespace munes;

namespace {

const std::vector<Scan>& tour_scans() {
  static const std::vector<Scan> scans = [] {
    std::vector<Scan> out;
    sim::SimulationConfig c;
    c.scenario = "tour";
    c.seed = 1;
    c.duration = 30;
    sim::SimulationSink sink;
    sink.on_scan = [&](const Scan& s) { out.push_back(s); };
    sim::simulate(sim::building_preset("building1"), c, sink);
    return out;
  }();
  return scans;
}

void BM_OdometryPerScan(benchmark::State& state) {
  const std::vector<Scan>& scans = tour_scans();
  tbb::global_control one_core(tbb::global_control::max_allowed_parallelism,
                               static_cast<std::size_t>(state.range(0)));
  odometry::StageTimes sum;
  std::size_t n = 0, points = 0, source = 0;
  for (auto _ : state) {
    odometry::OdometryConfig config;
    config.keep_keyframes = false;
    odometry::LidarOdometry odom(config);
    for (const Scan& s : scans) {
      const odometry::OdometryStep step = odom.process(s);
      sum.crop += step.times.crop;
      sum.deskew += step.times.deskew;
      sum.downsample += step.times.downsample;
      sum.registration += step.times.registration;
      sum.map_update += step.times.map_update;
      points += step.input_points;
      source += step.registration_points;
      ++n;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(n));
  state.counters["ms_per_scan"] = sum.total() / n;
  state.counters["crop_ms"] = sum.crop / n;
  state.counters["deskew_ms"] = sum.deskew / n;
  state.counters["downsample_ms"] = sum.downsample / n;
  state.counters["registration_ms"] = sum.registration / n;
  state.counters["map_update_ms"] = sum.map_update / n;
  state.counters["points"] = double(points) / n;
  state.counters["source_points"] = double(source) / n;
}

}  // namespace

BENCHMARK(BM_OdometryPerScan)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_MAIN();
