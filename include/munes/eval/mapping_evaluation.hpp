#pragma once
// Evaluation of the multifloor map on simulated runs (in memory, no bag):
// the elevation error of the paper's Table 1, the trajectory's ATE, each
// floor's altitude, tilt and flatness, with and without the barometer.
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "munes/eval/loop_evaluation.hpp"
#include "munes/eval/map_route_metrics.hpp"
#include "munes/mapping/mapper.hpp"
#include "munes/sim/simulate.hpp"

namespace munes::eval {

/// What one map of a run gets right, against the simulator's truth.
struct MapMetrics {
  /// Table 1: |estimated - true| altitude change between the first and the
  /// last floor plateau of the run (stairs, elevator, tour), or for a run on
  /// one floor the mean |z drift| of the sensor over the run [m].
  double elevation_error_m = 0;
  double ate_m = 0;  ///< RMSE, SE(3)-aligned, every scan [m]
  /// Largest |mapped - true| floor altitude relative to the start floor [m];
  /// NaN when the map's floor labels do not match the floors visited.
  double floor_altitude_error_m = 0;
  double max_tilt_deg = 0;      ///< largest angle between two floors' ground planes
  double max_ground_std_m = 0;  ///< largest floor's ground-point spread about its plane
  std::size_t floors = 0, transitions = 0, elevators = 0;
  bool floors_match = true;   ///< the map's floor labels are the floors visited
  bool loops_closed = false;  ///< the map was made with loop closure on
  /// The run's revisits, and with loops closed the loops accepted into the
  /// graph, the false ones (keyframes truly more than 2 m apart or on two
  /// floors) and the revisits closed, in all and per source.
  DetectorMetrics loops;
};

struct MappingRunMetrics {
  std::string building, scenario;
  std::uint64_t seed = 0;
  double duration_s = 0;
  std::size_t scans = 0;
  MapMetrics munes;       ///< LiDAR and barometer
  MapMetrics lidar_only;  ///< the same odometry, the barometer ignored
  double wall_s = 0;      ///< mapping (both maps), without the simulation
  /// With loop closure on: the ATE of the same run's map without it [m]; NaN otherwise.
  double ate_without_loops_m = std::numeric_limits<double>::quiet_NaN();
  MapRouteMetrics routes;  ///< the map's routes against the building's, when checked
};

/// Metrics of a map (`result`, map frame anywhere) against a simulated run.
MapMetrics map_metrics(const mapping::MapResult& result, const sim::BuildingSpec& spec,
                       const sim::SimulationResult& run, const std::string& scenario);

struct MappingEvaluationOptions {
  std::vector<std::string> buildings;  ///< presets or spec files; the caller chooses
  std::vector<std::string> scenarios;
  int seeds = 1;  ///< runs per building and scenario
  std::uint64_t first_seed = 1;
  double azimuth_step_deg = 0.2;
  Eigen::Isometry3d mount = Eigen::Translation3d(0, 0, 0.75) * Eigen::Isometry3d::Identity();
  mapping::MappingConfig mapping;
  /// Also plan between the places each run stood on, on its map and on the
  /// building (the map is then made in the building's frame).
  bool check_routes = false;
  MapRouteOptions routes;
  /// Called after each run (from the thread that ran it, one at a time).
  std::function<void(const MappingRunMetrics&)> on_run;
};

/// Every building x scenario x run, two runs at a time.
std::vector<MappingRunMetrics> evaluate_mapping(const MappingEvaluationOptions& options);

/// Mean and standard deviation of a list [m].
struct MeanStd {
  double mean = 0, std = 0;
  std::size_t n = 0;
};
MeanStd mean_std(const std::vector<double>& values);

}  // namespace munes::eval
