#pragma once
// Pressure samples are checked before Eq. 1 sees them: a bad sample is
// rejected and counted, never silently used.
#include <cstdint>
#include <string>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::baro {

struct SampleValidationParams {
  double min_pressure_pa = 30000.0;   ///< below: absurd (about 9 km above sea level)
  double max_pressure_pa = 120000.0;  ///< above: absurd (deepest mines are below 110 kPa)
  /// A sample is a spike when it departs from every neighbour by more than
  /// spike_floor_pa + spike_rate_pa_per_s * dt: faster than any lift moves
  /// (72 Pa/s is about 6 m/s). Catches stale first samples and 50 hPa jumps.
  double spike_floor_pa = 30.0;
  double spike_rate_pa_per_s = 72.0;
  /// A run of one exact reading lasting at least this long can be a stuck sensor [s].
  double stuck_min_s = 5.0;
  /// Such a run is stuck when chance gives it with less than this probability. A live
  /// barometer's reading changes: its noise and the air's wander move it by a few Pa
  /// over seconds. When a share q of all neighbouring pairs of a stream read exactly
  /// the same (white noise of 2.5 Pa at 1 Pa resolution: about 1 in 9), a run of n
  /// equal pairs happens by chance with probability q^n. The run's first sample is
  /// kept; a stream that never changes at all gives nothing to compare with.
  double stuck_chance = 1e-9;
  /// A stamp that goes back by more than this, while the samples after it
  /// follow it at the stream's own pace and never return to the old
  /// timeline, is the sensor's clock set back, not samples from the past:
  /// the stream from there is moved forward to follow on [s]. (A step
  /// forward leaves a gap that a stream alone cannot tell from a dropout.)
  double clock_step_min_s = 1.0;
};

/// What happened to the samples of one recording.
struct SampleReport {
  std::uint64_t read = 0;  ///< samples offered, missing ones included
  std::uint64_t accepted = 0;
  std::uint64_t missing = 0;       ///< empty field or the -1 "missing" marker
  std::uint64_t not_finite = 0;    ///< NaN or infinite
  std::uint64_t non_positive = 0;  ///< zero or negative pressure
  std::uint64_t out_of_range = 0;  ///< outside [min_pressure_pa, max_pressure_pa]
  std::uint64_t spikes = 0;
  std::uint64_t time_not_increasing = 0;  ///< stamp not after the previous accepted one
  /// Stamp ahead of the samples after it (a corrupt stamp): that sample
  /// alone is dropped, not every later one.
  std::uint64_t time_outliers = 0;
  /// Repeating a stuck sensor's reading (stuck_min_s).
  std::uint64_t stuck = 0;
  /// Steps back of the sensor's clock, undone (clock_step_min_s); not rejections.
  std::uint64_t clock_jumps = 0;
  /// One line per stuck run and per clock step, with its time and size.
  std::vector<std::string> events;
  std::uint64_t rejected() const {
    return missing + not_finite + non_positive + out_of_range + spikes + time_not_increasing +
           time_outliers + stuck;
  }
  /// One line such as "93 read, 92 accepted, 1 spike".
  std::string summary() const;
  /// The warnings a command prints on stderr: "pressure samples: " and the
  /// summary when a sample was dropped or a clock step undone, then the events.
  std::vector<std::string> warnings() const;
};

/// Returns the samples that pass, in order; adds the counts to `report`
/// (`read` and `missing` are left to the reader that knows about missing
/// fields, every other count is added here).
std::vector<PressureSample> validate_pressure(const std::vector<PressureSample>& samples,
                                              const SampleValidationParams& params,
                                              SampleReport& report);

}  // namespace munes::baro
