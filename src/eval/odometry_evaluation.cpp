#include "munes/eval/odometry_evaluation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "munes/eval/trajectory_metrics.hpp"

namespace munes::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool inside_elevator(double stamp, const std::vector<sim::MotionSegment>& segments, double epoch) {
  for (const sim::MotionSegment& s : segments)
    if (s.kind == "elevator" && stamp >= epoch + s.t_start && stamp <= epoch + s.t_end) return true;
  return false;
}

/// RPE over each maximal run of pairs outside elevator segments, pooled.
void elevator_free_rpe(const std::vector<PosePair>& pairs,
                       const std::vector<sim::MotionSegment>& segments, double epoch,
                       OdometryRunMetrics& m) {
  double translation = 0, rotation = 0;
  std::size_t count = 0;
  std::vector<PosePair> piece;
  auto flush = [&] {
    if (piece.size() > 1) {
      const RpeResult r = relative_pose_error(piece);
      if (r.segments > 0) {
        translation += r.translation_percent * r.segments;
        rotation += r.rotation_deg_per_m * r.segments;
        count += r.segments;
      }
    }
    piece.clear();
  };
  for (const PosePair& p : pairs) {
    if (inside_elevator(p.stamp, segments, epoch))
      flush();
    else
      piece.push_back(p);
  }
  flush();
  m.rpe_segments = count;
  m.rpe_translation_percent = count ? translation / count : kNaN;
  m.rpe_rotation_deg_per_m = count ? rotation / count : kNaN;
}

}  // namespace

OdometryRunMetrics odometry_metrics(const Trajectory& ground_truth, const Trajectory& estimate,
                                    const std::vector<sim::MotionSegment>& segments, double epoch) {
  OdometryRunMetrics m;
  m.scans = estimate.poses().size();
  if (estimate.empty() || ground_truth.empty()) return m;
  // Put the estimate into the world frame through the first pose.
  const double t0 = estimate.poses().front().stamp;
  const Eigen::Isometry3d to_world =
      ground_truth.pose_at(t0).isometry() * estimate.poses().front().isometry().inverse();
  std::vector<StampedPose> world;
  world.reserve(estimate.poses().size());
  for (const StampedPose& p : estimate.poses()) {
    const Eigen::Isometry3d T = to_world * p.isometry();
    StampedPose q;
    q.stamp = p.stamp;
    q.position = T.translation();
    q.orientation = Eigen::Quaterniond(T.linear());
    world.push_back(q);
  }
  const Trajectory est(world);
  for (std::size_t i = 1; i < world.size(); ++i)
    m.path_length_m += (world[i].position - world[i - 1].position).norm();

  elevator_free_rpe(associate(ground_truth, est), segments, epoch, m);

  for (const sim::MotionSegment& s : segments) {
    const double a = epoch + s.t_start, b = epoch + s.t_end;
    if (b < est.start_time() || a > est.end_time()) continue;
    if (s.kind == "stairs") {
      const double true_dz =
          ground_truth.pose_at(b).position.z() - ground_truth.pose_at(a).position.z();
      const double est_dz = est.pose_at(b).position.z() - est.pose_at(a).position.z();
      m.stairs_dz_errors_m.push_back(std::abs(est_dz - true_dz));
    } else if (s.kind == "elevator") {
      // The ride: while the true altitude is off both its start and end value.
      const double z_a = ground_truth.pose_at(a).position.z();
      const double z_b = ground_truth.pose_at(b).position.z();
      double ride_start = kNaN, ride_end = kNaN;
      for (const StampedPose& g : ground_truth.poses()) {
        if (g.stamp < a || g.stamp > b) continue;
        if (std::isnan(ride_start) && std::abs(g.position.z() - z_a) > 1e-3) ride_start = g.stamp;
        if (std::abs(g.position.z() - z_b) > 1e-3) ride_end = g.stamp;
      }
      if (std::isnan(ride_start) || std::isnan(ride_end)) continue;
      const Eigen::Vector3d origin = est.pose_at(ride_start).position;
      double worst = 0;
      for (const StampedPose& p : world)
        if (p.stamp >= ride_start && p.stamp <= ride_end)
          worst = std::max(worst, (p.position - origin).norm());
      worst = std::max(worst, (est.pose_at(ride_end).position - origin).norm());
      m.elevator_motion_m.push_back(worst);
    }
  }
  return m;
}

