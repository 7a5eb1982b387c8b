#pragma once
// Loop candidates from two sources, both among the older keyframes of the
// query's floor label outside the exclusion window (including those added
// since the robot last changed floor):
// - position: keyframes whose estimate lies within the odometry's possible
//   drift of the query's (a floor plus the drift per metre times the path
//   between the two), as LIO-SAM and hdl_graph_slam search;
// - Scan Context: a ring-key KD-tree (nanoflann) per floor label, for when
//   that radius has grown past what a position can tell (a long way round,
//   a ride onto a floor mapped before) or where the position finds none.
// Either candidate must lay its walls on the query's (wall_image.hpp).
// Without labels one tree holds every keyframe (the ablation of the
// paper's Table 2).
#include <cstddef>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "munes/loop/scan_context.hpp"
#include "munes/loop/wall_image.hpp"

namespace munes::loop {

/// The label of a keyframe on no floor (on stairs, in a car): with floor
/// labels it is neither a query nor a match, since a stairwell or a car
/// looks the same on every floor and its floor is not known.
inline constexpr int kNoFloorLabel = std::numeric_limits<int>::min();

struct LoopDetectorConfig {
  ScanContextConfig context;
  WallImageConfig walls;
  double distance_threshold = 0.2;  ///< a candidate's column-shift distance at most (paper)
  int ring_key_neighbours = 10;     ///< nearest ring keys compared in full
  /// The closest candidates by Scan Context whose walls are then laid on
  /// the query's (wall_image.hpp); the best fit among them is the match.
  int wall_checks = 5;
  /// A match's walls: this share of the query's wall cells on them at the
  /// best translation at least (the same place seen again from a metre or
  /// two away keeps nearly all its walls in view) ...
  double min_wall_overlap = 0.9;
  /// ... and the best translation at most this long: farther apart, two
  /// keyframes saw one place from two spots [m].
  double max_offset_m = 1.5;
  /// Where another translation 2 m away fits nearly as well (the best
  /// share times this or more), the walls are a ridge: a corridor seen from
  /// anywhere along it, which the walls cannot place and the descriptor
  /// cannot either (uniform corridors 20-30 m apart give near-identical
  /// grids): no match.
  double max_runner_up = 0.85;
  /// A keyframe this recent is not a loop: the odometry still holds it, and
  /// its grid matches the query's only because the robot has hardly moved.
  /// Both must hold to be a candidate [s], [m].
  double exclude_recent_s = 30.0;
  double exclude_path_m = 10.0;
  bool use_floor_labels = true;
  /// Position candidates: older keyframes of the floor within
  /// position_floor_m + drift_per_m * (path between the two) of the query's
  /// estimate. The odometry drifts by at most 0.36 % of the path over 10 m
  /// (RPE, BENCHMARKS.md), its heading by tenths of a degree a floor: half a
  /// per cent bounds the drift a long way round; the floor covers a revisit's
  /// 2 m and the registration's reach [m], [-].
  bool use_positions = true;
  double position_floor_m = 2.0;
  double drift_per_m = 0.005;
  /// Past this radius a position tells little of where the robot is (a
  /// room's width): Scan Context alone [m].
  double max_position_radius_m = 8.0;
  /// The nearest keyframes within the radius whose walls are checked.
  int position_checks = 5;
  /// A position candidate's walls: the position says where the query stands,
  /// so the walls need only show one place seen again: this share of the
  /// query's wall cells on the match's (two views 2 m apart in one room
  /// share about three quarters) ...
  double position_min_wall_overlap = 0.75;
  /// ... within a revisit's 2 m and half a wall cell. A ridge (a corridor)
  /// is no reason to refuse: the estimate places the query along it, and the
  /// loop's factor leaves that direction to the odometry (loop_closure.hpp) [m].
  double position_max_offset_m = 2.25;
};

/// Where a candidate came from.
enum class CandidateSource { kPosition, kScanContext };
/// "position", "scan_context".
const char* to_string(CandidateSource source);

/// A keyframe as the detector sees it.
struct LoopKeyframe {
  std::size_t id = 0;  ///< ids in the order of their stamps
  double stamp = 0;    ///< [s]
  double path_m = 0;   ///< distance travelled up to it [m]
  int floor_label = 0;
  /// The map's estimate (before loop closure): horizontal position [m] and heading [rad].
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw_rad = 0;
  /// On a stairwell's landing: every stairwell of one design looks the same
  /// there, so its appearance cannot tell which one this is. With floor
  /// labels it is searched and found by position only, not by Scan Context.
  bool in_stairwell = false;
};

/// What the detector keeps of a keyframe's cloud.
struct LoopDescriptor {
  ScanContext context;
  WallImage walls;
};

/// Both descriptors of a levelled keyframe cloud (LevelPoint: z up from the
/// sensor); `floor_below_m`: the floor's depth under the sensor.
LoopDescriptor make_loop_descriptor(const std::vector<LevelPoint>& points, double floor_below_m,
                                    const ScanContextConfig& context, const WallImageConfig& walls);

struct LoopCandidate {
  std::size_t query = 0, match = 0;  ///< keyframe ids as added
  CandidateSource source = CandidateSource::kScanContext;
  double distance = 1.0;  ///< Scan Context distance (1: a position candidate, not compared)
  double yaw_rad = 0;     ///< query's heading minus the match's: the shift's or the estimate's
  PlaceOffset walls;      ///< the query's place in the match's frame, from the walls
  /// The odometry's possible drift between the two (position_floor_m +
  /// drift_per_m * path between them): a loop that moves the query farther
  /// from its estimate joins two places that look alike [m].
  double search_radius_m = 0;
};

class LoopDetector {
 public:
  explicit LoopDetector(LoopDetectorConfig config = {});
  ~LoopDetector();
  LoopDetector(LoopDetector&&) noexcept;
  LoopDetector& operator=(LoopDetector&&) noexcept;

