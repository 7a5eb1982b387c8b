#pragma once
// The multifloor mapping pipeline of one recording: LiDAR odometry and the
// scans' lift-car cues while the scans come; at the end the barometer's
// floors and transitions, one pose graph with what each sensor knows
// (munes::graph), every scan's pose corrected, and the map folder
// (io::MapFolder) with floors, elevators and stairs. ROS-free: the caller
// feeds scans and pressure samples from a bag or from the simulator.
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "munes/baro/baro_pipeline.hpp"
#include "munes/graph/pose_graph.hpp"
#include "munes/io/map_folder.hpp"
#include "munes/mapping/floor_levels.hpp"
#include "munes/mapping/keyframe_store.hpp"
#include "munes/mapping/loop_closure.hpp"
#include "munes/mapping/wall_direction.hpp"
#include "munes/odometry/lidar_odometry.hpp"
#include "munes/transit/scan_cues.hpp"

namespace munes::mapping {

/// How the pose graph weighs each sensor.
struct GraphConfig {
  /// Odometry between consecutive keyframes (0.25 m or 5 deg apart): the
  /// odometry drifts ~0.3 % of the path and ~0.01 deg/m, so a few mm and a
  /// few hundredths of a degree a step; the figures only weigh the odometry
  /// against the altitude factors below [rad], [m].
  double rotation_sigma_rad = 0.1 * 3.14159265358979 / 180;
  double translation_sigma_m = 0.01;
  /// A direction the scans constrain with normalised information I gets the
  /// share I / (I + this) of the translation information (as the odometry's
  /// velocity model does): walls ~0.3 keep 94 %, a corridor's axis ~0.008 30 %.
  double information_floor = 0.02;
  /// z between keyframes: the odometry's z error is 0.02-0.05 m a storey of
  /// stairs (about 60 keyframes), more than its registration information
  /// says on floors and less than it says on stairs, where the vertical
  /// model holds it: one figure everywhere [m].
  double z_sigma_m = 0.004;
  /// The LiDAR is blind to z in a closed car (the walls move with it): z
  /// across a ride gets this sigma, and the barometer's dz decides [m].
  double blind_z_sigma_m = 100;
  /// A floor is flat: the sensor of every keyframe on one floor stands at the
  /// floor's altitude plus its height, within this [m] (Huber beyond 2 sigma,
  /// so a keyframe labelled on a floor while already on the first step pulls
  /// little).
  double on_floor_sigma_m = 0.02;
  /// Keyframes this close to a transition's ends are not taken to be on a
  /// floor: the barometer places the ends within a second or two [s].
  double floor_guard_s = 2.0;
  /// A ride's dz from the barometer's plateaus either side where the level
  /// fit gave none (0.07-0.12 m errors on simulated runs with realistic
  /// effects) [m].
  double ride_dz_sigma_m = 0.08;
  /// The same on stairs (0.06-0.14 m errors there, stairwell pressurisation);
  /// the LiDAR's chain over a flight is of the same order. 0: not used [m].
  double stairs_dz_sigma_m = 0.10;
  /// Where the level fit gives a dz its own sigma (floor_levels.hpp), that
  /// one, but never below this: the fit's noise model knows the sensor's
  /// noise, not every gust and door [m].
  double min_dz_sigma_m = 0.02;
  /// The walls of a building run in the same few directions on every floor:
  /// each keyframe's heading is held to where its local map's walls line up
  /// with those of the first `heading_reference_keyframes` (modulo 90 deg,
  /// Huber), within `heading_gate_rad` of them (beyond, the walls there are
  /// not the building's main ones). The direction is good to ~0.1 deg over
  /// a few hundred wall points; the odometry drifts ~0.5 deg a flight of
  /// stairs or a ride. false: no such factor.
  bool wall_heading = true;
  double heading_sigma_rad = 0.2 * 3.14159265358979 / 180;
  double heading_gate_rad = 5.0 * 3.14159265358979 / 180;
  int heading_reference_keyframes = 20;
  double prior_sigma = 1e-4;  ///< on the first keyframe [rad], [m]
  int max_iterations = 50;    ///< of the pose graph's optimiser
};

struct MappingConfig {
  odometry::OdometryConfig odometry;
  baro::BaroOptions baro;  ///< scan_cues are filled by the mapper
  transit::ScanCueConfig scan_cues;
  WallDirectionConfig walls;
  GraphConfig graph;
  /// The first scan's sensor pose in the map frame (a start pose known in a
  /// building's frame); none: the odometry's frame, gravity-aligned, the
  /// first sensor at the origin with heading 0.
  std::optional<Eigen::Isometry3d> first_pose;
  /// false: the barometer is not used (floors from the LiDAR's z alone).
  bool use_pressure = true;
  double keyframe_voxel_m = 0.05;  ///< keyframe clouds are kept at this grid
  double map_voxel_m = 0.05;       ///< one map point per voxel
  int max_ground_ring = 4;         ///< rings 0..this are ground channels (paper)
  /// Enclosed scans' returns within this range draw the car's footprint [m].
  double car_max_range_m = 2.5;
  /// Floor changes' dz from the floors' air (floor_levels.hpp).
  FloorLevelParams levels;
  /// Loops among keyframes of one floor (loop_closure.hpp).
  LoopClosureConfig loops;
  /// Scans whose returns cover less azimuth than this (the median scan's) are
  /// from a LiDAR blocked to a sector: a warning says the odometry may be off.
  /// A VLP-16 indoors returns all round [deg].
  double min_azimuth_coverage_deg = 270;
  /// Two rides whose cars' centres are this close are one elevator [m].
  double same_shaft_m = 0.75;
  /// Height of the shaft column drawn above the highest floor served [m].
  double shaft_column_height_m = 2.4;
};

struct MappingSummary {
  std::size_t scans = 0, skipped_scans = 0, keyframes = 0, map_points = 0, ground_points = 0;
  std::size_t pressure_samples = 0, pressure_gaps = 0;
  std::size_t floors = 0, transitions = 0, elevators = 0, stairs = 0;
  bool used_pressure = true;
  graph::FactorCounts factors;
  graph::OptimizeReport optimisation;
  double sensor_height_m = 0;
  std::size_t loop_queries = 0, loop_candidates = 0, loops_accepted = 0;
  /// Of the loops accepted, those whose candidate came from the position's search.
  std::size_t loops_accepted_by_position = 0;
  double loop_query_ms = 0;  ///< median per query: descriptors (made as added) and search
  double odometry_s = 0, finish_s = 0;  ///< wall time of the scans' pass and of finish()
  std::vector<std::string> warnings;
};

struct MapResult {
  io::MapFolder folder;    ///< poses and points in the map frame
  baro::FloorTrack track;  ///< floors and transitions as tracked (pressure or the LiDAR's z)
  std::vector<StampedPose> odometry;  ///< every accepted scan, odometry frame
  /// Per keyframe: queried by the loop search (empty when loops are off).
  std::vector<bool> loop_queried;
  MappingSummary summary;
};

/// Clocks: a stream's stamp that steps back by more than
/// baro.validation.clock_step_min_s, or forward by that much while the
/// other stream's stamps arriving with it go on as before, is that sensor's
/// clock stepped, not time passing: the stream from there is moved to follow
/// on (a warning says so). A gap of one stream while the other goes on with
/// it (a dropout), or of both (the recorder), is time passing.
class Mapper {
 public:
  /// `warn` receives one line per problem kind, as the odometry's.
  explicit Mapper(MappingConfig config = {}, std::function<void(const std::string&)> warn = {});

