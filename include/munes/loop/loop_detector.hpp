#pragma once
// Loop candidates by Scan Context: a ring-key KD-tree (nanoflann) per floor
// label, kept up to date as keyframes arrive, so that a query finds every
// older keyframe of its floor outside the exclusion window, including
// those added since the robot last changed floor. Without labels one tree
// holds every keyframe (the ablation of the paper's Table 2).
#include <cstddef>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "munes/loop/scan_context.hpp"

namespace munes::loop {

struct LoopDetectorConfig {
  ScanContextConfig context;
  double distance_threshold = 0.2;  ///< a candidate's column-shift distance at most (paper)
  int ring_key_neighbours = 10;     ///< nearest ring keys compared in full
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
  /// of a later query. `path_m`: distance travelled up to it.
  std::optional<LoopCandidate> add_and_query(std::size_t id, double stamp, double path_m,
                                             int floor_label, ScanContext context);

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

  LoopDetectorConfig config_;
  std::vector<ScanContext> contexts_;
  std::vector<Entry> entries_;
  std::deque<std::size_t> pending_;  ///< entries not yet in a tree
  std::map<int, std::unique_ptr<Tree>> trees_;
};

}  // namespace munes::loop
