#include "munes/eval/loop_evaluation.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

#include "munes/core/statistics.hpp"
#include "munes/core/trajectory.hpp"
#include "munes/eval/trajectory_metrics.hpp"
#include "munes/sim/building.hpp"

namespace munes::eval {
namespace {

// Two true sensor positions are one place: within `radius` horizontally,
// and on one floor (less than a metre apart in height; storeys are 3-4 m).
bool same_place(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  return (a - b).head<2>().norm() <= radius && std::abs(a.z() - b.z()) < 1.0;
}

double ratio(std::size_t a, std::size_t b) { return b ? double(a) / b : 0.0; }

// A loop whose two keyframes truly are one place.
bool true_loop(const Trajectory& truth, const io::MapLoop& l, double radius) {
  return same_place(truth.pose_at(l.t_query).position, truth.pose_at(l.t_match).position, radius);
}

LoopSourceMetrics& operator+=(LoopSourceMetrics& a, const LoopSourceMetrics& b) {
  a.accepted += b.accepted, a.false_accepted += b.false_accepted;
  a.revisits_closed += b.revisits_closed;
  return a;
}

constexpr int kNoFloor = std::numeric_limits<int>::min();

// The truth sampled evenly, each sample's floor (kNoFloor inside a floor change).
struct Samples {
  double t0 = 0, dt = 0;
  std::vector<Eigen::Vector3d> where;
  std::vector<int> floor;
};

Samples sample_truth(const sim::SimulationResult& run, double rate_hz) {
  Samples s;
  if (run.ground_truth.empty()) return s;
  const Trajectory truth(run.ground_truth);
  s.t0 = truth.start_time(), s.dt = 1.0 / rate_hz;
  const auto n = static_cast<std::size_t>(std::floor((truth.end_time() - s.t0) / s.dt + 1e-9)) + 1;
  const auto& segments = run.motion.segments;  // in time order, relative stamps
  std::size_t seg = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = s.t0 + i * s.dt;
    s.where.push_back(truth.pose_at(t).position);
    while (seg < segments.size() && segments[seg].t_end < t - run.epoch) ++seg;
    const bool on_floor = seg < segments.size() && segments[seg].kind == "floor" &&
                          segments[seg].t_start <= t - run.epoch;
    s.floor.push_back(on_floor ? segments[seg].floor : kNoFloor);
  }
  return s;
}

}  // namespace

std::vector<Revisit> find_revisits(const sim::SimulationResult& run, const RevisitRule& rule) {
  const Samples s = sample_truth(run, rule.rate_hz);
  const std::size_t n = s.where.size();
  const auto age = static_cast<std::size_t>(std::llround(rule.min_age_s * rule.rate_hz));
  const auto shortest = static_cast<std::size_t>(std::llround(rule.min_duration_s * rule.rate_hz));
  const double r = rule.radius_m;
  // When the robot first went more than r from each sample's place (n: never).
  std::vector<std::size_t> left(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n && left[i] == n; ++j)
      if (!same_place(s.where[j], s.where[i], r)) left[i] = j;
  // The places at least `age` samples old, in cells r wide of their floor.
  using Cell = std::tuple<int, long, long>;
  const auto cell = [&](std::size_t i, long dx, long dy) {
    return Cell{s.floor[i], static_cast<long>(std::floor(s.where[i].x() / r)) + dx,
                static_cast<long>(std::floor(s.where[i].y() / r)) + dy};
  };
  std::map<Cell, std::vector<std::size_t>> old;
  const auto revisiting = [&](std::size_t i) {
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = old.find(cell(i, dx, dy));
        if (it != old.end())
          for (const std::size_t j : it->second)
            if (left[j] < i && same_place(s.where[i], s.where[j], r)) return true;
      }
    return false;
  };
  std::vector<Revisit> out;
  std::size_t first = 0, run_length = 0;  // the current stretch of revisiting samples
  for (std::size_t i = 0; i <= n; ++i) {
    if (i < n && i >= age && s.floor[i - age] != kNoFloor)
      old[cell(i - age, 0, 0)].push_back(i - age);
    if (i < n && s.floor[i] != kNoFloor && revisiting(i)) {
      if (!run_length++) first = i;
      continue;
    }
    if (run_length >= shortest)
      out.push_back({s.t0 + first * s.dt, s.t0 + (first + run_length) * s.dt, s.floor[first]});
    run_length = 0;
  }
  return out;
}

DetectorMetrics& DetectorMetrics::operator+=(const DetectorMetrics& other) {
  static_cast<LoopSourceMetrics&>(*this) += other;
  revisits += other.revisits;
  for (const auto& [source, m] : other.by_source) by_source[source] += m;
  return *this;
}

DetectorMetrics detector_metrics(const mapping::MapResult& result, const sim::SimulationResult& run,
                                 const RevisitRule& rule) {
  DetectorMetrics m;
  for (const char* source : {"position", "scan_context"}) m.by_source[source];
  const std::vector<Revisit> revisits = find_revisits(run, rule);
  m.revisits = revisits.size();
  if (!result.folder.loops) return m;
  const Trajectory truth(run.ground_truth);
  std::vector<std::set<std::string>> closed_by(revisits.size());  // the sources that closed each
  for (const io::MapLoop& l : *result.folder.loops) {
    if (!l.accepted) continue;
    const bool right = true_loop(truth, l, rule.radius_m);
    for (LoopSourceMetrics* c : {static_cast<LoopSourceMetrics*>(&m), &m.by_source[l.source]})
      ++c->accepted, c->false_accepted += !right;
    for (std::size_t k = 0; k < revisits.size() && right; ++k)
      if (l.t_query >= revisits[k].t_start && l.t_query < revisits[k].t_end)
        closed_by[k].insert(l.source);
  }
  for (const auto& sources : closed_by) {
    m.revisits_closed += !sources.empty();
    for (const std::string& source : sources) ++m.by_source[source].revisits_closed;
  }
  return m;
}

