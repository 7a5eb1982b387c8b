#include "munes/baro/transition.hpp"

#include <algorithm>
#include <cmath>

namespace munes::baro {

const char* to_string(TransitionKind kind) {
  return kind == TransitionKind::kElevator ? "elevator" : "stairs";
}

double cruise_speed(const std::vector<AltitudeSample>& vertical_speed, double t_start, double t_end,
                    const KindParams& params) {
  std::vector<double> moving;
  auto v = std::lower_bound(vertical_speed.begin(), vertical_speed.end(), t_start,
                            [](const AltitudeSample& s, double t) { return s.stamp < t; });
  for (; v != vertical_speed.end() && v->stamp <= t_end; ++v)
    if (std::abs(v->altitude_m) > params.moving_speed_mps)
      moving.push_back(std::abs(v->altitude_m));
  if (moving.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(params.cruise_quantile * (moving.size() - 1) + 0.5);
  std::nth_element(moving.begin(), moving.begin() + k, moving.end());
  return moving[k];
}

TransitionKind classify_kind(double cruise_speed_mps, const KindParams& params) {
  return cruise_speed_mps >= params.elevator_min_speed_mps ? TransitionKind::kElevator
                                                           : TransitionKind::kStairs;
}

void apply_elevator_rides(std::vector<Transition>& transitions,
                          const std::vector<TimeInterval>& rides, double min_overlap) {
  if (rides.empty()) return;
  for (Transition& t : transitions) {
    // A floor change can span more than the ride (the walk in, waiting with
    // closed doors): it is a ride when most of a ride lies within it, or it
    // lies mostly within a ride.
    bool ride = false;
    for (const TimeInterval& r : rides) {
      const double overlap = std::max(0.0, std::min(t.t_end, r.end) - std::max(t.t_start, r.start));
      const double shorter = std::max(std::min(t.t_end - t.t_start, r.end - r.start), 1e-9);
      ride |= overlap / shorter >= min_overlap;
    }
    t.kind = ride ? TransitionKind::kElevator : TransitionKind::kStairs;
  }
}

}  // namespace munes::baro
