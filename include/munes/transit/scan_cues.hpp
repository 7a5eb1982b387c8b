#pragma once
// What one LiDAR scan says about being inside a lift car. Inside a closed car
// the walls move with the robot: every direction ends at a wall about a metre
// away, and the scan stays the same from one second to the next while the
// altitude changes. In a stairwell, however narrow, some direction looks along
// the flights, and the robot walks through a scene that changes.
#include <deque>
#include <vector>

#include "munes/core/types.hpp"
#include "munes/transit/enclosure.hpp"

namespace munes::transit {

struct ScanCueConfig {
  EnclosureConfig enclosure;  ///< the mean-squared-distance cue and the valid ranges
  /// Azimuth sectors for the extent: 30 deg each, narrow enough that a corridor
  /// seen through one side shows as a sector of its own.
  int sectors = 12;
  /// A sector needs this many returns for its median range to count.
  std::size_t min_sector_points = 20;
  /// The scene change compares each scan with the one this long before: a walk
  /// of 0.3 m/s or more moves the robot a few decimetres in that time [s].
  double change_lag_s = 1.0;
  /// A ring needs this many returns for its range quantiles to count.
  std::size_t min_ring_points = 50;
};

struct ScanCue {
  double stamp = 0;     ///< [s]
  double msd_m2 = 0;    ///< mean squared point distance; NaN: too few points
  double extent_m = 0;  ///< largest of the sectors' median horizontal ranges; NaN: unknown
  double change_m =
      0;  ///< mean change of the rings' range quantiles over change_lag_s; NaN: no earlier scan
};

/// Feed scans in time order; one cue per scan.
class ScanCueTracker {
 public:
  explicit ScanCueTracker(ScanCueConfig config = {}) : cfg_(config) {}
  const ScanCue& add(const Scan& scan);
  const std::vector<ScanCue>& cues() const { return cues_; }

 private:
  struct Signature {
    double stamp = 0;
    std::vector<float> quantiles;  ///< per ring, NaN where the ring had too few returns
  };
  ScanCueConfig cfg_;
  std::deque<Signature> recent_;
  std::vector<ScanCue> cues_;
};

/// The extent of a scan [m]: NaN when fewer than half the sectors have returns.
double enclosure_extent(const Scan& scan, const ScanCueConfig& config = {});

}  // namespace munes::transit
