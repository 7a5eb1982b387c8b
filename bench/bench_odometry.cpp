// LiDAR odometry speed on one core: simulated full-resolution VLP-16 scans
// (28,800 beams, 0.2 deg, 10 Hz), stage by stage: 30 s of building1's tour
// (floors, a floor prior in view), and 30 s of its stairs run from 5 s
// before the first flight (a stairwell, the upright-surfaces prior on). The
// scans are simulated once, before timing; each benchmark iteration runs the
// whole sequence through a fresh pipeline.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "munes/odometry/lidar_odometry.hpp"
#include "munes/sim/simulate.hpp"

using namespace munes;

namespace {

/// 30 s of `scenario` (seed 1), from the start or from 5 s before the first
/// flight of stairs.
std::vector<Scan> simulated_scans(const std::string& scenario, bool from_stairs) {
  std::vector<Scan> out;
  sim::SimulationConfig c;
  c.scenario = scenario;
  c.seed = 1;
  if (!from_stairs) c.duration = 30;
  double t0 = 0;
  sim::SimulationSink sink;
  sink.on_motion = [&](const sim::Motion& m) {
    for (const sim::MotionSegment& s : m.segments)
      if (from_stairs && s.kind == "stairs") {
        t0 = s.t_start - 5;
        break;
      }
  };
  sink.on_scan = [&](const Scan& s) {
    const double t = s.stamp - c.epoch;
    if (t >= t0 && t < t0 + 30) out.push_back(s);
  };
  sim::simulate(sim::building_preset("building1"), c, sink);
  return out;
}

const std::vector<Scan>& tour_scans() {
  static const std::vector<Scan> scans = simulated_scans("tour", false);
  return scans;
}

const std::vector<Scan>& stairwell_scans() {
  static const std::vector<Scan> scans = simulated_scans("stairs", true);
  return scans;
}

/// range(0): TBB threads. `upright` false turns the upright-surfaces prior
/// off (its cost, measured in the same run).
void run_odometry(benchmark::State& state, const std::vector<Scan>& scans, bool upright = true) {
  tbb::global_control one_core(tbb::global_control::max_allowed_parallelism,
                               static_cast<std::size_t>(state.range(0)));
  odometry::StageTimes sum;
  std::size_t n = 0, points = 0, source = 0;
  odometry::OdometrySummary summary;
  for (auto _ : state) {
    odometry::OdometryConfig config;
    config.keep_keyframes = false;
    if (!upright) config.upright = {};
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
    summary = odom.summary();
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
  // Shares of scans registered more than once (the extra searches' cause).
  const double accepted = std::max<std::size_t>(1, summary.accepted);
  state.counters["redeskewed"] = summary.redeskewed / accepted;
  state.counters["widened"] = summary.widened / accepted;
  state.counters["yaw_probed"] = summary.turn_probe_tries / accepted;
}

void BM_OdometryPerScan(benchmark::State& state) { run_odometry(state, tour_scans()); }
/// range(1): 1 with the upright-surfaces prior, 0 without.
void BM_OdometryStairwell(benchmark::State& state) {
  run_odometry(state, stairwell_scans(), state.range(1) != 0);
}

}  // namespace

BENCHMARK(BM_OdometryPerScan)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_OdometryStairwell)
    ->Args({1, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_MAIN();
