#pragma once
// Loop candidates by Scan Context: a ring-key KD-tree (nanoflann) per floor
// label, kept up to date as keyframes arrive, so that a query finds every
// older keyframe of its floor outside the exclusion window, including
// those added since the robot last changed floor. Without labels one tree
// holds every keyframe (the ablation of the paper's Table 2).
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
};

struct LoopCandidate {
  std::size_t query = 0, match = 0;  ///< keyframe ids as added
  double distance = 1.0;             ///< Scan Context distance
  double yaw_rad = 0;                ///< query's heading minus the match's, from the shift
  PlaceOffset walls;                 ///< the query's place in the match's frame, from the walls
};

class LoopDetector {
 public:
  explicit LoopDetector(LoopDetectorConfig config = {});
  ~LoopDetector();
  LoopDetector(LoopDetector&&) noexcept;
  LoopDetector& operator=(LoopDetector&&) noexcept;

  /// Adds keyframe `id` (ids in the order of their stamps) and searches its
  /// best older match among the eligible ones of its floor label; the
  /// keyframe itself becomes searchable once it leaves the exclusion window
  /// of a later query. `path_m`: distance travelled up to it. With floor
  /// labels, a keyframe labelled kNoFloorLabel is left out.
  std::optional<LoopCandidate> add_and_query(std::size_t id, double stamp, double path_m,
                                             int floor_label, ScanContext context, WallImage walls);

  std::size_t keyframes() const { return contexts_.size(); }
  const LoopDetectorConfig& config() const { return config_; }

 private:
  struct Entry {
    std::size_t id = 0;
    double stamp = 0, path_m = 0;
    int label = 0;
  };
  struct Tree;
  /// The tree a label searches: its own, or the one of all without labels.
  int tree_key(int label) const { return config_.use_floor_labels ? label : 0; }
  Tree& tree_of(int label);
  /// The best of the Scan Context candidates (positions in contexts_) by their walls.
  std::optional<LoopCandidate> best_by_walls(
      std::vector<std::pair<ContextMatch, std::size_t>> matches, std::size_t id,
      const WallImage& walls) const;

  LoopDetectorConfig config_;
  std::vector<ScanContext> contexts_;
  std::vector<WallImage> walls_;
  std::vector<Entry> entries_;
  std::deque<std::size_t> pending_;  ///< entries not yet in a tree
  std::map<int, std::unique_ptr<Tree>> trees_;
};

}  // namespace munes::loop
