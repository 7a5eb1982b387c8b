#pragma once
// Evaluation of the LiDAR odometry on simulated runs, without the barometer:
// RPE over the parts of a run without an elevator ride, the altitude change
// over each stairs transition, and the motion the odometry reports while the
// robot rides a closed lift car.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "munes/core/trajectory.hpp"
#include "munes/odometry/lidar_odometry.hpp"
#include "munes/sim/motion.hpp"
#include "munes/sim/simulate.hpp"

namespace munes::eval {

struct OdometryRunMetrics {
  std::string building, scenario;
  std::uint64_t seed = 0;
  double duration_s = 0;
  std::size_t scans = 0;
  double path_length_m = 0;
  /// KITTI RPE translation over 10 m segments that overlap no elevator
  /// segment; NaN when no segment fits.
  double rpe_translation_percent = 0;
  double rpe_rotation_deg_per_m = 0;
  std::size_t rpe_segments = 0;
  /// |estimated - true| altitude change over each stairs transition [m].
  std::vector<double> stairs_dz_errors_m;
  /// Largest distance of the estimate from where it was when the car started
  /// moving, while the car moves (one a ride) [m].
  std::vector<double> elevator_motion_m;
  std::size_t degenerate_scans = 0;
  double odometry_ms_per_scan = 0;  ///< wall time, all threads
};

/// Metrics of an estimate (odometry frame, first pose anywhere) against the
/// ground truth and the segments of the run. The estimate is put into the
/// ground-truth frame through the first pose pair.
OdometryRunMetrics odometry_metrics(const Trajectory& ground_truth, const Trajectory& estimate,
                                    const std::vector<sim::MotionSegment>& segments,
                                    double segment_epoch);

/// Simulates one run in memory, runs the odometry on it, evaluates.
OdometryRunMetrics evaluate_odometry_run(const sim::BuildingSpec& building,
                                         const sim::SimulationConfig& simulation,
                                         const odometry::OdometryConfig& odometry = {});

struct OdometryEvaluationOptions {
  std::vector<std::string> buildings{"building1", "tower5", "campus"};
  std::vector<std::string> scenarios{"stairs", "elevator", "same-floor", "tour"};
  int seeds = 10;
  std::uint64_t first_seed = 1;
  double duration = 0;  ///< 0 = each scenario's own length
  double azimuth_step_deg = 0.2;
  /// Called after each run.
  std::function<void(const OdometryRunMetrics&)> on_run;
};

/// Mean and worst over the seeds of one building x scenario.
struct OdometryCellSummary {
  std::string building, scenario;
  std::size_t runs = 0;
  double rpe_mean = 0, rpe_worst = 0;              ///< [%], NaN when no run had a segment
  double stairs_dz_mean = 0, stairs_dz_worst = 0;  ///< [m], NaN without stairs
  double elevator_motion_mean = 0, elevator_motion_worst = 0;  ///< [m], NaN without rides
  double ms_per_scan_mean = 0;
};

std::vector<OdometryRunMetrics> evaluate_odometry(const OdometryEvaluationOptions& options);
std::vector<OdometryCellSummary> summarize_odometry(const std::vector<OdometryRunMetrics>& runs);

/// Targets of issue 4.
inline constexpr double kRpeTargetPercent = 0.5;
inline constexpr double kStairsDzTargetM = 0.10;
inline constexpr double kElevatorMotionTargetM = 0.05;

}  // namespace munes::eval
