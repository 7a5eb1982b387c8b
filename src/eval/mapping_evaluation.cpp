#include "munes/eval/mapping_evaluation.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <optional>

#include "munes/eval/trajectory_metrics.hpp"
#include "munes/mapping/map_assembly.hpp"
#include "munes/sim/building.hpp"

namespace munes::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mean sensor z over a plateau, its edges trimmed (the robot steps on and off it).
double plateau_z(const Trajectory& t, double t0, double t1, double trim_s = 2.0) {
  double sum = 0;
  int n = 0;
  for (const StampedPose& p : t.poses())
    if (p.stamp >= t0 + trim_s && p.stamp <= t1 - trim_s) sum += p.position.z(), ++n;
  return n ? sum / n : kNaN;
}

// Unit normal of a floor's ground points within 0.1 m of its level.
Eigen::Vector3d floor_normal(const std::vector<io::MapPoint>& ground, int label, double z) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  double n = 0;
  for (const io::MapPoint& p : ground) {
    if (p.floor != label || std::abs(p.z - z) > 0.1) continue;
    const Eigen::Vector3d q(p.x, p.y, p.z);
    sum += q, outer += q * q.transpose(), n += 1;
  }
  if (n < 3) return Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d mean = sum / n;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(outer / n - mean * mean.transpose());
  Eigen::Vector3d normal = eig.eigenvectors().col(0);
  return normal.z() < 0 ? Eigen::Vector3d(-normal) : normal;
}

}  // namespace

MapMetrics map_metrics(const mapping::MapResult& result, const sim::BuildingSpec& spec,
                       const sim::SimulationResult& run, const std::string& scenario) {
  MapMetrics m;
  const io::MapFolder& f = result.folder;
  const Trajectory truth(run.ground_truth), estimate(f.trajectory);
  m.floors = f.floors.size();
  m.transitions = f.transitions.size();
  m.elevators = f.elevators.size();
  m.loops_closed = f.loops.has_value();
  m.loops = detector_metrics(result, run);

  // Table 1's elevation error.
  const auto& segments = run.motion.segments;
  std::vector<const sim::MotionSegment*> plateaus;
  for (const sim::MotionSegment& s : segments)
    if (s.kind == "floor") plateaus.push_back(&s);
  if (scenario == "same-floor" || plateaus.size() < 2) {
    const double z_est0 = estimate.poses().front().position.z();
    const double z_true0 = truth.pose_at(estimate.poses().front().stamp).position.z();
    double sum = 0;
    for (const StampedPose& p : estimate.poses())
      sum += std::abs((p.position.z() - z_est0) - (truth.pose_at(p.stamp).position.z() - z_true0));
    m.elevation_error_m = sum / estimate.poses().size();
  } else {
    const double e = run.epoch;
    const sim::MotionSegment &a = *plateaus.front(), &b = *plateaus.back();
    const double dz_est = plateau_z(estimate, e + b.t_start, e + b.t_end) -
                          plateau_z(estimate, e + a.t_start, e + a.t_end);
    const double dz_true =
        plateau_z(truth, e + b.t_start, e + b.t_end) - plateau_z(truth, e + a.t_start, e + a.t_end);
    m.elevation_error_m = std::abs(dz_est - dz_true);
  }

  m.ate_m = absolute_trajectory_error(associate(truth, estimate)).rmse_m;

  // Floors: labels, altitudes relative to the start floor, planes.
  std::vector<int> visited = run.floors_visited;
  std::sort(visited.begin(), visited.end());
  visited.erase(std::unique(visited.begin(), visited.end()), visited.end());
  m.floors_match = f.floors.size() == visited.size();
  const int start = plateaus.empty() ? spec.lowest_floor : plateaus.front()->floor;
  std::vector<Eigen::Vector3d> normals;
  for (const io::MapFloor& floor : f.floors) {
    if (std::find(visited.begin(), visited.end(), floor.index) == visited.end())
      m.floors_match = false;
    else
      m.floor_altitude_error_m =
          std::max(m.floor_altitude_error_m,
                   std::abs(floor.altitude_m - (spec.floor_z(floor.index) - spec.floor_z(start))));
    normals.push_back(floor_normal(f.ground, floor.index, floor.ground_z_m));
    const mapping::GroundPlane plane =
        mapping::fit_floor_plane(f.ground, floor.index, floor.ground_z_m);
    m.max_ground_std_m = std::max(m.max_ground_std_m, plane.std_m);
  }
  if (!m.floors_match) m.floor_altitude_error_m = kNaN;
  for (std::size_t i = 0; i < normals.size(); ++i)
    for (std::size_t j = i + 1; j < normals.size(); ++j)
      m.max_tilt_deg = std::max(m.max_tilt_deg,
                                std::acos(std::min(1.0, normals[i].dot(normals[j]))) * 180 / M_PI);
  if (normals.size() == 1) m.max_tilt_deg = std::acos(std::min(1.0, normals[0].z())) * 180 / M_PI;
  return m;
}

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd r;
  r.n = v.size();
  if (v.empty()) return {kNaN, kNaN, 0};
  for (double x : v) r.mean += x;
  r.mean /= v.size();
  for (double x : v) r.std += (x - r.mean) * (x - r.mean);
  r.std = v.size() > 1 ? std::sqrt(r.std / (v.size() - 1)) : 0.0;
  return r;
}