  void add_scan(const Scan& scan);
  void add_pressure(const PressureSample& sample);
  std::size_t scans() const { return scans_.size(); }
  const std::vector<ScanRecord>& scan_records() const { return scans_; }
  /// The loop search of later finish() calls (e.g. with and without floor labels).
  void set_loop_closure(const LoopClosureConfig& loops) { config_.loops = loops; }

  /// Floors, graph and map of what was added so far (callable again, e.g.
  /// with and without the barometer). Throws InputError when no scan could be
  /// used.
  MapResult finish() const { return finish(config_.use_pressure, config_.first_pose); }
  MapResult finish(bool use_pressure) const { return finish(use_pressure, config_.first_pose); }
  MapResult finish(bool use_pressure, const std::optional<Eigen::Isometry3d>& first_pose) const;

 private:
  // A stream's clock as its stamps arrive, checked against the other
  // stream's (Mapper::add_scan): the offset undoing its steps so far.
  struct StreamClock {
    double offset = 0;
    double last = std::numeric_limits<double>::quiet_NaN();  ///< corrected stamp
    double before_last = std::numeric_limits<double>::quiet_NaN();
    double pace = 0;  ///< the last interval that was no step [s]
    /// The other stream's newest corrected stamp when `last` arrived, and
    /// how many of its items have arrived since.
    double other_then = std::numeric_limits<double>::quiet_NaN();
    std::size_t other_since = 0;
  };
  double arrive(StreamClock& own, StreamClock& other, double stamp, const char* sensor);
  /// The loop descriptors of keyframe `k` as it is added.
  void describe(std::size_t k);

  MappingConfig config_;
  std::function<void(const std::string&)> warn_;
  StreamClock scan_clock_, pressure_clock_;
  std::vector<std::string> clock_events_;
  /// Per scan with returns: how many of 36 azimuth sectors of 10 deg have any.
  std::vector<int> azimuth_sectors_;
  odometry::LidarOdometry odometry_;
  transit::ScanCueTracker cues_;
  std::vector<ScanRecord> scans_;
  std::vector<KeyframeRecord> keyframes_;
  KeyframeDescriptors loop_descriptors_;  ///< when loops are on
  std::vector<PressureSample> pressure_;
  double odometry_s_ = 0;
};

}  // namespace munes::mapping
