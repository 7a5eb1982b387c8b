#include "munes/baro/baro_pipeline.hpp"

#include "munes/core/error.hpp"

namespace munes::baro {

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
  classify_kinds(result.track.transitions, options.scan_cues, options.tracker.kind,
                 options.scan_cue_config);
  return result;
}

}  // namespace munes::baro