  /// Searches keyframe `k`'s best older match among the eligible ones of its
  /// floor label (a position candidate first, else Scan Context's), then adds
  /// it: it becomes searchable once it leaves the exclusion window of a later
  /// query. With floor labels, a keyframe labelled kNoFloorLabel is left out,
  /// and one in a stairwell takes part by position only.
  std::optional<LoopCandidate> add_and_query(const LoopKeyframe& k, LoopDescriptor descriptor);
  /// Whether add_and_query searches a match for `k` (by either source).
  bool searches(const LoopKeyframe& k) const;
  /// Adds `k` without a search.
  void add(const LoopKeyframe& k, LoopDescriptor descriptor);

  std::size_t keyframes() const { return entries_.size(); }
  const LoopDetectorConfig& config() const { return config_; }

 private:
  struct Tree;
  /// The tree a label searches: its own, or the one of all without labels.
  int tree_key(int label) const { return config_.use_floor_labels ? label : 0; }
  Tree& tree_of(int label);
  /// Whether Scan Context may propose `k` or propose a match for it.
  bool by_appearance(const LoopKeyframe& k) const {
    return !(config_.use_floor_labels && k.in_stairwell);
  }
  /// Moves the keyframes that have left the exclusion window of `k` into their trees.
  void release(const LoopKeyframe& k);
  /// The drift possible between an older entry and `k` [m].
  double search_radius(const LoopKeyframe& older, const LoopKeyframe& k) const;
  /// Whether the walls of entry `position` seen from `k` at `yaw` pass the
  /// checks of a candidate from `source`.
  std::optional<PlaceOffset> walls_fit(const WallImage& walls, std::size_t position, double yaw,
                                       CandidateSource source) const;
  std::optional<LoopCandidate> by_position(const LoopKeyframe& k, const WallImage& walls) const;
  std::optional<LoopCandidate> by_scan_context(const LoopKeyframe& k,
                                               const LoopDescriptor& d) const;

  LoopDetectorConfig config_;
  std::vector<LoopKeyframe> entries_;
  std::vector<LoopDescriptor> descriptors_;
  std::deque<std::size_t> pending_;  ///< entries not yet searchable
  std::map<int, std::unique_ptr<Tree>> trees_;
  std::map<int, std::vector<std::size_t>> searchable_;  ///< per tree key: entries, in order
};

}  // namespace munes::loop
