#include "munes/mapping/loop_closure.hpp"

#include <chrono>
#include <cmath>

#include "munes/core/statistics.hpp"
#include "munes/odometry/local_map.hpp"
#include "munes/odometry/registration.hpp"

namespace munes::mapping {
namespace {

using Clock = std::chrono::steady_clock;

Eigen::Matrix3d yaw_rotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// The keyframe's attitude without its heading: levels the cloud.
Eigen::Matrix3d tilt_of(const Eigen::Isometry3d& pose) {
  return yaw_rotation(-yaw_of(pose)) * pose.linear();
}

// The keyframe's points turned level (z up), the sensor at the origin.
std::vector<loop::LevelPoint> level_points(const KeyframeRecord& k, const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3f tilt = tilt_of(pose).cast<float>();
  std::vector<loop::LevelPoint> pts;
  pts.reserve(k.points.size());
  for (const LocalPoint& p : k.points) pts.push_back(tilt * Eigen::Vector3f(p.x, p.y, p.z));
  return pts;
}

std::vector<Eigen::Vector3d> cloud_of(const KeyframeRecord& k) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(k.points.size());
  for (const LocalPoint& p : k.points) pts.emplace_back(p.x, p.y, p.z);
  return pts;
}

// Where the registration starts: the query's estimate where the walls put it
// within their own resolution of it (the estimate is the finer), else where
// the walls put it (the estimate has drifted, or the match is a look-alike
// place elsewhere, which the drift's radius then refuses); either way at the
// candidate's yaw and the estimate's height. Walls that fit as well along a
// ridge (a corridor) place nothing: the estimate.
Eigen::Vector3d start_position(const loop::LoopCandidate& c, const Eigen::Isometry3d& Tq,
                               const Eigen::Isometry3d& Tm, const LoopClosureConfig& cfg) {
  const Eigen::Matrix3d heading = yaw_rotation(yaw_of(Tm));
  const Eigen::Vector3d estimate = heading.transpose() * (Tq.translation() - Tm.translation());
  const Eigen::Vector2d walls = c.walls.offset.cast<double>();
  if (!c.walls.peaked(cfg.detector.max_runner_up) ||
      (estimate.head<2>() - walls).norm() <= 2 * cfg.detector.walls.cell_m)
    return Tq.translation();
  return Tm.translation() + heading * Eigen::Vector3d(walls.x(), walls.y(), estimate.z());
}

// Registers the query's cloud to the match's from the candidate's yaw and
// position (start_position), and judges the result.
io::MapLoop verify(const loop::LoopCandidate& c, const std::vector<KeyframeRecord>& keyframes,
                   const std::vector<Eigen::Isometry3d>& poses, double storey_m,
                   const LoopClosureConfig& cfg, VerifiedLoop* loop) {
  const KeyframeRecord &q = keyframes[c.query], &m = keyframes[c.match];
  const Eigen::Isometry3d &Tq = poses[c.query], &Tm = poses[c.match];
  io::MapLoop out;
  out.t_query = q.stamp, out.t_match = m.stamp, out.distance = c.distance;
  out.source = loop::to_string(c.source);
  out.search_radius_m = c.search_radius_m;
  out.yaw_deg = c.yaw_rad * 180 / M_PI;
  out.offset_m = c.walls.offset.norm();
  out.wall_overlap = c.walls.overlap;
  out.wall_runner_up = c.walls.runner_up;
  if (std::abs(Tq.translation().z() - Tm.translation().z()) > cfg.max_altitude_storeys * storey_m) {
    out.reason = "altitudes differ by more than half a storey";
    return out;
  }
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.linear() = yaw_rotation(yaw_of(Tm) + c.yaw_rad) * tilt_of(Tq);
  guess.translation() = start_position(c, Tq, Tm, cfg);
  const Eigen::Isometry3d initial = Tm.inverse() * guess;

  odometry::LocalMap map;
  map.update(cloud_of(m), Eigen::Vector3d::Zero());
  const odometry::RegistrationResult r =
      odometry::register_scan(cloud_of(q), map, initial, cfg.correspondence_m, cfg.kernel_m);
  out.fitness = r.source_points ? double(r.inliers) / r.source_points : 0.0;
  out.rms_m = r.rms_residual;
  const Eigen::Isometry3d graph = Tm.inverse() * Tq;
  out.correction_m = (r.pose.translation() - graph.translation()).norm();
  // Where the clouds cannot tell (along a corridor) the registration slides
  // freely: there the estimate says where the query stands.
  const Eigen::Matrix3d share =
      graph::constrained_share(r.translation_information, cfg.information_floor);
  const Eigen::Vector3d seen =
      graph.translation() + share * (r.pose.translation() - graph.translation());
  // The registration and the walls are two measures of one place: where the
  // registration ends farther from the walls' fit than their resolution, it
  // slid (a corridor's few features) or locked onto something else.
  const Eigen::Matrix3d heading = yaw_rotation(yaw_of(Tm));
  const Eigen::Vector2d registered =
      (heading.transpose() * Tm.linear() * r.pose.translation()).head<2>();
  const bool walls_agree =
      !c.walls.peaked(cfg.detector.max_runner_up) ||
      (registered - c.walls.offset.cast<double>()).norm() <= 2 * cfg.detector.walls.cell_m;
  const double turn = std::remainder(yaw_of(Tm * r.pose) - yaw_of(Tq), 2 * M_PI);
  if (r.failed)
    out.reason = "registration failed";
  else if (out.fitness < cfg.min_fitness)
    out.reason = "fitness below the threshold";
  else if (out.rms_m > cfg.max_rms_m)
    out.reason = "registration RMS above the threshold";
  else if (out.correction_m > c.search_radius_m)
    out.reason = "moves the query farther than the odometry can have drifted";
  else if (!walls_agree)
    out.reason = "the registration ends away from where the walls place the query";
  else if ((Tm.linear() * seen).head<2>().norm() > cfg.max_separation_m)
    out.reason = "the keyframes stand too far apart";
  else if (std::abs(turn) > cfg.max_yaw_disagreement_rad)
    out.reason = "turns the map's heading too far";
  else
    out.accepted = true;
  *loop = {c.match, c.query, r.pose, r.translation_information};
  return out;
}

}  // namespace