LoopDetectionMetrics loop_metrics(const mapping::MapResult& result,
                                  const sim::SimulationResult& run,
                                  const mapping::LoopClosureConfig& config, double radius) {
  LoopDetectionMetrics m;
  const Trajectory truth(run.ground_truth);
  const auto& kf = result.folder.keyframes;
  std::vector<Eigen::Vector3d> where;
  std::vector<double> path;
  for (std::size_t k = 0; k < kf.size(); ++k) {
    where.push_back(truth.pose_at(kf[k].stamp).position);
    path.push_back(k ? path.back() + (kf[k].position - kf[k - 1].position).norm() : 0.0);
  }
  std::map<double, const io::MapLoop*> by_query;
  if (result.folder.loops)
    for (const io::MapLoop& l : *result.folder.loops) by_query[l.t_query] = &l;
  const auto& ex = config.detector;
  std::size_t found = 0, found_verified = 0;
  const auto queried = [&](std::size_t k) {
    return k < result.loop_queried.size() && result.loop_queried[k];
  };
  for (std::size_t q = 0; q < kf.size(); ++q) {
    if (!queried(q)) continue;
    ++m.queries;
    bool matchable = false;
    for (std::size_t c = 0; c < q && !matchable; ++c)
      matchable = queried(c) && kf[q].stamp - kf[c].stamp > ex.exclude_recent_s &&
                  path[q] - path[c] > ex.exclude_path_m && same_place(where[q], where[c], radius);
    m.matchable += matchable;
    const auto it = by_query.find(kf[q].stamp);
    if (it == by_query.end()) continue;
    const io::MapLoop& l = *it->second;
    const bool right = true_loop(truth, l, radius);
    ++m.detections, m.true_detections += right;
    if (l.accepted) ++m.accepted, m.true_accepted += right;
    if (matchable && right) ++found, found_verified += l.accepted;
  }
  m.precision = ratio(m.true_detections, m.detections);
  m.precision_verified = ratio(m.true_accepted, m.accepted);
  m.recall = ratio(found, m.matchable);
  m.recall_verified = ratio(found_verified, m.matchable);
  m.time_ms = result.summary.loop_query_ms;
  m.ate_m =
      absolute_trajectory_error(associate(truth, Trajectory(result.folder.trajectory))).rmse_m;
  return m;
}

// The tours of the building of five identical floors (the hard case for
// loop closure) and of the campus building, one seed each.
Table2Runs table2_runs() { return {{"tower5", "campus"}, 1, 1}; }

std::vector<LoopRunMetrics> evaluate_loops(
    const std::vector<std::string>& buildings, int seeds, std::uint64_t first_seed,
    double azimuth_step_deg, const std::function<void(const LoopRunMetrics&)>& on_run) {
  std::vector<std::pair<std::string, std::uint64_t>> jobs;
  for (const std::string& b : buildings)
    for (int k = 0; k < seeds; ++k) jobs.push_back({b, first_seed + k});
  std::vector<LoopRunMetrics> out(jobs.size());
  std::mutex report;
  tbb::parallel_for(
      std::size_t{0}, jobs.size(),
      [&](std::size_t i) {
        const sim::BuildingSpec spec = sim::building_from_name_or_file(jobs[i].first);
        sim::SimulationConfig cfg;
        cfg.scenario = "tour";
        cfg.seed = jobs[i].second;
        cfg.lidar.azimuth_step_deg = azimuth_step_deg;
        mapping::MappingConfig mc;
        mc.baro.start_floor =
            sim::plan_scenario(spec, sim::build_geometry(spec), "tour", cfg.seed, 0, cfg.motion)
                .segments.front()
                .floor;
        mapping::Mapper mapper(mc);
        sim::SimulationSink sink;
        sink.on_scan = [&](const Scan& s) { mapper.add_scan(s); };
        sink.on_pressure = [&](const PressureSample& p) { mapper.add_pressure(p); };
        const sim::SimulationResult run = sim::simulate(spec, cfg, sink);
        LoopRunMetrics& m = out[i];
        m.building = jobs[i].first, m.seed = jobs[i].second;
        const Trajectory truth(run.ground_truth);
        mapping::LoopClosureConfig off = mc.loops;
        off.enabled = false;
        mapper.set_loop_closure(off);
        m.ate_without_loops_m =
            absolute_trajectory_error(
                associate(truth, Trajectory(mapper.finish(true).folder.trajectory)))
                .rmse_m;
        for (const bool labels : {true, false}) {
          mapping::LoopClosureConfig loops = mc.loops;
          loops.enabled = true;
          loops.detector.use_floor_labels = labels;
          // The paper's experiment: Scan Context alone, every query verified.
          loops.detector.use_positions = false;
          loops.loop_spacing_m = 0;
          mapper.set_loop_closure(loops);
          (labels ? m.with_labels : m.without_labels) =
              loop_metrics(mapper.finish(true), run, loops);
        }
        if (on_run) {
          const std::lock_guard<std::mutex> lock(report);
          on_run(m);
        }
      },
      tbb::simple_partitioner());
  return out;
}

}  // namespace munes::eval
