#pragma once
// The LiDAR odometry pipeline: one verb, process(scan). Per scan: crop,
// deskew with the constant-velocity motion, downsample, predict, register to
// the local map, update the map, maybe make a keyframe.
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "munes/core/types.hpp"
#include "munes/odometry/adaptive_threshold.hpp"
#include "munes/odometry/ground_plane.hpp"
#include "munes/odometry/keyframe.hpp"
#include "munes/odometry/local_map.hpp"
#include "munes/odometry/preprocessing.hpp"
#include "munes/odometry/registration.hpp"
#include "munes/odometry/vertical_motion.hpp"
#include "munes/transit/enclosure.hpp"

namespace munes::odometry {

struct OdometryConfig {
  PreprocessingConfig preprocessing;
  LocalMapConfig map;
  RegistrationConfig registration;
  AdaptiveThresholdConfig threshold;
  KeyframeConfig keyframes;
  /// Scan voxel grids, as fractions of the map voxel (KISS-ICP's choice):
  /// the map gets the finer one, registration uses the coarser one.
  double map_voxel_factor = 0.3;
  double registration_voxel_factor = 0.6;
  /// In a small space (a lift car, a stairwell) the registration grid is
  /// made finer by `registration_grid_step` until at least this many points
  /// remain (or it reaches the map grid / 4). In a stairwell the 3 cm range
  /// noise of a few hundred points tilted the estimate by a degree; 2500
  /// (with the averaged map) took the stairs runs' RPE from 0.85 to 0.49 %,
  /// while without averaging more points did not help. A gentler step (0.8)
  /// is faster on floors but was worse on stairs (0.61 against 0.45 % mean
  /// RPE). The step must lie in (0, 1); otherwise no refinement.
  std::size_t min_registration_points = 2500;
  double registration_grid_step = 0.5;
  /// Floor of the Geman-McClure scale (KISS-ICP uses sigma / 3): below the
  /// range noise the kernel would throw away good matches [m].
  double min_kernel_scale = 0.05;
  /// Ceiling of the kernel scale [m]: steps are 0.17 m high, a wider kernel
  /// lets the edges of the wrong step pull.
  double max_kernel_scale = 0.5;
  /// Deskew again with the estimated motion when it differs from the
  /// predicted one by more than this over a scan [rad], [m].
  double redeskew_rotation = 0.5 * 3.14159265358979 / 180;
  double redeskew_translation = 0.03;
  /// A registration that does not converge is tried again with the kernel
  /// this many times wider and the search at max_correspondence_distance.
  double wide_kernel_factor = 4;
  /// Cap of the adaptive 3 sigma correspondence distance [m] (the map voxel
  /// caps the search too). 0.25 m lost track on stairs.
  double max_correspondence_distance = 1.0;
  bool deskew = true;
  /// Vertical motion of the prediction: held while the robot is level,
  /// directed by its pitch, limited in speed and slope (vertical_motion.hpp).
  VerticalMotionConfig vertical;
  /// Largest change of the predicted velocity a second [m/s^2]. Walking
  /// robots accelerate at ~1 m/s^2; a registration that jumps (0.27 m in
  /// one scan stepping out of a doorway into a corridor, whose axis is
  /// barely constrained) must not become a velocity the prediction carries
  /// on, which in a degenerate direction only the prediction decides: it ran
  /// away at 13 m/s.
  double max_acceleration = 3.0;
  /// The velocity model takes a registered velocity along a direction in
  /// proportion to how well the scan constrains it: gain I / (I + this),
  /// with I the normalised information along it (RegistrationResult::
  /// translation_information; walls ~0.3, a long corridor's axis ~0.008).
  /// Taking it in full let weak pulls along a 60 m corridor build up
  /// into a velocity the prediction carried on: 2 m/s estimated at 1 m/s
  /// walked, 10 m lost in 20 s. 0: take it in full.
  double velocity_information = 0.02;
  /// A registered position further from the prediction than
  /// 0.5 * this * dt^2 (0.1 m at 10 Hz) is taken for a wrong minimum and
  /// registered again with the position pinned to the prediction by a
  /// prior of `jump_prior_weight` (share of the correspondence weight).
  /// 0 turns the check off.
  double max_jump_acceleration = 20.0;
  double jump_prior_weight = 1.0;
  /// A jump along a direction the scan constrains at least this well
  /// (normalised information, RegistrationResult::translation_information;
  /// walls and floors give ~0.3, a corridor along its axis ~0.005) is kept.
  double jump_trusted_information = 0.03;
  /// Above this predicted rotation a scan [rad] (about 20 deg/s at 10 Hz),
  /// the registration is also tried from the turn having stopped.
  double stop_hypothesis_rotation = 2.0 * 3.14159265358979 / 180;
  /// A turn the prediction does not see coming (a walked corner: the yaw
  /// rate steps from none to 50 deg/s) leaves the tight kernel a few degrees
  /// behind, and the map built there holds the error. So the yaw is also
  /// tried `turn_probe_yaw` either way (at 10 Hz) when the share of matched
  /// points falls below `turn_probe_drop` times the last scan's, or when the
  /// registered yaw is more than `turn_probe_deviation` [rad] off the
  /// prediction (0 turns either test off). The share alone missed a turn
  /// start where it fell only to 0.84 of the last scan's (5 deg lost, 2.3 %
  /// RPE). At 0.5 deg the yaw test tried a probe on 9 % of a stairs run's
  /// scans, at 1 deg on 5 %, and a same-floor run with such a turn came out
  /// at 0.479 and 0.296 % RPE.
  double turn_probe_drop = 0.8;
  double turn_probe_yaw = 4.0 * 3.14159265358979 / 180;
  double turn_probe_deviation = 1.0 * 3.14159265358979 / 180;
  /// Weight of a prior holding the world altitude at the prediction, as a
  /// share of the correspondences' total weight. On stairs the treads
  /// repeat every 0.17 m vertically, so a scan fits the map one step up
  /// as well as in place (tread points find the next tread's plane); the
  /// floor, seen only beyond 2.8 m, constrains z about as weakly (its
  /// normalised eigenvalue is ~0.01), so a prior of that size picks the
  /// minimum next to the prediction.
  double altitude_prior_weight = 0.01;
  /// Weight of the level-floor prior (ground_plane.hpp), as a share of the
  /// correspondences' weight at their lever arm: the floor normal from a few
  /// hundred points is good to ~0.01 deg, the map's roll and pitch
  /// eigenvalues are ~0.006, so this one decides roll and pitch on floors.
  double level_prior_weight = 0.05;
  /// The weight is full for a floor patch spread this wide (square root of
  /// its middle eigenvalue) and falls with the square below it [m], down
  /// to GroundPlaneConfig::min_spread.
  double level_full_spread = 1.5;
  GroundPlaneConfig ground;
  /// Where no floor is seen, weight of a prior holding roll and pitch at
  /// the last scan's (same units as level_prior_weight; 0: none). Measured
  /// on 6 stairs runs: 0.001 cut the worst RPE from 1.8 to 0.9 %; 0.005 and
  /// a hold at the constant-rate prediction made things worse.
  double attitude_hold_weight = 0.001;
  /// Where no floor is seen, the level and plumb surfaces in view hold roll
  /// and pitch to gravity (registration.hpp). In stairwells the local map,
  /// built from the drifting estimate, let them drift 2-4 deg (3.8 deg of
  /// roll on a landing, 0.3 m of z with it). Weights 3 took the stairs
  /// runs' RPE mean / worst from 0.470 / 0.959 % to 0.326 / 0.657 % (1 and
  /// 10 did worse). Where the floor is seen its own prior holds them (adding
  /// this there too made no difference beyond chance).
  UprightSurfacesPrior upright{.level_weight = 3, .plumb_weight = 3};
  /// A closed lift car, detected as in the paper by the mean squared point
  /// distance (include/munes/transit/enclosure.hpp), but tighter: whether a
  /// floor change was a ride is decided afterwards from several cues
  /// (transit/kind_classifier.hpp), while holding the pose must start at
  /// once, and stair landings come down to
  /// 1.4 m^2 (a 1.6 x 1.4 m car is 0.7 m^2). Below `enter` until above
  /// `exit`, the LiDAR sees only the car, which moves with the robot, and
  /// the closing doors cover what the map holds of the corridor (an 11 deg
  /// roll error as they closed): the pose is held and the map left alone.
  /// When the doors open after `min_duration_s` or more, the
  /// corridor may be another floor's, which matched to the old floor's map
  /// pulls the pose: the map is rebuilt from the new scans, the pose kept
  /// (the barometer supplies the height change). It is rebuilt once the
  /// doors have opened: the pose stays held until the mean squared distance
  /// changes by at most `door_settled_fraction` from one scan to the next,
  /// or for `max_door_opening_s` at most: a map begun from a scan of
  /// half-open doors holds the panels where they were, and the next scans,
  /// matched to them as they slide, turn the heading by degrees.
  bool hold_in_enclosure = true;
  double door_settled_fraction = 0.02;
  double max_door_opening_s = 3.0;
  transit::EnclosureConfig enclosure{1.0, 2.5, 4.0};
  bool keep_keyframes = true;  ///< store keyframes (with their scans) in memory
};

/// Wall time of each stage of one scan [ms].
struct StageTimes {
  double crop = 0, deskew = 0, downsample = 0, registration = 0, map_update = 0;
  double total() const { return crop + deskew + downsample + registration + map_update; }
};

/// What happened to one input scan.
struct OdometryStep {
  bool accepted = false;
  std::string skip_reason;  ///< when not accepted
  StampedPose pose;         ///< sensor pose at the scan stamp, odometry frame
  RegistrationQuality quality;
  /// How well the scan constrained each direction of translation (world
  /// frame, RegistrationResult::translation_information).
  Eigen::Matrix3d translation_information = Eigen::Matrix3d::Zero();
  /// Mid-sweep poses the registration started from and ended at (for
  /// diagnosis: their difference is the prediction error).
  Eigen::Isometry3d predicted = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d registered = Eigen::Isometry3d::Identity();
  double correspondence_distance = 0, kernel_scale = 0;  ///< used by the registration [m]
  bool keyframe = false;
  bool enclosed = false;       ///< judged inside a closed lift car: pose held
  bool level_floor = false;    ///< a level floor was seen and held roll and pitch
  bool jump_rejected = false;  ///< the registration jumped; registered again pinned
  bool turn_stopped = false;   ///< the stopped-turn hypothesis fitted better
  bool turn_probed = false;    ///< a yaw probe (a turn starting) fitted better
  bool map_restart = false;    ///< the local map was rebuilt from this scan
  /// The odometry frame was levelled at this scan (no floor had been seen
  /// before): earlier poses become reframed * pose (trajectory() and
  /// keyframes() are already turned).
  bool frame_levelled = false;
  Eigen::Isometry3d reframed = Eigen::Isometry3d::Identity();
  std::size_t input_points = 0, cropped_points = 0, map_points = 0, registration_points = 0;
  StageTimes times;
};

struct OdometrySummary {
  std::size_t scans = 0, accepted = 0, skipped = 0, keyframes = 0;
  std::size_t degenerate = 0, vertical_degenerate = 0, failed = 0;
  std::size_t redeskewed = 0;        ///< scans deskewed a second time
  std::size_t widened = 0;           ///< scans registered again with a wide kernel
  std::size_t enclosed = 0;          ///< scans inside a closed car (pose held)
  std::size_t level_floor = 0;       ///< scans whose roll and pitch a level floor held
  std::size_t jumps_rejected = 0;    ///< registrations that jumped from the prediction
  std::size_t turn_stops = 0;        ///< scans where the stopped-turn hypothesis won
  std::size_t turn_probes = 0;       ///< scans where a yaw probe won
  std::size_t turn_probe_tries = 0;  ///< scans where yaw probes were tried
  std::size_t map_restarts = 0;      ///< after leaving an enclosure
  std::size_t non_finite_points = 0;
  double path_length_m = 0;
  double total_ms = 0;
};

class LidarOdometry {
 public:
  /// `warn` receives one line per problem kind (missing time field,
  /// non-finite points, ...) the first time it occurs; skipped scans are
  /// reported each time.
  explicit LidarOdometry(const OdometryConfig& config = {},
                         std::function<void(const std::string&)> warn = {});

