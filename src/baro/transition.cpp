#include "munes/baro/transition.hpp"

#include <algorithm>
#include <cmath>

namespace munes::baro {

std::pair<double, double> change_core(const std::vector<AltitudeSample>& altitudes, double t_start,
                                      double t_end, double fraction) {
  auto first = std::lower_bound(altitudes.begin(), altitudes.end(), t_start,
                                [](const AltitudeSample& s, double t) { return s.stamp < t; });
  auto last = std::upper_bound(first, altitudes.end(), t_end,
                               [](double t, const AltitudeSample& s) { return t < s.stamp; });
  if (last - first < 2) return {t_start, t_end};
  const double z0 = first->altitude_m, dz = (last - 1)->altitude_m - z0;
  const double sign = dz < 0 ? -1.0 : 1.0;
  double a = t_start, b = t_end;
  bool found = false;
  for (auto it = first; it != last; ++it) {
    const double covered = sign * (it->altitude_m - z0);
    if (!found && covered >= fraction * std::abs(dz)) a = it->stamp, found = true;
    if (covered <= (1 - fraction) * std::abs(dz)) b = it->stamp;
  }
  return a < b ? std::pair{a, b} : std::pair{t_start, t_end};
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

void classify_kinds(std::vector<Transition>& transitions,
                    const std::vector<transit::ScanCue>& scans, const KindParams& params,
                    const transit::ScanCueConfig& scan_config) {
  for (Transition& t : transitions) {
    std::vector<transit::KindCue> cues{
        transit::vertical_speed_cue(t.cruise_speed_mps, params.cues)};
    for (transit::KindCue& c :
         transit::scan_cues_over(scans, t.t_motion_start, t.t_motion_end, scan_config, params.cues))
      cues.push_back(std::move(c));
    transit::KindDecision d = transit::decide_kind(std::move(cues));
    t.kind = d.kind;
    t.kind_confidence = d.confidence;
    t.kind_cues = std::move(d.cues);
    t.kind_cues_against = std::move(d.against);
  }
}

}  // namespace munes::baro
