#include "munes/baro/transition.hpp"

#include <algorithm>
#include <cmath>

namespace munes::baro {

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
