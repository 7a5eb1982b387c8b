#pragma once
// How far the constant-velocity prediction may carry a ground robot up or
// down between two scans. Where the scan constrains z the registration
// corrects the prediction; where it does not (a closed lift car, a walled
// stair landing, the floor ahead seen edge-on at the top of a flight) the
// prediction alone decides z, and a velocity carried on there is drift.
#include <Eigen/Core>

namespace munes::odometry {

struct VerticalMotionConfig {
  /// A level robot is not climbing: its predicted altitude is held. A ground
  /// robot changes level on stairs, pitched, or in a lift car, where the
  /// pose is held anyway and the barometer sees the ride. Where the scan
  /// constrains z the registration still measures any vertical motion (the
  /// altitude prior at the prediction is weak); where it barely does (a
  /// walled landing, z information 0.01) a predicted velocity let the
  /// registration drift build on itself: 0.2 m on a landing, and the
  /// descent's velocity running on after a flight (0.38 m in 3 s).
  bool hold_when_level = true;
  /// "Level": the robot's up axis within this of the vertical [deg]. On a
  /// flight a robot pitches by several degrees; coming over the top with the
  /// floor ahead seen edge-on (z free) it still pitches and still climbs (a
  /// hold wherever z was free stopped that climb 0.1 m early: 0.2 m of dz
  /// error over the stairs in most tours).
  double level_max_tilt_deg = 1.5;
  /// Pitched with z free, the prediction climbs at the mean vertical speed
  /// of about this last time [s], a step's period on stairs: the last
  /// scan's rate swings with each step (0.012 to 0.033 m a scan).
  double mean_speed_time_constant = 1.0;
  /// Pitched, the rise the pitch suggests (see `pitched_run`, ClimbSlope)
  /// sets the direction: with z free it replaces the mean rate unless that
  /// agrees and is faster (at the top of a descent a robot leaves a landing,
  /// mean rate 0, nose down with nothing level in view); with z measured it
  /// replaces a velocity that goes against it.
  bool use_pitch_rise = true;
  /// Largest vertical speed predicted [m/s]: stairs at 0.35 m/s horizontally
  /// climb about 0.2 m/s; faster is a registration error (a step up).
  double max_speed = 0.3;
  /// Largest vertical over horizontal step predicted: a ground robot climbs
  /// only by moving over the ground (stairs ~0.7, with the step bounce up to
  /// ~1; a lift car is held apart). Turning on a landing with z free, a
  /// velocity the registration drifted into carried on 0.14 m. 0: no limit.
  double max_climb_slope = 1.2;
  /// Pitched along the step by this much or more [deg], a step climbs the
  /// stairs' slope in full; less, in proportion. The pitch tells that the
  /// robot is on a flight, not how steep it is: a walking body pitches by
  /// part of the slope (the simulator's by half), and at a flight's ends
  /// it descends before it pitches. Leaving a walled landing with z free, a
  /// rise taken as the pitch's own slope lagged the truth by 0.07-0.12 m in
  /// the first second.
  double full_climb_pitch_deg = 3.0;
  /// The scan's z information (the normalised eigenvalue the registration
  /// reports; a floor in view gives 0.1-0.3) below this is too weak to
  /// trust: a pitched robot's z is predicted as if free, and a level robot's
  /// z is held at the prediction. On walled landings (0.006-0.03, not
  /// degenerate) the registration climbed ~1 cm a scan for a level robot
  /// (0.10-0.18 m in a run), and leaving one the prediction followed the
  /// last weak step instead of the pitch.
  double weak_information = 0.03;
  /// Height of the sensor above the point the robot pitches about, its feet
  /// on the ground [m]; negative: the sensor's height above the first
  /// scan's floor. The rules above are the feet's: a level robot's feet do
  /// not climb, but a sensor on a mast h above them drops h (1 - cos tilt)
  /// as the body pitches onto a flight (2.7 cm at 0.75 m and 15 deg) and
  /// rises as much coming off it; predicting the sensor as if it were the
  /// feet misses that wherever z is free. (On its own it did not cut the
  /// tours' bias, 3-8 cm a floor too high whether up or down: the rise it
  /// adds as a descent's pitch eases had been offsetting part of the feet's
  /// unseen descent there; with `flight_start_run` it did.)
  /// 0: the sensor is the pivot.
  double pivot_height = -1;
  /// At a flight's ends the body's pitch lags its feet. The simulator's
  /// body eases into its pitch over a flight's first 0.3 m while its feet
  /// follow the flight from the edge: the feet are 3 cm down before the tilt
  /// passes `level_max_tilt_deg`, where with z free (a walled landing) the
  /// hold kept them (+0.03 m in one scan). So when the robot tilts past it
  /// after a stretch whose z was held, the run since its tilt left its
  /// level (up to this much [m]; 0: off) is taken to have been on the
  /// flight already, at the learnt slope. (Going on at the
  /// slope for 0.1 m after the pitch eases below `full_climb_pitch_deg`,
  /// the same lag at a flight's top, took an ascent's error from +0.025 to
  /// -0.134 m: not done.)
  double flight_start_run = 0.15;
};

/// What the odometry knows of the robot's vertical motion before a scan.
struct VerticalMotionState {
  bool unconstrained = false;  ///< the last scan left z free
  double tilt_deg = 0;         ///< of the robot's up axis from the vertical
  double mean_speed = 0;       ///< low-passed world vertical speed [m/s]
  double pitch_rise = 0;       ///< rise of this step as the pitch suggests it [m]
};

/// Rise per metre over the ground in the horizontal direction `direction`
/// (unit, world) of the plane normal to the robot's up axis `up` (world).
double ground_slope_along(const Eigen::Vector3d& up, const Eigen::Vector2d& direction);

/// The run over the ground, signed and weighted as the pitch says the step
/// climbs: `run` [m] with the sign of `slope` (rise per metre along the step
/// of the plane the body lies on), in full from `full_climb_pitch_deg`,
/// in proportion below.
double pitched_run(double slope, double run, double full_climb_pitch_deg);

/// The slope of the stairs the robot climbs, rise per metre over the ground,
/// learnt by least squares on the pitched steps where the scan constrained
/// z. Starts at `prior_slope` (building codes: 0.17 m rise over 0.28 m
/// going), worth `prior_weight` [m^2] of pitched run squared.
class ClimbSlope {
 public:
  explicit ClimbSlope(double prior_slope = 0.6, double prior_weight = 1e-3)
      : prior_slope_(prior_slope), prior_weight_(prior_weight) {}
  /// One measured step: `pitched_run` (see above) and its rise [m].
  void add(double pitched_run, double rise) {
    sum_xy_ += pitched_run * rise;
    sum_xx_ += pitched_run * pitched_run;
  }
  double value() const {
    return (sum_xy_ + prior_weight_ * prior_slope_) / (sum_xx_ + prior_weight_);
  }