std::vector<MappingRunMetrics> evaluate_mapping(const MappingEvaluationOptions& o) {
  struct Job {
    std::string building, scenario;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  for (const std::string& b : o.buildings)
    for (const std::string& s : o.scenarios)
      for (int k = 0; k < o.seeds; ++k) jobs.push_back({b, s, o.first_seed + k});
  std::vector<MappingRunMetrics> out(jobs.size());
  std::mutex report;
  tbb::parallel_for(
      std::size_t{0}, jobs.size(),
      [&](std::size_t i) {
        const Job& job = jobs[i];
        const sim::BuildingSpec spec = sim::building_from_name_or_file(job.building);
        sim::SimulationConfig cfg;
        cfg.scenario = job.scenario;
        cfg.seed = job.seed;
        cfg.lidar.azimuth_step_deg = o.azimuth_step_deg;
        cfg.mount = o.mount;
        mapping::MappingConfig mc = o.mapping;
        // The start floor's label as the building numbers it (a user gives it too).
        const sim::BuildingGeometry geometry = sim::build_geometry(spec);
        mc.baro.start_floor =
            sim::plan_scenario(spec, geometry, job.scenario, job.seed, 0, cfg.motion)
                .segments.front()
                .floor;
        mapping::Mapper mapper(mc);
        double wall = 0;
        sim::SimulationSink sink;
        sink.on_scan = [&](const Scan& s) {
          const auto t = std::chrono::steady_clock::now();
          mapper.add_scan(s);
          wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        };
        sink.on_pressure = [&](const PressureSample& p) { mapper.add_pressure(p); };
        const sim::SimulationResult run = sim::simulate(spec, cfg, sink);
        MappingRunMetrics& m = out[i];
        m.building = job.building, m.scenario = job.scenario, m.seed = job.seed;
        m.duration_s = run.motion.duration;
        m.scans = run.scans;
        const auto t = std::chrono::steady_clock::now();
        // The metrics hold in any frame; the routes are planned in the building's.
        std::optional<Eigen::Isometry3d> frame = o.mapping.first_pose;
        if (o.check_routes && !run.ground_truth.empty())
          frame = run.ground_truth.front().isometry();
        const mapping::MapResult mapped = mapper.finish(true, frame);
        m.munes = map_metrics(mapped, spec, run, job.scenario);
        m.lidar_only = map_metrics(mapper.finish(false), spec, run, job.scenario);
        m.wall_s =
            wall + std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        if (mc.loops.enabled) {  // the same run's map without them, for comparison
          mapping::LoopClosureConfig off = mc.loops;
          off.enabled = false;
          mapper.set_loop_closure(off);
          m.ate_without_loops_m = map_metrics(mapper.finish(true), spec, run, job.scenario).ate_m;
        }
        // Not in wall_s: planning is not mapping.
        if (o.check_routes) m.routes = map_route_metrics(mapped.folder, spec, run, o.routes);
        if (o.on_run) {
          const std::lock_guard<std::mutex> lock(report);
          o.on_run(m);
        }
      },
      tbb::simple_partitioner());
  return out;
}

}  // namespace munes::eval
