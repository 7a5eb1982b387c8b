#pragma once
// A whole simulated recording: motion, LiDAR scans and pressure samples in
// time order, and the exact ground truth. ROS-free: the caller decides where
// messages go (the CLI writes a ROS1 bag).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "munes/sim/barometer.hpp"
#include "munes/sim/faults.hpp"
#include "munes/sim/lidar.hpp"
#include "munes/sim/scenario.hpp"

namespace munes::sim {

struct SimulationConfig {
  std::string scenario = "tour";
  std::optional<RouteSpec> route;  ///< when set, this route instead of the scenario
  std::uint64_t seed = 0;
  double duration = 0;  ///< 0 = the scenario's own length
  Vlp16Config lidar;
  BarometerConfig barometer;
  MotionConfig motion;
  /// Pose of the LiDAR (and barometer) on the robot base.
  Eigen::Isometry3d mount = Eigen::Translation3d(0, 0, 0.75) * Eigen::Isometry3d::Identity();
  double epoch = 1700000000.0;  ///< added to all stamps, as in a real bag [s]
  double ground_truth_rate_hz = 200;
  SensorFaults faults;  ///< none by default
};

struct SimulationSink {
  /// Called once, after the route is planned and before the first scan.
  std::function<void(const Motion&)> on_motion;
  std::function<void(const Scan&)> on_scan;
  /// The same with the time the scan arrives (absolute), which a clock jump
  /// (faults.scan_clock_jumps) sets apart from its header stamp; called
  /// instead of on_scan when set.
  std::function<void(const Scan&, double)> on_scan_received;
  std::function<void(const PressureSample&)> on_pressure;
  /// The same with the time the sample arrives (faults.baro_clock_jumps);
  /// called instead of on_pressure when set.
  std::function<void(const PressureSample&, double)> on_pressure_received;
  /// Called after every scan with (scans done, scans in all).
  std::function<void(std::size_t, std::size_t)> on_progress;
};

struct SimulationResult {
  Motion motion;
  std::vector<StampedPose> ground_truth;  ///< LiDAR poses, absolute stamps
  std::size_t scans = 0;
  std::size_t points = 0;
  std::size_t beams = 0;
  std::size_t pressure_samples = 0;
  double epoch = 0;
  std::vector<int> floors_visited;  ///< in order of visits
};

/// The run's pressure samples as its barometer gives them (config.faults
/// applied), in the order they arrive: stamps relative to the start, clock
/// jumps included; `arrival` (when given) gets each one's true time.
std::vector<PressureSample> barometer_stream(const BuildingSpec& spec,
                                             const BuildingGeometry& geometry, const Motion& motion,
                                             const SimulationConfig& config,
                                             std::vector<double>* arrival = nullptr);

/// Pose of the sensor in the building frame at relative time t.
Eigen::Isometry3d sensor_pose(const Motion& motion, const Eigen::Isometry3d& mount, double t);

/// What the barometer model needs of a run: the sensor's altitude and the
/// pressure zone it is in (stairwell, elevator shaft) over time.
BarometerInput barometer_input(const BuildingSpec& spec, const BuildingGeometry& geometry,
                               const Motion& motion, const Eigen::Isometry3d& mount);

SimulationResult simulate(const BuildingSpec& spec, const SimulationConfig& config,
                          const SimulationSink& sink);

/// segments.json: floor plateaus with their true altitude, stairs and
/// elevator transitions with from and to floor; absolute stamps; the sensor
/// faults simulated (`faults`, as given to --fault).
std::string segments_json(const BuildingSpec& spec, const SimulationConfig& config,
                          const SimulationResult& result);

}  // namespace munes::sim
