#pragma once
// From a run's records to its pose graph: which keyframes stand on which
// floor, the odometry between keyframes weighted by what the scans
// constrained, and the barometer's knowledge as altitude factors.
#include <map>
#include <vector>

#include "munes/baro/floor_tracker.hpp"
#include "munes/graph/pose_graph.hpp"
#include "munes/mapping/keyframe_store.hpp"
#include "munes/mapping/mapper.hpp"

namespace munes::mapping {

/// Where a keyframe is: on floor `floor`'s plateau, or within a transition
/// (then `floor` is the floor it left).
struct KeyframePlace {
  int floor = 0;
  bool on_floor = true;
};

/// Floor plateaus lie between transitions: before the first, the track's
/// start floor; after transition i, its to_floor. A keyframe within
/// `guard_s` of a transition's [t_start, t_end] is not on a floor.
std::vector<KeyframePlace> place_keyframes(const std::vector<KeyframeRecord>& keyframes,
                                           const baro::FloorTrack& track, double guard_s);

/// The loop search's floor label of each keyframe: its floor where it stands
/// on one; inside a stairs transition (within `guard_s`), the floor whose
/// level (`floor_level`: ground z per label) its feet are at, within a third
/// of a riser: the barometer's plateau begins seconds after the robot steps
/// off the stairs (its trailing mean lags) while the LiDAR's height already
/// shows the floor, and a stairwell's landing is part of its floor.
/// loop::kNoFloorLabel elsewhere (on the steps, in a car). A landing's
/// keyframes are marked in_stairwell: every stairwell of a design looks the
/// same there. `poses`: the keyframes' sensor poses.
LoopFloorLabels loop_floor_labels(const std::vector<KeyframeRecord>& keyframes,
                                  const std::vector<KeyframePlace>& places,
                                  const baro::FloorTrack& track,
                                  const std::vector<Eigen::Isometry3d>& poses,
                                  const std::map<int, double>& floor_level, double sensor_height_m,
                                  double guard_s);

/// The 6x6 information (rotation, translation; in keyframe `from`'s frame)
/// of the odometry between keyframes `from` and `to`: the mean of their
/// scans' translation information, each direction's share I / (I + floor),
/// and no z where the LiDAR was blind (an enclosed scan, or the interval
/// overlapping the core of a ride's height change).
graph::Matrix6d odometry_information(const std::vector<ScanRecord>& scans,
                                     const KeyframeRecord& from, const KeyframeRecord& to,
                                     bool blind_z, const GraphConfig& config);

struct BuiltGraph {
  graph::PoseGraph graph;
  std::map<int, std::size_t> floor_variable;  ///< floor label -> graph floor index
};

/// Nodes (at `origin` * their odometry pose: the map frame), odometry, the
/// prior, the floors' flatness, and (with `use_pressure`) each floor
/// change's barometric dz once between the keyframes either side.
BuiltGraph build_graph(const std::vector<KeyframeRecord>& keyframes,
                       const std::vector<ScanRecord>& scans, const baro::FloorTrack& track,
                       const std::vector<KeyframePlace>& places, double sensor_height_m,
                       bool use_pressure, const GraphConfig& config,
                       const Eigen::Isometry3d& origin = Eigen::Isometry3d::Identity());

}  // namespace munes::mapping