OdometryRunMetrics evaluate_odometry_run(const sim::BuildingSpec& building,
                                         const sim::SimulationConfig& simulation,
                                         const odometry::OdometryConfig& config) {
  odometry::OdometryConfig c = config;
  c.keep_keyframes = false;
  odometry::LidarOdometry odom(c);
  sim::SimulationSink sink;
  sink.on_scan = [&](const Scan& scan) { odom.process(scan); };
  const sim::SimulationResult sim = sim::simulate(building, simulation, sink);
  OdometryRunMetrics m = odometry_metrics(
      Trajectory(sim.ground_truth), Trajectory(odom.trajectory()), sim.motion.segments, sim.epoch);
  m.building = building.name;
  m.scenario = simulation.scenario;
  m.seed = simulation.seed;
  m.duration_s = sim.motion.duration;
  m.degenerate_scans = odom.summary().degenerate;
  m.odometry_ms_per_scan =
      odom.summary().accepted ? odom.summary().total_ms / odom.summary().accepted : 0;
  return m;
}

std::vector<OdometryRunMetrics> evaluate_odometry(const OdometryEvaluationOptions& o) {
  std::vector<OdometryRunMetrics> runs;
  for (const std::string& name : o.buildings) {
    const sim::BuildingSpec spec = sim::building_from_name_or_file(name);
    for (const std::string& scenario : o.scenarios)
      for (int k = 0; k < o.seeds; ++k) {
        sim::SimulationConfig c;
        c.scenario = scenario;
        c.seed = o.first_seed + k;
        c.duration = o.duration;
        c.lidar.azimuth_step_deg = o.azimuth_step_deg;
        OdometryRunMetrics m = evaluate_odometry_run(spec, c);
        m.building = name;
        if (o.on_run) o.on_run(m);
        runs.push_back(std::move(m));
      }
  }
  return runs;
}

namespace {

struct MeanWorst {
  double sum = 0, worst = kNaN;
  std::size_t n = 0;
  void add(double v) {
    if (std::isnan(v)) return;
    sum += v;
    ++n;
    worst = std::isnan(worst) ? v : std::max(worst, v);
  }
  double mean() const { return n ? sum / n : kNaN; }
};

}  // namespace

std::vector<OdometryCellSummary> summarize_odometry(const std::vector<OdometryRunMetrics>& runs) {
  std::vector<OdometryCellSummary> out;
  std::vector<std::array<MeanWorst, 4>> acc;
  for (const OdometryRunMetrics& r : runs) {
    auto it = std::find_if(out.begin(), out.end(), [&](const OdometryCellSummary& c) {
      return c.building == r.building && c.scenario == r.scenario;
    });
    if (it == out.end()) {
      out.push_back({r.building, r.scenario});
      acc.emplace_back();
      it = out.end() - 1;
    }
    auto& a = acc[it - out.begin()];
    ++it->runs;
    if (r.rpe_segments > 0) a[0].add(r.rpe_translation_percent);
    for (double e : r.stairs_dz_errors_m) a[1].add(e);
    for (double e : r.elevator_motion_m) a[2].add(e);
    a[3].add(r.odometry_ms_per_scan);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].rpe_mean = acc[i][0].mean();
    out[i].rpe_worst = acc[i][0].worst;
    out[i].stairs_dz_mean = acc[i][1].mean();
    out[i].stairs_dz_worst = acc[i][1].worst;
    out[i].elevator_motion_mean = acc[i][2].mean();
    out[i].elevator_motion_worst = acc[i][2].worst;
    out[i].ms_per_scan_mean = acc[i][3].mean();
  }
  return out;
}

}  // namespace munes::eval
