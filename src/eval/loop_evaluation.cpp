#include "munes/eval/loop_evaluation.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <map>
#include <mutex>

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

}  // namespace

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
    const bool right = same_place(where[q], truth.pose_at(l.t_match).position, radius);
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

AcceptedLoops accepted_loops(const mapping::MapResult& result, const sim::SimulationResult& run,
                             double radius) {
  AcceptedLoops out;
  if (!result.folder.loops) return out;
  const Trajectory truth(run.ground_truth);
  for (const io::MapLoop& l : *result.folder.loops)
    if (l.accepted) {
      ++out.accepted;
      out.false_accepted +=
          !same_place(truth.pose_at(l.t_query).position, truth.pose_at(l.t_match).position, radius);
    }
  return out;
}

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
        m.ate_without_loops_m =
            absolute_trajectory_error(
                associate(truth, Trajectory(mapper.finish(true).folder.trajectory)))
                .rmse_m;
        for (const bool labels : {true, false}) {
          mapping::LoopClosureConfig loops = mc.loops;
          loops.enabled = true;
          loops.detector.use_floor_labels = labels;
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
