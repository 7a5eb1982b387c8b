#pragma once
// Loop closure for the multifloor map: candidates among the keyframes of
// the same floor (munes::loop: by position, else by Scan Context), each
// verified by registering the query keyframe's cloud to the match's from
// the candidate's yaw, by the floors' altitudes and by the odometry's
// possible drift; the verified ones become robust loop factors.
#include <Eigen/Geometry>
#include <vector>

#include "munes/graph/pose_graph.hpp"
#include "munes/io/map_folder.hpp"
#include "munes/loop/loop_detector.hpp"
#include "munes/mapping/keyframe_store.hpp"

namespace munes::mapping {

struct LoopClosureConfig {
  /// On by default; `munes map --no-loops` turns it off (the paper's Table 1
  /// measures without loop closing).
  bool enabled = true;
  loop::LoopDetectorConfig detector;
  /// A query within this path of the last accepted loop's query is not
  /// verified: the place is tied already, one loop a metre gives the graph
  /// what a denser chain would, and each verification costs a registration
  /// (0: every query) [m].
  double loop_spacing_m = 1.0;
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
  /// The translation's information follows the registration's, as the
  /// odometry's does (GraphConfig::information_floor): a direction the two
  /// clouds constrain less than this (mean squared residual change for 1 m)
  /// weighs little, so a loop in a corridor ties across it and not along.
  double information_floor = 0.02;
};

struct VerifiedLoop {
  std::size_t match = 0, query = 0;  ///< keyframe indices
  Eigen::Isometry3d match_to_query;  ///< the query's pose in the match's frame
  /// The registration's translation information, match's frame
  /// (odometry::RegistrationResult::translation_information).
  Eigen::Matrix3d translation_information = Eigen::Matrix3d::Identity();
};

struct LoopSearch {
  std::vector<io::MapLoop> candidates;  ///< every candidate, verified or refused
  std::vector<VerifiedLoop> accepted;
  std::vector<double> query_ms;  ///< per query: descriptors and search, one core [ms]
  /// Per keyframe: a query (with labels, those on a floor; on a stairwell's
  /// landing, only with positions).
  std::vector<bool> queried;
};

/// Each keyframe's floor label for the loop search (loop_floor_labels).
struct LoopFloorLabels {
  std::vector<int> label;
  /// Labelled only for standing on a stairwell's landing: a position query
  /// and match only (loop::LoopKeyframe::in_stairwell).
  std::vector<bool> in_stairwell;
};

/// The loop descriptors of the keyframes, made as each is added (its cloud
/// in the cache, its attitude known), with the time each took.
struct KeyframeDescriptors {
  loop::ScanContextConfig context;
  loop::WallImageConfig walls;
  std::vector<loop::LoopDescriptor> descriptors;
  std::vector<double> ms;  ///< per keyframe [ms]
  /// Made with `config`'s descriptor settings, for each of `keyframes`.
  bool fit(const LoopClosureConfig& config, std::size_t keyframes) const {
    return context == config.detector.context && walls == config.detector.walls &&
           descriptors.size() == keyframes;
  }
};

/// The descriptors of keyframe `k` at `pose` (its cloud levelled by the
/// pose's attitude); `floor_below_m` the sensor's height above the floor
/// where the keyframe did not see it.
loop::LoopDescriptor describe_keyframe(const KeyframeRecord& k, const Eigen::Isometry3d& pose,
                                       double floor_below_m, const LoopClosureConfig& config);

/// Every keyframe queried in time order (its tree holds the older keyframes
/// of `labels.label[k]`'s floor outside the exclusion window; with labels,
/// those labelled loop::kNoFloorLabel are not queried, and those in a
/// stairwell only by position). `poses`: the map's
/// keyframe poses before loop closure; `descriptors` as the keyframes were
/// added (made here from `poses` where they do not fit `config`);
/// `floor_below_m` the sensor's height above the floor where a keyframe did
/// not see it; `storey_m` the height of a storey.
LoopSearch search_loops(const std::vector<KeyframeRecord>& keyframes,
                        const KeyframeDescriptors& descriptors, const LoopFloorLabels& labels,
                        const std::vector<Eigen::Isometry3d>& poses, double floor_below_m,
                        double storey_m, const LoopClosureConfig& config);

/// The verified loops as robust factors (PoseGraph::add_loop) with the
/// configured sigmas.
void add_loop_factors(graph::PoseGraph& graph, const std::vector<VerifiedLoop>& loops,
                      const LoopClosureConfig& config);

}  // namespace munes::mapping