  OdometryStep process(const Scan& scan);

  /// One pose per accepted scan.
  const std::vector<StampedPose>& trajectory() const { return trajectory_; }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  /// Hands over the stored keyframes (a mapper takes each as it comes, so
  /// the full-resolution scans need not pile up).
  std::vector<Keyframe> take_keyframes() { return std::exchange(keyframes_, {}); }
  /// Height of the sensor above the floor under the first scan [m]; 0 when
  /// no floor was seen there.
  double sensor_height() const { return pivot_height_; }
  const OdometrySummary& summary() const { return summary_; }
  const LocalMap& local_map() const { return map_; }
  const OdometryConfig& config() const { return config_; }

 private:
  /// A scan deskewed with `motion` and its two voxel grids: `frame` goes
  /// into the map, `source` is registered. `points`, the whole scan, only
  /// from prepare(): redeskew() moves the grids' points alone.
  struct PreparedScan {
    std::vector<Eigen::Vector3d> points, frame, source;
    std::vector<std::uint32_t> frame_index, source_index;  ///< into the cropped points
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    bool deskewed = false;
  };
  PreparedScan prepare(const std::vector<PointXYZIRT>& cropped, const Eigen::Isometry3d& motion,
                       double dt, double reference_time, bool deskew_points,
                       StageTimes* times) const;
  /// The same points of `prepared`, deskewed with another motion: the grids
  /// are not chosen again (a tenth of the cost of prepare()).
  PreparedScan redeskew(const PreparedScan& prepared, const std::vector<PointXYZIRT>& cropped,
                        const Eigen::Isometry3d& motion, double dt, double reference_time,
                        StageTimes* times) const;
  void warn_once(const std::string& kind, const std::string& message);
  /// A world step's run over the ground as the robot's pitch says it climbs
  /// (see `odometry::pitched_run`), the robot at sensor attitude `attitude`
  /// (by default the last pose's).
  double pitched_run(const Eigen::Vector3d& world_step) const {
    return pitched_run(world_step, pose_.linear());
  }
  double pitched_run(const Eigen::Vector3d& world_step, const Eigen::Matrix3d& attitude) const;
  /// odometry::mast_step from attitude `before` to `after` with this
  /// robot's mount and pivot.
  Eigen::Vector3d mast_step(const Eigen::Matrix3d& before, const Eigen::Matrix3d& after) const {
    return odometry::mast_step(before, after, mount_rotation_, pivot_height_);
  }
  /// `tilt_deg`: the robot's tilt at the last pose (robot_tilt_deg).
  Eigen::Isometry3d predicted_motion(double dt, double tilt_deg) const;
  /// Levels the odometry frame on the first scan that shows a floor (with
  /// a tilt search: find_ground_plane) and calibrates the mount from it.
  void level_on_floor(const std::vector<Eigen::Vector3d>& frame, const Eigen::Isometry3d& motion,
                      bool first, OdometryStep* step);
  /// Judges whether the scan is inside a closed car; restarts the map on
  /// leaving one after a ride-long stay.
  void update_enclosure(const Scan& scan, OdometryStep* step);

