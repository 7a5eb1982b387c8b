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
    double overlap = 0;
    for (const TimeInterval& r : rides)
      overlap += std::max(0.0, std::min(t.t_end, r.end) - std::max(t.t_start, r.start));
    const double duration = std::max(t.t_end - t.t_start, 1e-9);
    t.kind =
        overlap / duration >= min_overlap ? TransitionKind::kElevator : TransitionKind::kStairs;
  }
}

}  // namespace munes::baro
