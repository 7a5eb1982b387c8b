#include "munes/baro/altimeter.hpp"

#include "munes/baro/pressure_altitude.hpp"

namespace munes::baro {

Altimeter::Altimeter(const AltimeterParams& params) : params_(params) {
  if (params_.window_samples == 0) params_.window_samples = 1;
}

double Altimeter::mean_pressure_pa() const {
  return window_.empty() ? 0.0 : window_sum_ / static_cast<double>(window_.size());
}

void Altimeter::push(const PressureSample& sample) {
  window_.push_back(sample);
  window_sum_ += sample.pressure_pa;
  auto too_old = [&](const PressureSample& s) {
    return params_.max_window_s > 0 && s.stamp < sample.stamp - params_.max_window_s - 1e-9;
  };
  while (window_.size() > params_.window_samples || too_old(window_.front())) {
    window_sum_ -= window_.front().pressure_pa;
    window_.pop_front();
  }
}

std::optional<AltitudeSample> Altimeter::update(const PressureSample& sample) {
  if (!reference_pa_ && !window_.empty()) {
    // The start window is complete once this sample would push its first one out.
    const bool full = window_.size() >= params_.window_samples ||
                      (params_.max_window_s > 0 &&
                       window_.front().stamp < sample.stamp - params_.max_window_s - 1e-9);
    if (full) reference_pa_ = mean_pressure_pa();
  }
  push(sample);
  if (!reference_pa_) return std::nullopt;
  return AltitudeSample{sample.stamp, altitude_from_pressure(mean_pressure_pa(), *reference_pa_)};
}

std::vector<AltitudeSample> altitudes_from_pressure(const std::vector<PressureSample>& samples,
                                                    const AltimeterParams& params) {
  std::vector<AltitudeSample> out;
  if (samples.empty()) return out;
  // P_ref: the mean over the start window, so every sample gets an altitude.
  Altimeter start(params);
  for (const PressureSample& s : samples) {
    start.update(s);
    if (start.reference_pa()) break;
  }
  Altimeter altimeter(params);
  altimeter.set_reference(start.reference_pa().value_or(start.mean_pressure_pa()));
  out.reserve(samples.size());
  for (const PressureSample& s : samples) out.push_back(*altimeter.update(s));
  return out;
}

}  // namespace munes::baro
