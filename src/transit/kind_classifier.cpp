#include "munes/transit/kind_classifier.hpp"

#include <algorithm>
#include <cmath>

namespace munes::transit {
namespace {

double ramp(double x, double boundary, double full) {
  return std::clamp((x - boundary) / full, -1.0, 1.0);
}

// The share of the judged scans in [t0, t1] for which `holds` is true.
template <typename Judged, typename Holds>
std::pair<double, int> share(const std::vector<ScanCue>& scans, double t0, double t1, Judged judged,
                             Holds holds) {
  int n = 0, yes = 0;
  auto it = std::lower_bound(scans.begin(), scans.end(), t0,
                             [](const ScanCue& c, double t) { return c.stamp < t; });
  for (; it != scans.end() && it->stamp <= t1; ++it) {
    if (!judged(*it)) continue;
    ++n;
    yes += holds(*it) ? 1 : 0;
  }
  return {n > 0 ? double(yes) / n : 0.0, n};
}

}  // namespace

const char* to_string(TransitionKind kind) {
  return kind == TransitionKind::kElevator ? "elevator" : "stairs";
}

KindCue vertical_speed_cue(double cruise_speed_mps, const KindCueParams& p) {
  return {"vertical_speed_mps", cruise_speed_mps,
          ramp(cruise_speed_mps, p.elevator_min_speed_mps, p.speed_full_vote_mps),
          p.weight_vertical_speed};
}

std::vector<KindCue> scan_cues_over(const std::vector<ScanCue>& scans, double t0, double t1,
                                    const ScanCueConfig& sc, const KindCueParams& p) {
  std::vector<KindCue> out;
  auto add = [&](const char* name, std::pair<double, int> s, double weight) {
    if (s.second > 0) out.push_back({name, s.first, ramp(s.first, 0.5, p.share_full_vote), weight});
  };
  add("close_returns_share",
      share(
          scans, t0, t1, [](const ScanCue& c) { return std::isfinite(c.msd_m2); },
          [&](const ScanCue& c) { return c.msd_m2 < sc.enclosure.enter_threshold_m2; }),
      p.weight_close_returns);
  add("small_enclosure_share",
      share(
          scans, t0, t1, [](const ScanCue& c) { return std::isfinite(c.extent_m); },
          [&](const ScanCue& c) { return c.extent_m < p.car_max_extent_m; }),
      p.weight_small_enclosure);
  add("still_scene_share",
      share(
          scans, t0, t1, [](const ScanCue& c) { return std::isfinite(c.change_m); },
          [&](const ScanCue& c) { return c.change_m < p.still_scene_change_m; }),
      p.weight_still_scene);
  return out;
}

KindDecision decide_kind(std::vector<KindCue> cues) {
  KindDecision d;
  double sum = 0, weights = 0;
  for (const KindCue& c : cues) sum += c.weight * c.vote, weights += c.weight;
  const double mean = weights > 0 ? sum / weights : 0.0;
  d.kind = mean > 0 ? TransitionKind::kElevator : TransitionKind::kStairs;
  d.confidence = std::abs(mean);
  for (const KindCue& c : cues)
    if (c.vote != 0 && (c.vote > 0) != (d.kind == TransitionKind::kElevator))
      d.against.push_back(c.name);
  d.cues = std::move(cues);
  return d;
}

}  // namespace munes::transit
