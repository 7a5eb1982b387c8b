#pragma once
// Validation -> Eq. 1 altimeter -> floor tracker, in one call.
#include <vector>

#include "munes/baro/altimeter.hpp"
#include "munes/baro/floor_tracker.hpp"
#include "munes/baro/sample_validation.hpp"

namespace munes::baro {

struct BaroOptions {
  SampleValidationParams validation;
  AltimeterParams altimeter;
  FloorTrackerParams tracker;
  FloorMethod method =
      FloorMethod::kPlateau;  ///< floor tracker: plateau, or threshold (the paper's rule)
  FloorTable known_floors;    ///< empty: floors are found as they come
  int start_floor = 0;        ///< label of the floor the recording starts on
  /// Per-scan LiDAR cues (transit::ScanCueTracker); empty: the barometer alone tells the kind.
  std::vector<transit::ScanCue> scan_cues;
  transit::ScanCueConfig scan_cue_config;
};

struct BaroResult {
  SampleReport samples;
  std::vector<AltitudeSample> altitudes;
  FloorTrack track;
};

/// `report_in` carries the reader's counts (read, missing); the rest is added.
/// Throws InputError when fewer than two samples are left to work with.
BaroResult process_pressure(const std::vector<PressureSample>& samples, const BaroOptions& options,
                            const SampleReport& report_in = {});

}  // namespace munes::baro
