#include "munes/odometry/lidar_odometry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace munes::odometry {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point& t) {
  const Clock::time_point now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

RegistrationQuality quality_of(const RegistrationResult& r) {
  RegistrationQuality q;
  q.correspondences = r.correspondences;
  q.source_points = r.source_points;
  q.rms_residual = r.rms_residual;
  q.iterations = r.iterations;
  q.converged = r.converged;
  q.failed = r.failed;
  q.degeneracy = r.degeneracy;
  return q;
}

Scan deskewed_scan(const Scan& input, const std::vector<PointXYZIRT>& points,
                   const std::vector<Eigen::Vector3d>& deskewed) {
  Scan out;
  out.stamp = input.stamp;
  out.frame_id = input.frame_id;
  out.has_ring = input.has_ring;
  out.has_time = input.has_time;
  out.points = points;
  for (std::size_t i = 0; i < points.size(); ++i) {
    out.points[i].x = static_cast<float>(deskewed[i].x());
    out.points[i].y = static_cast<float>(deskewed[i].y());
    out.points[i].z = static_cast<float>(deskewed[i].z());
  }
  return out;
}

double rms_range(const std::vector<Eigen::Vector3d>& points) {
  double sum = 0;
  for (const Eigen::Vector3d& p : points) sum += p.squaredNorm();
  return points.empty() ? 0.0 : std::sqrt(sum / points.size());
}

}  // namespace

LidarOdometry::LidarOdometry(const OdometryConfig& config,
                             std::function<void(const std::string&)> warn)
    : config_(config), warn_(std::move(warn)), map_(config.map), threshold_(config.threshold) {}

LidarOdometry::PreparedScan LidarOdometry::prepare(const std::vector<PointXYZIRT>& cropped,
                                                   const Eigen::Isometry3d& motion, double dt,
                                                   double reference_time, bool deskew_points,
                                                   StageTimes* times) const {
  Clock::time_point t = Clock::now();
  PreparedScan out;
  out.motion = motion;
  out.deskewed = deskew_points;
  out.points = deskew_points ? deskew(cropped, motion, dt, reference_time) : positions(cropped);
  times->deskew += ms_since(t);
  const double voxel = config_.map.voxel_size;
  const double frame_voxel = voxel * config_.map_voxel_factor;
  const auto pick = [](const std::vector<Eigen::Vector3d>& from,
                       const std::vector<std::uint32_t>& index, std::vector<Eigen::Vector3d>* to) {
    to->clear();
    to->reserve(index.size());
    for (const std::uint32_t i : index) to->push_back(from[i]);
  };
  out.frame_index = voxel_downsample_indices(out.points, frame_voxel);
  pick(out.points, out.frame_index, &out.frame);
  double source_voxel = voxel * config_.registration_voxel_factor;
  out.source_index = voxel_downsample_indices(out.frame, source_voxel);
  for (std::uint32_t& i : out.source_index) i = out.frame_index[i];
  const double step = config_.registration_grid_step;
  while (step > 0 && step < 1 && out.source_index.size() < config_.min_registration_points &&
         source_voxel > frame_voxel / 4) {
    source_voxel *= step;
    // At the map grid the answer is the frame itself (same points, same order).
    out.source_index = source_voxel == frame_voxel
                           ? out.frame_index
                           : voxel_downsample_indices(out.points, source_voxel);
  }
  pick(out.points, out.source_index, &out.source);
  times->downsample += ms_since(t);
  return out;
}

LidarOdometry::PreparedScan LidarOdometry::redeskew(const PreparedScan& prepared,
                                                    const std::vector<PointXYZIRT>& cropped,
                                                    const Eigen::Isometry3d& motion, double dt,
                                                    double reference_time,
                                                    StageTimes* times) const {
  Clock::time_point t = Clock::now();
  PreparedScan out;
  out.motion = motion;
  out.deskewed = true;
  out.frame_index = prepared.frame_index;
  out.source_index = prepared.source_index;
  const Deskewer deskewer(motion, dt, reference_time, sweep_duration(cropped));
  out.frame.reserve(out.frame_index.size());
  for (const std::uint32_t i : out.frame_index) out.frame.push_back(deskewer(cropped[i]));
  out.source.reserve(out.source_index.size());
  for (const std::uint32_t i : out.source_index) out.source.push_back(deskewer(cropped[i]));
  times->deskew += ms_since(t);
  return out;
}

