#include "munes/baro/sample_validation.hpp"

#include <cmath>
#include <string>

namespace munes::baro {

std::string SampleReport::summary() const {
  std::string s = std::to_string(read) + " read, " + std::to_string(accepted) + " accepted";
  auto add = [&s](std::uint64_t n, const char* what) {
    if (n > 0) s += ", " + std::to_string(n) + " " + what;
  };
  add(missing, "missing");
  add(not_finite, "not finite");
  add(non_positive, "zero or negative");
  add(out_of_range, "out of range");
  add(spikes, "spikes");
  add(time_not_increasing, "with non-increasing time");
  return s;
}

namespace {

// Pressure and time are each plausible on their own.
std::vector<PressureSample> plausible_values(const std::vector<PressureSample>& samples,
                                             const SampleValidationParams& params,
                                             SampleReport& report) {
  std::vector<PressureSample> kept;
  kept.reserve(samples.size());
  for (const PressureSample& s : samples) {
    if (!std::isfinite(s.pressure_pa) || !std::isfinite(s.stamp)) {
      ++report.not_finite;
    } else if (s.pressure_pa <= 0.0) {
      ++report.non_positive;
    } else if (s.pressure_pa < params.min_pressure_pa || s.pressure_pa > params.max_pressure_pa) {
      ++report.out_of_range;
    } else if (!kept.empty() && s.stamp <= kept.back().stamp) {
      ++report.time_not_increasing;
    } else {
      kept.push_back(s);
    }
  }
  return kept;
}

bool jumps(const PressureSample& a, const PressureSample& b, const SampleValidationParams& p) {
  const double allowed = p.spike_floor_pa + p.spike_rate_pa_per_s * std::abs(b.stamp - a.stamp);
  return std::abs(b.pressure_pa - a.pressure_pa) > allowed;
}

}  // namespace

std::vector<PressureSample> validate_pressure(const std::vector<PressureSample>& samples,
                                              const SampleValidationParams& params,
                                              SampleReport& report) {
  const std::vector<PressureSample> values = plausible_values(samples, params, report);
  std::vector<PressureSample> kept;
  kept.reserve(values.size());
  const std::size_t n = values.size();
  for (std::size_t i = 0; i < n; ++i) {
    bool spike = false;
    if (n >= 2) {
      const bool has_prev = i > 0, has_next = i + 1 < n;
      const bool off_prev = !has_prev || jumps(values[i - 1], values[i], params);
      const bool off_next = !has_next || jumps(values[i], values[i + 1], params);
      // With two neighbours, they must agree with each other: otherwise the
      // odd one out may be a neighbour, or the signal really moved.
      const bool neighbours_agree =
          !(has_prev && has_next) || !jumps(values[i - 1], values[i + 1], params);
      spike = off_prev && off_next && neighbours_agree;
    }
    if (spike)
      ++report.spikes;
    else
      kept.push_back(values[i]);
  }
  report.accepted += kept.size();
  return kept;
}

}  // namespace munes::baro
