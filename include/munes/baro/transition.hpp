#pragma once
// Floor changes as records, and how their kind (stairs or elevator) is told:
// the barometer's vertical speed, and where scans are at hand the LiDAR's
// cues, weighed together by munes::transit.
#include <limits>
#include <string>
#include <vector>

#include "munes/baro/altimeter.hpp"
#include "munes/transit/kind_classifier.hpp"

namespace munes::baro {

using transit::to_string;
using transit::TransitionKind;

struct Transition {
  double t_start = 0;  ///< [s] last still moment on the floor left
  double t_end = 0;    ///< [s] first still moment on the floor reached
  /// [s] the middle of the vertical movement that tells the kind (change_core
  /// of the largest part of the change, without stops on the way)
  double t_motion_start = 0, t_motion_end = 0;
  int from_floor = 0;
  int to_floor = 0;
  double dz_m = 0;  ///< measured altitude change, plateau edge to plateau edge
  /// dz_m's 1-sigma where a fit gave one (level_fit.hpp); NaN: not known [m]
  double dz_sigma_m = std::numeric_limits<double>::quiet_NaN();
  TransitionKind kind = TransitionKind::kStairs;
  double cruise_speed_mps = 0;  ///< typical |vertical speed| while moving
  double kind_confidence = 0;   ///< 0 (the cues were split) to 1 (all agreed fully)
  std::vector<transit::KindCue> kind_cues;
  std::vector<std::string> kind_cues_against;  ///< cues that voted for the other kind
};

struct KindParams {
  /// Which quantile of |v| over the moving samples counts as the cruise speed:
  /// high enough to skip a lift's ramps, low enough to skip a pressure step at a
  /// stairwell door.
  double cruise_quantile = 0.75;
  /// |v| below this is not movement when the cruise speed is taken [m/s].
  double moving_speed_mps = 0.08;
  transit::KindCueParams cues;
};

/// The middle of a vertical movement over [t_start, t_end] (altitudes sorted by
/// stamp): from the first sample that has covered `fraction` of the change to
/// the last that has not yet covered 1 - fraction of it. Door pulses, a shaft's
/// stack step and the walk in or out lie at a movement's ends; the middle is
/// where the robot is surely in the car or on the flights.
std::pair<double, double> change_core(const std::vector<AltitudeSample>& altitudes, double t_start,
                                      double t_end, double fraction = 0.25);

/// Cruise speed over [t_start, t_end] of a vertical-speed profile (sorted by stamp).
double cruise_speed(const std::vector<AltitudeSample>& vertical_speed, double t_start, double t_end,
                    const KindParams& params);

/// Sets each transition's kind, confidence and cues from its cruise speed and,
/// when `scans` is not empty, the LiDAR's cues over its vertical movement.
void classify_kinds(std::vector<Transition>& transitions,
                    const std::vector<transit::ScanCue>& scans, const KindParams& params,
                    const transit::ScanCueConfig& scan_config = {});

}  // namespace munes::baro