loop::LoopDescriptor describe_keyframe(const KeyframeRecord& k, const Eigen::Isometry3d& pose,
                                       double floor_below_m, const LoopClosureConfig& config) {
  const double below = std::isfinite(k.height_above_floor) ? k.height_above_floor : floor_below_m;
  return loop::make_loop_descriptor(level_points(k, pose), below, config.detector.context,
                                    config.detector.walls);
}

LoopSearch search_loops(const std::vector<KeyframeRecord>& keyframes,
                        const KeyframeDescriptors& descriptors, const LoopFloorLabels& labels,
                        const std::vector<Eigen::Isometry3d>& poses, double floor_below_m,
                        double storey_m, const LoopClosureConfig& cfg) {
  LoopSearch out;
  if (!cfg.enabled) return out;
  const bool made = descriptors.fit(cfg, keyframes.size());
  loop::LoopDetector detector(cfg.detector);
  out.queried.assign(keyframes.size(), false);
  double path = 0, tied_at = -1e300;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    if (k > 0) path += (poses[k].translation() - poses[k - 1].translation()).norm();
    if (cfg.detector.use_floor_labels && labels.label[k] == loop::kNoFloorLabel) continue;
    const auto t0 = Clock::now();
    loop::LoopDescriptor d = made ? descriptors.descriptors[k]
                                  : describe_keyframe(keyframes[k], poses[k], floor_below_m, cfg);
    const double made_ms = made ? descriptors.ms[k] : 0.0;
    const loop::LoopKeyframe place{k,
                                   keyframes[k].stamp,
                                   path,
                                   labels.label[k],
                                   poses[k].translation().head<2>(),
                                   yaw_of(poses[k]),
                                   labels.in_stairwell[k]};
    if (path - tied_at < cfg.loop_spacing_m || !detector.searches(place)) {
      detector.add(place, std::move(d));
      continue;
    }
    out.queried[k] = true;
    const std::optional<loop::LoopCandidate> c = detector.add_and_query(place, std::move(d));
    out.query_ms.push_back(made_ms +
                           std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!c) continue;
    VerifiedLoop loop;
    out.candidates.push_back(verify(*c, keyframes, poses, storey_m, cfg, &loop));
    if (out.candidates.back().accepted) {
      out.accepted.push_back(loop);
      tied_at = path;
    }
  }
  return out;
}

void add_loop_factors(graph::PoseGraph& graph, const std::vector<VerifiedLoop>& loops,
                      const LoopClosureConfig& c) {
  const double t2 = c.translation_sigma_m * c.translation_sigma_m;
  for (const VerifiedLoop& l : loops) {
    // The share of each direction the registration constrained, as the
    // odometry's factors weigh theirs; every direction keeps a little.
    const Eigen::Matrix3d share =
        graph::constrained_share(l.translation_information, c.information_floor);
    graph::Matrix6d information = graph::Matrix6d::Zero();
    information.topLeftCorner<3, 3>().diagonal().setConstant(1 / std::pow(c.rotation_sigma_rad, 2));
    information.bottomRightCorner<3, 3>() =
        0.5 * (share + share.transpose()) / t2 + 1e-6 / t2 * Eigen::Matrix3d::Identity();
    graph.add_loop(l.match, l.query, l.match_to_query, information);
  }
}

}  // namespace munes::mapping
