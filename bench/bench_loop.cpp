// Loop search per keyframe (issue 23's "time per query": descriptor plus
// search, one core): Scan Context of a simulated VLP-16 keyframe cloud
// (building1, 5 cm voxels as the mapper keeps them), then the ring-key
// search and full comparison against a floor's tree of 2000 keyframes.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "munes/loop/loop_detector.hpp"
#include "munes/mapping/keyframe_store.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/simulate.hpp"

namespace {

using munes::loop::LevelPoint;

// The descriptors of one query read a cloud the mapper has just levelled,
// so it is in the cache: the timed loops cycle through a few clouds only
// (cycling through all of them times the memory bus instead).
constexpr std::size_t kHotClouds = 4;

// Keyframe clouds of 20 s of building1's tour, levelled (the mount is level).
const std::vector<std::vector<LevelPoint>>& clouds() {
  static const std::vector<std::vector<LevelPoint>> out = [] {
    std::vector<std::vector<LevelPoint>> c;
    munes::sim::SimulationConfig cfg;
    cfg.scenario = "tour";
    cfg.seed = 1;
    cfg.duration = 20;
    munes::sim::SimulationSink sink;
    sink.on_scan = [&](const munes::Scan& s) {
      std::vector<LevelPoint> pts;
      for (const auto& p : munes::mapping::downsample(s, 0.05)) pts.emplace_back(p.x, p.y, p.z);
      c.push_back(std::move(pts));
    };
    munes::sim::simulate(munes::sim::building_from_name_or_file("building1"), cfg, sink);
    return c;
  }();
  return out;
}

void BM_ScanContext(benchmark::State& state) {
  const auto& c = clouds();
  std::size_t i = 0, points = 0;
  for (auto _ : state) {
    const auto& cloud = c[i++ % kHotClouds];
    points += cloud.size();
    benchmark::DoNotOptimize(munes::loop::make_scan_context(cloud, 0.75));
  }
  state.counters["points"] = static_cast<double>(points) / state.iterations();
}
BENCHMARK(BM_ScanContext)->Unit(benchmark::kMicrosecond);

void BM_WallImage(benchmark::State& state) {
  const auto& c = clouds();
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(munes::loop::make_wall_image(c[i++ % kHotClouds], 0.75));
}
BENCHMARK(BM_WallImage)->Unit(benchmark::kMicrosecond);

// One candidate's walls laid on the query's: a keyframe against one 1 s older.
void BM_PlaceOffset(benchmark::State& state) {
  const auto& c = clouds();
  std::vector<munes::loop::WallImage> images;
  for (const auto& cloud : c) images.push_back(munes::loop::make_wall_image(cloud, 0.75));
  std::size_t i = 10;
  for (auto _ : state) {
    const std::size_t q = i++ % images.size();
    benchmark::DoNotOptimize(munes::loop::place_offset(
        images[q], images[(q + images.size() - 10) % images.size()], 0.0));
  }
}
BENCHMARK(BM_PlaceOffset)->Unit(benchmark::kMicrosecond);

void BM_LoopQuery(benchmark::State& state) {
  const auto& c = clouds();
  munes::loop::LoopDetector detector;
  std::size_t id = 0;
  double t = 0;
  // A floor's worth of older keyframes: the clouds at many headings.
  for (int k = 0; k < 2000; ++k, t += 1) {
    const Eigen::Matrix3f turn =
        Eigen::AngleAxisf(0.37f * k, Eigen::Vector3f::UnitZ()).toRotationMatrix();
    std::vector<LevelPoint> pts;
    for (const LevelPoint& p : c[k % c.size()]) pts.push_back(turn * p);
    detector.add(
        {id++, t, t, 1, Eigen::Vector2d(k, 0), 0.0},
        {munes::loop::make_scan_context(pts, 0.75), munes::loop::make_wall_image(pts, 0.75)});
  }
  t += 1000;  // every one of them outside the exclusion window
  std::size_t i = 0, found = 0;
  for (auto _ : state) {
    t += 1;
    const auto& cloud = c[i++ % kHotClouds];
    const auto candidate = detector.add_and_query(
        {id++, t, t, 1, Eigen::Vector2d(-1000.0, 0), 0.0},
        {munes::loop::make_scan_context(cloud, 0.75), munes::loop::make_wall_image(cloud, 0.75)});
    found += candidate.has_value();
  }
  state.counters["found"] = static_cast<double>(found) / state.iterations();
}
BENCHMARK(BM_LoopQuery)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
