#pragma once
// The paper's elevator cue on LiDAR scans: inside a closed car every return is
// close, so the mean of the squared point distances of a scan falls below a
// threshold. Hysteresis and a minimum duration keep a doorway or a small room
// from counting. On its own it also fires in a narrow stairwell: it is one cue
// of several (kind_classifier.hpp), and the odometry's enclosure hold.
#include <vector>

#include "munes/core/types.hpp"

namespace munes::transit {

struct EnclosureConfig {
  double enter_threshold_m2 = 2.5;  ///< authors' code: 2.5 to 3.0 m^2
  double exit_threshold_m2 = 4.0;   ///< hysteresis: leave only above this
  double min_duration_s = 4.0;      ///< shorter enclosures are not rides
  double exit_hold_s = 0.5;         ///< must stay above exit_threshold this long
  std::size_t min_points = 100;     ///< fewer valid points: scan not judged
  double max_range_m = 100.0;       ///< points beyond are ignored
};

/// Mean squared distance of the finite points of a scan [m^2]; NaN when it
/// has fewer than `min_points` valid points.
double mean_squared_distance(const Scan& scan, const EnclosureConfig& config = {});

struct EnclosedInterval {
  double t_start = 0, t_end = 0;
  double mean_squared_distance = 0;  ///< average over the interval [m^2]
};

/// Incremental detector: feed scans in time order.
class EnclosureDetector {
 public:
  explicit EnclosureDetector(EnclosureConfig config = {}) : cfg_(config) {}
  /// Returns true while the robot is judged enclosed.
  bool add(double stamp, double mean_squared_distance);
  bool add(const Scan& scan) { return add(scan.stamp, mean_squared_distance(scan, cfg_)); }
  /// Closes an open interval at the last stamp.
  void finish();
  const std::vector<EnclosedInterval>& intervals() const { return intervals_; }

 private:
  EnclosureConfig cfg_;
  bool candidate_ = false;  ///< below the enter threshold, not yet long enough
  bool inside_ = false;
  double start_ = 0, last_ = 0, above_since_ = -1;
  double sum_ = 0;
  std::size_t n_ = 0;
  std::vector<EnclosedInterval> intervals_;
};

}  // namespace munes::transit