 private:
  double prior_slope_, prior_weight_;
  double sum_xy_ = 0, sum_xx_ = 0;
};

/// The world z of the predicted step, from the constant-velocity world step
/// `world_step` over `dt` seconds: held while level, directed by the pitch,
/// carried at the mean speed where z is free, limited as the config says.
double predicted_vertical_step(const Eigen::Vector3d& world_step, double dt,
                               const VerticalMotionState& state,
                               const VerticalMotionConfig& config);

/// The robot's up axis in the world, for a sensor at attitude `sensor`
/// mounted at `mount` (the sensor's attitude with the robot level).
Eigen::Vector3d robot_up(const Eigen::Matrix3d& sensor, const Eigen::Matrix3d& mount);

/// How far the tilt alone moves a sensor `pivot_height` above the robot's
/// pivot (VerticalMotionConfig::pivot_height) from attitude `before` to
/// `after` (the sensor's, world; `mount` as in robot_up) [m, world]: the
/// sensor's step less this is the feet's.
Eigen::Vector3d mast_step(const Eigen::Matrix3d& before, const Eigen::Matrix3d& after,
                          const Eigen::Matrix3d& mount, double pivot_height);

/// Angle of the robot's up axis from the world vertical [deg], for a sensor
/// at attitude `sensor` mounted at `mount` (the sensor's attitude with the
/// robot level): a mount tilt is not a pitch.
double robot_tilt_deg(const Eigen::Matrix3d& sensor, const Eigen::Matrix3d& mount);

}  // namespace munes::odometry