  OdometryConfig config_;
  std::function<void(const std::string&)> warn_;
  std::vector<std::string> warned_;
  LocalMap map_;
  AdaptiveThreshold threshold_;
  std::vector<StampedPose> trajectory_;
  std::vector<Keyframe> keyframes_;
  OdometrySummary summary_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  /// Between the last two scans, its translation as the velocity model has it.
  Eigen::Isometry3d last_motion_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();  ///< of the model, world frame [m/s]
  double last_motion_dt_ = 0;
  double last_stamp_ = 0;
  bool vertical_unconstrained_ = false;
  double mean_vertical_speed_ = 0;  ///< world z, low-passed over steps [m/s]
  ClimbSlope climb_slope_;
  /// Sensor attitude of the first scan, levelled on its floor: the robot's
  /// level, so that a mount tilt does not count as the robot's pitch.
  Eigen::Matrix3d mount_rotation_ = Eigen::Matrix3d::Identity();
  double pivot_height_ = 0;  ///< VerticalMotionConfig::pivot_height, as measured [m]
  /// Run over the ground since the tilt left its level baseline (its
  /// lowest while z was held) and that baseline, for
  /// VerticalMotionConfig::flight_start_run.
  double run_since_lowest_tilt_ = 0;
  double lowest_level_tilt_ = 1e9;
  bool level_held_ = false;  ///< the last scan was level with z held
  bool levelled_ = false;    ///< the frame is gravity-aligned (a floor was seen)
  bool enclosed_ = false;
  double last_inlier_share_ = 0;  ///< matched points / source points, last scan
  double enclosed_since_ = 0;
  double door_opening_since_ = -1;  ///< [s] the doors began to open; -1 otherwise
  double last_msd_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::Isometry3d last_keyframe_pose_ = Eigen::Isometry3d::Identity();
};

}  // namespace munes::odometry