void LidarOdometry::warn_once(const std::string& kind, const std::string& message) {
  if (std::find(warned_.begin(), warned_.end(), kind) != warned_.end()) return;
  warned_.push_back(kind);
  if (warn_) warn_(message);
}

void LidarOdometry::level_on_floor(const std::vector<Eigen::Vector3d>& frame,
                                   const Eigen::Isometry3d& motion, bool first,
                                   OdometryStep* step) {
  // Start gravity-aligned where a floor is seen: z of the odometry frame is
  // then up, and the level prior does not pull the first scans over.
  const std::optional<GroundPlane> ground = find_ground_plane(frame, config_.ground);
  if (!ground) return;
  levelled_ = true;
  if (config_.vertical.pivot_height < 0) pivot_height_ = ground->height;
  const Eigen::Matrix3d now =
      first ? Eigen::Matrix3d(pose_.linear()) : Eigen::Matrix3d((pose_ * motion).linear());
  const Eigen::Matrix3d turn =
      Eigen::Quaterniond::FromTwoVectors(now * ground->normal, Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  mount_rotation_ = turn * now;
  if (first) {
    pose_.linear() = mount_rotation_;
    return;
  }
  // The first scans saw no floor (a corner, a mount tilted so far that the
  // level search missed it): the frame so far is the first sensor's. Turned
  // level now, all of it, and the map begun again from this scan.
  constexpr double kLevelEnough = 0.1 * M_PI / 180;
  if (Eigen::AngleAxisd(turn).angle() < kLevelEnough) return;
  Eigen::Isometry3d reframe = Eigen::Isometry3d::Identity();
  reframe.linear() = turn;
  pose_ = reframe * pose_;
  for (StampedPose& p : trajectory_)
    p = StampedPose::from_isometry(p.stamp, reframe * p.isometry());
  for (Keyframe& k : keyframes_) k.pose = reframe * k.pose;
  last_keyframe_pose_ = reframe * last_keyframe_pose_;
  velocity_ = turn * velocity_;
  map_.clear();
  step->reframed = reframe;
  step->frame_levelled = true;
}

void LidarOdometry::update_enclosure(const Scan& scan, OdometryStep* step) {
  const double msd = transit::mean_squared_distance(scan, config_.enclosure);
  const bool was = enclosed_;
  if (!std::isnan(msd))
    enclosed_ = enclosed_ ? msd <= config_.enclosure.exit_threshold_m2
                          : msd < config_.enclosure.enter_threshold_m2;
  if (enclosed_ && !was) enclosed_since_ = scan.stamp;
  const bool ride_long = scan.stamp - enclosed_since_ >= config_.enclosure.min_duration_s;
  if (was && !enclosed_ && ride_long) {
    // The doors are opening: held until the scene stops changing (they are
    // open, and the robot waits for them), so that the new map does not
    // begin from a scan of moving door panels.
    if (door_opening_since_ < 0) door_opening_since_ = scan.stamp;
    const bool settled = !std::isnan(msd) && !std::isnan(last_msd_) &&
                         std::abs(msd - last_msd_) <= config_.door_settled_fraction * msd;
    if (!settled && scan.stamp - door_opening_since_ < config_.max_door_opening_s) {
      enclosed_ = true;
    } else {
      map_.clear();
      step->map_restart = true;
      ++summary_.map_restarts;
      door_opening_since_ = -1;
    }
  }
  if (!std::isnan(msd)) last_msd_ = msd;
  step->enclosed = enclosed_;
  if (enclosed_) ++summary_.enclosed;
}

double LidarOdometry::pitched_run(const Eigen::Vector3d& world_step,
                                  const Eigen::Matrix3d& attitude) const {
  const double run = world_step.head<2>().norm();
  if (run < 1e-9) return 0;
  const Eigen::Vector3d up = robot_up(attitude, mount_rotation_);
  return odometry::pitched_run(ground_slope_along(up, world_step.head<2>() / run), run,
                               config_.vertical.full_climb_pitch_deg);
}

Eigen::Isometry3d LidarOdometry::predicted_motion(double dt, double tilt_deg) const {
  // Constant velocity: the last inter-scan motion, rescaled to this gap.
  Eigen::Isometry3d motion = last_motion_dt_ > 0 ? scale_motion(last_motion_, dt / last_motion_dt_)
                                                 : Eigen::Isometry3d::Identity();
  Eigen::Vector3d world_step = pose_.linear() * motion.translation();
  // z where the scan may not say it: held while level, see vertical_motion.hpp.
  // Those rules are the feet's; the sensor also moves on its mast as the
  // predicted rotation tilts the body.
  const Eigen::Vector3d mast = mast_step(pose_.linear(), pose_.linear() * motion.linear());
  const Eigen::Vector3d feet_step = world_step - mast;
  const VerticalMotionState vertical{.unconstrained = vertical_unconstrained_,
                                     .tilt_deg = tilt_deg,
                                     .mean_speed = mean_vertical_speed_,
                                     .pitch_rise = climb_slope_.value() * pitched_run(feet_step)};
  world_step.z() = predicted_vertical_step(feet_step, dt, vertical, config_.vertical) + mast.z();
  motion.translation() = pose_.linear().transpose() * world_step;
  return motion;
}

OdometryStep LidarOdometry::process(const Scan& scan) {
  OdometryStep step;
  ++summary_.scans;
  step.input_points = scan.points.size();
  auto skip = [&](const std::string& why) {
    step.skip_reason = why;
    ++summary_.skipped;
    if (warn_) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "scan at %.6f skipped: ", scan.stamp);
      warn_(buf + why);
    }
    return step;
  };
  if (!std::isfinite(scan.stamp)) return skip("its stamp is not a finite number");
  if (!trajectory_.empty() && scan.stamp <= last_stamp_)
    return skip(scan.stamp == last_stamp_ ? "same stamp as the previous scan"
                                          : "stamp goes backwards");
  if (scan.points.empty()) return skip("no points");

  Clock::time_point t = Clock::now();
  CroppedScan cropped = crop_scan(scan, config_.preprocessing);
  step.times.crop = ms_since(t);
  step.cropped_points = cropped.points.size();
  if (cropped.non_finite > 0) {
    summary_.non_finite_points += cropped.non_finite;
    warn_once("non-finite",
              "points with NaN or inf coordinates are dropped (first seen in scan at " +
                  std::to_string(scan.stamp) + ")");
  }
  if (cropped.points.size() < config_.registration.min_correspondences)
    return skip("only " + std::to_string(cropped.points.size()) + " valid points in range");
  if (!scan.has_time) warn_once("no-time", "scans have no per-point time field: deskewing is off");
  if (!scan.has_ring) warn_once("no-ring", "scans have no ring field: keyframe points get ring 0");

  const bool first = trajectory_.empty();
  const double dt = first ? 0.0 : scan.stamp - last_stamp_;
  // The robot's tilt at the last pose (pose_ and the mount stay fixed until
  // the end of this scan once the first has set them).
  const double tilt_deg = first ? 0.0 : robot_tilt_deg(pose_.linear(), mount_rotation_);
  const Eigen::Isometry3d motion =
      first ? Eigen::Isometry3d::Identity() : predicted_motion(dt, tilt_deg);
  // The internal pose is the sensor's at the middle of the sweep (see
  // deskew() for why); the reported one is at the scan stamp.
  const bool deskew_points = config_.deskew && scan.has_time && !first;
  const double reference_time =
      config_.deskew && scan.has_time ? sweep_duration(cropped.points) / 2 : 0.0;
  PreparedScan prepared =
      prepare(cropped.points, motion, dt, reference_time, deskew_points, &step.times);
  t = Clock::now();
  const double first_preparation_ms = step.times.deskew + step.times.downsample;
  step.map_points = prepared.frame.size();
  step.registration_points = prepared.source.size();

  if (config_.hold_in_enclosure) update_enclosure(scan, &step);
  if (first && config_.vertical.pivot_height >= 0) pivot_height_ = config_.vertical.pivot_height;
  if (!levelled_ && config_.level_prior_weight > 0)
    level_on_floor(prepared.frame, motion, first, &step);
  const Eigen::Isometry3d predicted = step.enclosed ? pose_ : pose_ * motion;
  Eigen::Isometry3d pose = predicted;
  if (!first && !map_.empty() && !step.enclosed) {
    const double sigma = threshold_.sigma();
    step.correspondence_distance = std::min(3.0 * sigma, config_.max_correspondence_distance);
    step.kernel_scale = std::clamp(sigma / 3.0, config_.min_kernel_scale, config_.max_kernel_scale);
    RegistrationPriors priors;
    priors.altitude = {predicted.translation().z(), config_.altitude_prior_weight};
    // Sets the level prior (and step.level_floor) from a prepared scan.
    const auto set_level = [&](const PreparedScan& p) {
      const std::optional<GroundPlane> ground =
          config_.level_prior_weight > 0
              ? fit_ground_plane(p.frame, predicted.linear(), config_.ground)
              : std::nullopt;
      step.level_floor = ground.has_value();
      priors.upright = ground ? UprightSurfacesPrior{} : config_.upright;
      // No floor in view (a stairwell): hold roll and pitch softly where
      // they were, not where the constant-rate model takes them; the walls
      // constrain them weakly there (a VLP-16 sees a 0.5 m strip of a wall
      // 1 m away) and turning on a landing let them drift 4-5 deg.
      if (!ground) {
        priors.level = {pose_.linear().transpose() * Eigen::Vector3d::UnitZ(),
                        config_.attitude_hold_weight};
        return;
      }
      // A small patch (the floor at the foot of a flight) tilts more.
      const double share = std::min(1.0, std::pow(ground->spread / config_.level_full_spread, 2));
      priors.level = {ground->normal, config_.level_prior_weight * share};
    };
    set_level(prepared);
    // Registration of `source` from `start` at this scan's thresholds.
    const auto register_from = [&](const std::vector<Eigen::Vector3d>& source,
                                   const Eigen::Isometry3d& start,
                                   const RegistrationConfig& config) {
      return register_scan(source, map_, start, step.correspondence_distance, step.kernel_scale,
                           config, priors);
    };
    // A few rounds from another start decide whether it fits better than
    // `reg`; only a winner is registered fully (keeps turns under 10 ms).
    RegistrationConfig quick = config_.registration;
    quick.max_iterations = 4;
    RegistrationResult reg = register_from(prepared.source, predicted, config_.registration);
    // A tight kernel cannot follow a motion far from the prediction (an
    // in-place turn starting: 6 deg a scan moves points 5 m off by 0.5 m;
    // 90 deg of yaw were lost so). When the search did not settle, try
    // again with a wide kernel and search from the prediction, refine with
    // the tight one, and keep whichever matches more points.
    if (!reg.failed && !reg.converged) {
      const RegistrationResult wide = register_scan(
          prepared.source, map_, predicted, config_.max_correspondence_distance,
          config_.wide_kernel_factor * step.kernel_scale, config_.registration, priors);
      if (!wide.failed) {
        const RegistrationResult refined =
            register_from(prepared.source, wide.pose, config_.registration);
        if (!refined.failed && refined.correspondences > reg.correspondences) reg = refined;
      }
      ++summary_.widened;
    }
    // A robot does not jump: a position more than half a maximum
    // acceleration times dt^2 from the constant-velocity prediction is a
    // wrong minimum (one tread up or down on stairs; 0.53 m in one scan in
    // a doorway, where two jambs 0.45 m away slide onto each other).
    // Register again with the position pinned to the prediction: rotation
    // and the well-constrained rest still come from the scan.
    const auto reject_jump = [&](RegistrationResult& r) {
      if (r.failed || config_.max_jump_acceleration <= 0) return;
      const double gate = 0.5 * config_.max_jump_acceleration * dt * dt;
      const Eigen::Vector3d jump = r.pose.translation() - predicted.translation();
      if (jump.norm() <= gate) return;
      // Where the scan constrains the jump's direction well (the floor
      // after a flight, correcting z), the jump is a correction, not a
      // wrong minimum: keep it.
      const Eigen::Vector3d u = jump.normalized();
      if (u.dot(r.translation_information * u) >= config_.jump_trusted_information) return;
      RegistrationPriors pinned = priors;
      pinned.position = {predicted.translation(), config_.jump_prior_weight};
      const RegistrationResult again =
          register_scan(prepared.source, map_, predicted, step.correspondence_distance,
                        step.kernel_scale, config_.registration, pinned);
      if (!again.failed) r = again;
      if (!step.jump_rejected) ++summary_.jumps_rejected;
      step.jump_rejected = true;
    };
    reject_jump(reg);
    // An in-place turn that stops: the constant rate carries the prediction
    // on by 5 deg a scan, too far for the tight kernel (a 6-8 deg yaw error
    // for a second, 0.5 m off). While turning fast, also try the turn
    // having stopped, deskewed so, and keep whichever fits better.
    Eigen::Isometry3d deskew_motion = motion;
    if (!reg.failed &&
        Eigen::AngleAxisd(motion.linear()).angle() > config_.stop_hypothesis_rotation) {
      Eigen::Isometry3d stop_motion = motion;
      stop_motion.linear().setIdentity();
      const RegistrationResult probe = register_from(prepared.source, pose_ * stop_motion, quick);
      if (!probe.failed && probe.inliers > reg.inliers) {
        PreparedScan stopped = deskew_points ? redeskew(prepared, cropped.points, stop_motion, dt,
                                                        reference_time, &step.times)
                                             : prepared;
        const RegistrationResult alternative =
            register_from(stopped.source, probe.pose, config_.registration);
        if (!alternative.failed && alternative.inliers > reg.inliers) {
          reg = alternative;
          prepared = std::move(stopped);
          deskew_motion = stop_motion;
          step.turn_stopped = true;
          ++summary_.turn_stops;
        }
      }
    }
    // An in-place turn that starts: the prediction says no turn, the scan
    // turns 2-5 deg a scan, and the tight kernel settles 10 deg behind
    // (the share of matched points fell by a fifth). When the share falls
    // so, or the registered yaw leaves the prediction (a turn under way
    // that the kernel follows only in part: the share fell only to 0.84),
    // also try the yaw a few degrees either way and keep whichever fits
    // better.
    const auto inlier_share = [](const RegistrationResult& r) {
      return r.source_points ? double(r.inliers) / double(r.source_points) : 0.0;
    };
    const bool share_fell = inlier_share(reg) < config_.turn_probe_drop * last_inlier_share_;
    // The registration's yaw from the prediction, about world z.
    const Eigen::Matrix3d turned = reg.pose.linear() * predicted.linear().transpose();
    const bool yaw_left =
        config_.turn_probe_deviation > 0 &&
        std::abs(std::atan2(turned(1, 0), turned(0, 0))) > config_.turn_probe_deviation;
    if (!reg.failed && (share_fell || yaw_left)) {
      ++summary_.turn_probe_tries;
      const double step_yaw = config_.turn_probe_yaw * dt / 0.1;
      for (const double yaw : {-step_yaw, step_yaw}) {
        Eigen::Isometry3d start = reg.pose;
        start.linear() =
            Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * reg.pose.linear();
        const RegistrationResult probe = register_from(prepared.source, start, quick);
        if (probe.failed || probe.inliers <= reg.inliers) continue;
        const RegistrationResult refined =
            register_from(prepared.source, probe.pose, config_.registration);
        if (!refined.failed && refined.inliers > reg.inliers) {
          reg = refined;
          step.turn_probed = true;
          ++summary_.turn_probes;
        }
      }
    }
    if (!reg.failed && reg.source_points) last_inlier_share_ = inlier_share(reg);
    // The sweep was deskewed with the predicted motion; where the estimate
    // differs much (the robot pitching onto a flight of stairs) the points
    // are bent, so deskew again with the estimated motion and refine.
    if (deskew_points && !reg.failed) {
      const Eigen::Isometry3d estimated_motion = pose_.inverse() * reg.pose;
      const Eigen::Isometry3d change = deskew_motion.inverse() * estimated_motion;
      if (Eigen::AngleAxisd(change.linear()).angle() > config_.redeskew_rotation ||
          change.translation().norm() > config_.redeskew_translation) {
        prepared =
            redeskew(prepared, cropped.points, estimated_motion, dt, reference_time, &step.times);
        set_level(prepared);
        const RegistrationResult refined =
            register_from(prepared.source, reg.pose, config_.registration);
        if (!refined.failed) reg = refined;
        reject_jump(reg);
        ++summary_.redeskewed;
      }
    }
    step.quality = quality_of(reg);
    step.translation_information = reg.translation_information;
    if (step.level_floor) ++summary_.level_floor;
    const bool weak_z =
        !reg.failed && reg.translation_information(2, 2) < config_.vertical.weak_information;
    if (reg.failed) {
      // Nothing to register to: stand still rather than extrapolate.
      ++summary_.failed;
      warn_once("failed", "registration found too few correspondences (first at scan " +
                              std::to_string(scan.stamp) + "); holding the last pose");
      pose = pose_;
    } else {
      pose = reg.pose;
      // A level robot does not climb; where the scan hardly says it does,
      // its z stays where the prediction held it (vertical_motion.hpp).
      const bool held = config_.vertical.hold_when_level && weak_z &&
                        tilt_deg <= config_.vertical.level_max_tilt_deg;
      if (held)
        pose.translation().z() =
            predicted.translation().z() + mast_step(predicted.linear(), pose.linear()).z();
      // Tilting onto a flight after a held stretch: the feet went down (or
      // up) the flight's first centimetres while still level.
      const double tilt_now = robot_tilt_deg(pose.linear(), mount_rotation_);
      if (level_held_ && !held && tilt_now > config_.vertical.level_max_tilt_deg &&
          config_.vertical.flight_start_run > 0) {
        const double sign =
            pitched_run(pose.translation() - pose_.translation(), pose.linear()) >= 0 ? 1.0 : -1.0;
        pose.translation().z() +=
            sign * climb_slope_.value() *
            std::min(run_since_lowest_tilt_, config_.vertical.flight_start_run);
      }
      level_held_ = held;
      threshold_.add_deviation(predicted.inverse() * pose, rms_range(prepared.source));
    }
    if (reg.degeneracy.degenerate()) ++summary_.degenerate;
    if (reg.degeneracy.vertical()) ++summary_.vertical_degenerate;
    vertical_unconstrained_ = reg.degeneracy.vertical() || weak_z;
  }
  // Without the second deskew, counted in its own stages.
  step.times.registration =
      ms_since(t) - (step.times.deskew + step.times.downsample - first_preparation_ms);
  step.predicted = predicted;
  step.registered = pose;

  const std::vector<Eigen::Vector3d>& frame = prepared.frame;
  if (!step.enclosed) {
    std::vector<Eigen::Vector3d> world(frame.size());
    for (std::size_t i = 0; i < frame.size(); ++i) world[i] = pose * frame[i];
    map_.update(world, pose.translation());
  }
  step.times.map_update = ms_since(t);

  if (!first) {
    const Eigen::Isometry3d measured = pose_.inverse() * pose;
    summary_.path_length_m += measured.translation().norm();
    // The velocity model follows the measured one within the acceleration limit.
    const Eigen::Vector3d world_step = pose_.linear() * measured.translation();
    Eigen::Vector3d velocity = world_step / dt;
    // The vertical model is the feet's (predicted_motion).
    const Eigen::Vector3d feet_step = world_step - mast_step(pose_.linear(), pose.linear());
    // The run since the tilt left its level baseline (its lowest while held,
    // give or take its noise of about 0.1 deg).
    constexpr double kTiltNoiseDeg = 0.2;
    if (!level_held_) {
      lowest_level_tilt_ = 1e9;
      run_since_lowest_tilt_ = 0;
    } else {
      const double tilt_now = robot_tilt_deg(pose.linear(), mount_rotation_);
      lowest_level_tilt_ = std::min(lowest_level_tilt_, tilt_now);
      run_since_lowest_tilt_ = tilt_now <= lowest_level_tilt_ + kTiltNoiseDeg
                                   ? 0.0
                                   : run_since_lowest_tilt_ + feet_step.head<2>().norm();
    }
    const double share = std::min(1.0, dt / config_.vertical.mean_speed_time_constant);
    mean_vertical_speed_ += share * (feet_step.z() / dt - mean_vertical_speed_);
    // Where the scan measured z on a pitched step, learn the stairs' slope.
    if (!vertical_unconstrained_ && !step.enclosed &&
        tilt_deg > config_.vertical.level_max_tilt_deg)
      climb_slope_.add(pitched_run(feet_step), feet_step.z());
    // Only as much of it as the scan observed (a held or unregistered pose
    // is taken as it is).
    const Eigen::Matrix3d& information = step.translation_information;
    if (config_.velocity_information > 0 && information.trace() > 0) {
      const Eigen::Matrix3d gain =
          information *
          (information + config_.velocity_information * Eigen::Matrix3d::Identity()).inverse();
      velocity = velocity_ + gain * (velocity - velocity_);
    }
    const Eigen::Vector3d change = velocity - velocity_;
    const double max_change = config_.max_acceleration * dt;
    if (change.norm() > max_change) velocity = velocity_ + change * (max_change / change.norm());
    velocity_ = velocity;
    last_motion_ = measured;
    last_motion_.translation() = pose_.linear().transpose() * velocity * dt;
    last_motion_dt_ = dt;
  }
  pose_ = pose;
  last_stamp_ = scan.stamp;
  // Back from the middle of the sweep to its start with the new velocity.
  const Eigen::Isometry3d at_stamp =
      last_motion_dt_ > 0 && reference_time > 0
          ? pose * scale_motion(last_motion_, -reference_time / last_motion_dt_)
          : pose;
  step.accepted = true;
  step.pose = StampedPose::from_isometry(scan.stamp, at_stamp);
  trajectory_.push_back(step.pose);
  ++summary_.accepted;

  if (first || needs_keyframe(last_keyframe_pose_, pose, config_.keyframes)) {
    step.keyframe = true;
    last_keyframe_pose_ = pose;
    ++summary_.keyframes;
    if (config_.keep_keyframes) {
      Keyframe k;
      k.index = trajectory_.size() - 1;
      k.pose = pose;
      k.stamp = scan.stamp + reference_time;
      // A redeskewed scan moved its grids' points alone: all of them now.
      const std::vector<Eigen::Vector3d> points =
          prepared.points.empty() && prepared.deskewed
              ? deskew(cropped.points, prepared.motion, dt, reference_time)
              : prepared.points;
      k.scan = deskewed_scan(scan, cropped.points, points);
      k.scan.stamp = k.stamp;
      k.quality = step.quality;
      keyframes_.push_back(std::move(k));
    }
  }
  summary_.total_ms += step.times.total();
  return step;
}

}  // namespace munes::odometry
