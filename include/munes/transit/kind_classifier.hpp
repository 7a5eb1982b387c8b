#pragma once
// Stairs or elevator: several cues of a floor change weighed together. Each
// cue votes in [-1, 1] (positive: elevator) with a weight; the kind is the
// sign of the weighted mean and its confidence the mean's magnitude. A cue
// that votes against the decision is named, so a user sees where the
// evidence disagreed instead of a silent guess.
#include <string>
#include <vector>

#include "munes/transit/scan_cues.hpp"

namespace munes::transit {

enum class TransitionKind { kStairs, kElevator };
const char* to_string(TransitionKind kind);

struct KindCueParams {
  /// Lifts cruise at about 1 m/s or faster; people and robots on stairs climb
  /// at 0.15 to 0.35 m/s. The boundary sits between the two [m/s].
  double elevator_min_speed_mps = 0.45;
  /// A cruise speed this far from the boundary votes fully [m/s].
  double speed_full_vote_mps = 0.25;
  /// Cars are at most about 2.1 x 2.7 m (bed lifts): from inside, no wall is
  /// further than this in any direction (the sectors' median ranges) [m].
  double car_max_extent_m = 1.6;
  /// Inside a car the scan's range deciles move less than this in a second:
  /// range noise averages out, the walls move with the robot [m].
  double still_scene_change_m = 0.04;
  /// A share of the scans during the vertical movement this far from one half
  /// votes fully.
  double share_full_vote = 0.3;
  double weight_vertical_speed = 1.0;
  /// The paper's cue, mean squared distance under the enter threshold: it
  /// also fires in narrow stairwells, so it counts half.
  double weight_close_returns = 0.5;
  double weight_small_enclosure = 1.0;
  double weight_still_scene = 1.0;
};

struct KindCue {
  std::string name;  ///< vertical_speed_mps | close_returns_share | small_enclosure_share |
                     ///< still_scene_share
  double value = 0;  ///< what was measured, in the unit its name says
  double vote = 0;   ///< [-1, 1], positive for elevator
  double weight = 0;
};

struct KindDecision {
  TransitionKind kind = TransitionKind::kStairs;
  double confidence = 0;  ///< |weighted mean vote|, 0 (a coin toss) to 1
  std::vector<KindCue> cues;
  std::vector<std::string> against;  ///< cues that voted for the other kind
};

/// The barometer's cue: the cruise speed of the vertical movement.
KindCue vertical_speed_cue(double cruise_speed_mps, const KindCueParams& params = {});

/// The LiDAR's cues over the vertical movement [t0, t1] from per-scan cues in
/// time order; empty when no judged scan lies in it.
std::vector<KindCue> scan_cues_over(const std::vector<ScanCue>& scans, double t0, double t1,
                                    const ScanCueConfig& scan_config = {},
                                    const KindCueParams& params = {});

/// Weighs the cues; with none it says stairs at confidence 0.
KindDecision decide_kind(std::vector<KindCue> cues);

}  // namespace munes::transit
