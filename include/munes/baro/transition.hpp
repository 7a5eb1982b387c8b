#pragma once
// Floor changes as records, and how their kind (stairs or elevator) is told.
#include <string>
#include <vector>

#include "munes/baro/altimeter.hpp"

namespace munes::baro {

enum class TransitionKind { kStairs, kElevator };
const char* to_string(TransitionKind kind);

struct Transition {
  double t_start = 0;  ///< [s] last still moment on the floor left
  double t_end = 0;    ///< [s] first still moment on the floor reached
  int from_floor = 0;
  int to_floor = 0;
  double dz_m = 0;  ///< measured altitude change, plateau edge to plateau edge
  TransitionKind kind = TransitionKind::kStairs;
  double cruise_speed_mps = 0;  ///< typical |vertical speed| while moving
};

struct KindParams {
  /// Lifts cruise at about 1 m/s or faster; people and robots on stairs climb at
  /// 0.15 to 0.35 m/s. The boundary sits between the two.
  double elevator_min_speed_mps = 0.45;
  /// Which quantile of |v| over the moving samples counts as the cruise speed:
  /// high enough to skip a lift's ramps, low enough to skip a pressure step at a
  /// stairwell door.
  double cruise_quantile = 0.75;
  /// |v| below this is not movement when the cruise speed is taken [m/s].
  double moving_speed_mps = 0.08;
};

/// Cruise speed over [t_start, t_end] of a vertical-speed profile (sorted by stamp).
double cruise_speed(const std::vector<AltitudeSample>& vertical_speed, double t_start, double t_end,
                    const KindParams& params);
TransitionKind classify_kind(double cruise_speed_mps, const KindParams& params);

/// A time span, e.g. an elevator ride found by the LiDAR detector.
struct TimeInterval {
  double start = 0;
  double end = 0;
};

/// Hook for the LiDAR elevator-ride detector: a transition that overlaps a ride
/// interval for at least `min_overlap` of the shorter of the two becomes `elevator`,
/// any other becomes `stairs`. Without rides (scans absent) keep the barometric kind.
void apply_elevator_rides(std::vector<Transition>& transitions,
                          const std::vector<TimeInterval>& rides, double min_overlap = 0.5);

}  // namespace munes::baro
