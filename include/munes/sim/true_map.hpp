#pragma once
// A multifloor map from simulated scans at their true poses: what a perfect
// mapping pipeline would write. It feeds the navigation map until the
// mapping pipeline exists, and is the reference the pipeline is compared to.
#include <unordered_map>

#include "munes/io/map_folder.hpp"
#include "munes/sim/simulate.hpp"

namespace munes::sim {

struct TrueMapConfig {
  double voxel_m = 0.05;    ///< one point kept per voxel
  int max_ground_ring = 4;  ///< paper: rings 0..4 are ground
  double keyframe_distance_m = 0.25;
  double keyframe_angle_deg = 5.0;
};

class TrueMapBuilder {
 public:
  TrueMapBuilder(const BuildingSpec& spec, const SimulationConfig& sim, TrueMapConfig config = {});
  /// Adds a scan whose points are measured at sensor_at(stamp + point.time).
  void add(const Scan& scan, const std::function<Eigen::Isometry3d(double)>& sensor_at);
  /// Map folder content, with transitions, elevators and floors of the run.
  io::MapFolder finish(const SimulationResult& run) const;

 private:
  struct Cloud {
    std::unordered_map<std::uint64_t, io::MapPoint> voxels;
  };
  void insert(Cloud& cloud, const io::MapPoint& p);
  int floor_of(double base_z) const;

  const BuildingSpec& spec_;
  SimulationConfig sim_;
  TrueMapConfig cfg_;
  Cloud map_, ground_;
  std::vector<StampedPose> keyframes_;
};

}  // namespace munes::sim
