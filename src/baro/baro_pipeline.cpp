#include "munes/baro/baro_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "munes/core/error.hpp"
#include "munes/core/statistics.hpp"

namespace munes::baro {
namespace {

// A floor change the barometer did not see happen: the altitude cannot move a
// storey without passing in between, so when the samples stop and resume
// most of the change apart, the change happened while the sensor was
// silent. Its start is moved back to the last sample before the gap, so that
// its kind is told from what the LiDAR saw then (a car, stairs), not from
// the few seconds after. Gaps: intervals over 1 s or five times the median
// spacing, within settle_s before the change's start or inside it.
void start_changes_at_their_gaps(FloorTrack& track, const std::vector<AltitudeSample>& a,
                                 const FloorTrackerParams& params, SampleReport& report) {
  if (a.size() < 3) return;
  std::vector<double> dt;
  for (std::size_t i = 1; i < a.size(); ++i) dt.push_back(a[i].stamp - a[i - 1].stamp);
  const double limit = std::max(1.0, 5 * median(dt));
  for (Transition& t : track.transitions) {
    for (std::size_t i = 1; i < a.size(); ++i) {
      const double gap = a[i].stamp - a[i - 1].stamp;
      if (gap <= limit || a[i].stamp < t.t_start - params.settle_s || a[i - 1].stamp >= t.t_end)
        continue;
      if (std::abs(a[i].altitude_m - a[i - 1].altitude_m) < 0.5 * std::abs(t.dz_m)) continue;
      // Seen starting before the gap opened: the change's start is the last
      // still sample, so a change starting at the gap starts one sample before.
      if (i >= 2 && a[i - 2].stamp > t.t_start) continue;
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "the floor change %d -> %d happened in a %.1f s gap of the pressure samples "
                    "(from %.2f s): it is taken to start there",
                    t.from_floor, t.to_floor, gap, a[i - 1].stamp);
      report.events.push_back(buf);
      t.t_start = a[i - 1].stamp;
      t.t_motion_start = std::min(t.t_motion_start, a[i - 1].stamp);
      break;
    }
  }
}

}  // namespace

BaroResult process_pressure(const std::vector<PressureSample>& samples, const BaroOptions& options,
                            const SampleReport& report_in) {
  BaroResult result;
  result.samples = report_in;
  if (result.samples.read == 0) result.samples.read = samples.size();
  const std::vector<PressureSample> valid =
      validate_pressure(samples, options.validation, result.samples);
  if (valid.size() < 2)
    throw InputError("fewer than two usable pressure samples (" + result.samples.summary() + ")");
  result.altitudes = altitudes_from_pressure(valid, options.altimeter);
  const auto tracker = make_floor_tracker(options.method, options.tracker, options.known_floors,
                                          options.start_floor);
  result.track = tracker->track(result.altitudes);
  start_changes_at_their_gaps(result.track, result.altitudes, options.tracker, result.samples);
  classify_kinds(result.track.transitions, options.scan_cues, options.tracker.kind,
                 options.scan_cue_config);
  return result;
}

}  // namespace munes::baro
