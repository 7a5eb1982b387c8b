#pragma once
// Loop closure for the multifloor map: Scan Context candidates among the
// keyframes of the same floor (munes::loop), each verified by registering
// the query keyframe's cloud to the match's from the descriptor's yaw, and
// by the floors' altitudes; the verified ones become robust loop factors.
#include <Eigen/Geometry>
#include <vector>

#include "munes/graph/pose_graph.hpp"
#include "munes/io/map_folder.hpp"
#include "munes/loop/loop_detector.hpp"
#include "munes/mapping/keyframe_store.hpp"

namespace munes::mapping {

struct LoopClosureConfig {
  /// Off until the search is measured on every preset (issue 23): `munes
  /// map --loops` turns it on.
  bool enabled = false;
  loop::LoopDetectorConfig detector;
  /// Verification: the registration must match this share of the query's
  /// points (two clouds of one place overlap most of their returns; two
  /// look-alike places only where their walls happen to coincide) ...
  double min_fitness = 0.5;
  /// ... within this point-to-plane RMS (3 cm range noise) [m] ...
  double max_rms_m = 0.06;
  /// ... and turn the query by at most this against the map's heading: the
  /// map's heading drifts by tenths of a degree a flight or a ride, a
  /// symmetric room registered the wrong way round turns it by 90 or 180 [rad].
  double max_yaw_disagreement_rad = 15.0 * 3.14159265358979 / 180;
  /// A loop between keyframes whose altitudes differ by more than this
  /// share of a storey joins two floors: impossible [-].
  double max_altitude_storeys = 0.5;
  /// A loop is a return to a place: the registered query stands within
  /// this of the match, horizontally. Farther apart, two keyframes saw one
  /// corridor from two spots, which the descriptor cannot tell apart from a
  /// look-alike place [m].
  double max_separation_m = 2.0;
  double correspondence_m = 0.5;  ///< registration: largest match distance [m]
  double kernel_m = 0.1;          ///< and its kernel's scale [m]
  /// A verified loop's relative pose, 1-sigma: the registration of two
  /// clouds of one place is good to a few centimetres and a few tenths of a
  /// degree [m], [rad].
  double translation_sigma_m = 0.05;
  double rotation_sigma_rad = 0.5 * 3.14159265358979 / 180;
};

struct VerifiedLoop {
  std::size_t match = 0, query = 0;  ///< keyframe indices
  Eigen::Isometry3d match_to_query;  ///< the query's pose in the match's frame
};

struct LoopSearch {
  std::vector<io::MapLoop> candidates;  ///< every candidate, verified or refused
  std::vector<VerifiedLoop> accepted;
  std::vector<double> query_ms;  ///< per query: descriptors and search, one core [ms]
  std::vector<bool> queried;     ///< per keyframe: a query (with labels, those on a floor)
};

/// Every keyframe queried in time order (its tree holds the older keyframes
/// of `labels[k]`'s floor outside the exclusion window; with labels, those
/// labelled loop::kNoFloorLabel are not queried). `poses`: the map's
/// keyframe poses before loop closure; `floor_below_m` the sensor's height
/// above the floor where a keyframe did not see it; `storey_m` the height of
/// a storey.
LoopSearch search_loops(const std::vector<KeyframeRecord>& keyframes,
                        const std::vector<int>& labels, const std::vector<Eigen::Isometry3d>& poses,
                        double floor_below_m, double storey_m, const LoopClosureConfig& config);

/// The verified loops as robust factors (PoseGraph::add_loop) with the
/// configured sigmas.
void add_loop_factors(graph::PoseGraph& graph, const std::vector<VerifiedLoop>& loops,
                      const LoopClosureConfig& config);

}  // namespace munes::mapping
