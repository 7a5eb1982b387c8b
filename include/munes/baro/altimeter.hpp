#pragma once
// The Eq. 1 altimeter: altitude above the start position from the mean of
// the last N pressure samples.
#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::baro {

struct AltimeterParams {
  /// N of Eq. 1: samples averaged for mu_P (paper: 100).
  std::size_t window_samples = 100;
  /// The window also spans at most this long [s], so that a 1 Hz phone log is
  /// not averaged over 100 s; 100 samples at the paper's 100 Hz are 1 s.
  /// 0 = no time limit.
  double max_window_s = 1.0;
};

struct AltitudeSample {
  double stamp = 0;       ///< [s]
  double altitude_m = 0;  ///< dz of Eq. 1 above the start position
};

/// Streaming Eq. 1: dz_i = 44330 * (1 - (mu_P / P_ref)^(1/5.255)). P_ref is
/// the mean pressure at the start position, taken over the first window; no
/// altitude is returned until that window is complete.
class Altimeter {
 public:
  explicit Altimeter(const AltimeterParams& params = {});

  /// Feed one validated sample (Pa, increasing stamps).
  std::optional<AltitudeSample> update(const PressureSample& sample);

  /// Use a known reference instead of the start window.
  void set_reference(double reference_pa) { reference_pa_ = reference_pa; }
  std::optional<double> reference_pa() const { return reference_pa_; }
  /// mu_P of the current window; 0 before the first sample.
  double mean_pressure_pa() const;

 private:
  void push(const PressureSample& sample);

  AltimeterParams params_;
  std::deque<PressureSample> window_;
  double window_sum_ = 0;
  std::optional<double> reference_pa_;
};

/// Eq. 1 over a whole recording (the start window gives P_ref).
std::vector<AltitudeSample> altitudes_from_pressure(const std::vector<PressureSample>& samples,
                                                    const AltimeterParams& params = {});

}  // namespace munes::baro
