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
  add(time_outliers, "with a stamp ahead of the samples after it");
  return s;
}

namespace {

bool jumps(const PressureSample& a, const PressureSample& b, const SampleValidationParams& p) {
  const double allowed = p.spike_floor_pa + p.spike_rate_pa_per_s * std::abs(b.stamp - a.stamp);
  return std::abs(b.pressure_pa - a.pressure_pa) > allowed;
}

// Walks the samples whose pressure and time are each plausible on their own,
// counting the others.
class PlausibleSamples {
 public:
  PlausibleSamples(const std::vector<PressureSample>& samples, const SampleValidationParams& params,
                   SampleReport& report)
      : samples_(samples), params_(params), report_(report) {}

  const PressureSample* next() {
    while (i_ < samples_.size()) {
      const PressureSample& s = samples_[i_++];
      if (!std::isfinite(s.pressure_pa) || !std::isfinite(s.stamp)) {
        ++report_.not_finite;
      } else if (s.pressure_pa <= 0.0) {
        ++report_.non_positive;
      } else if (!in_range(s)) {
        ++report_.out_of_range;
      } else if (last_ && s.stamp <= last_->stamp) {
        ++report_.time_not_increasing;
      } else if (ahead_of_next(s)) {
        ++report_.time_outliers;
      } else {
        last_ = &s;
        return &s;
      }
    }
    return nullptr;
  }

 private:
  bool in_range(const PressureSample& s) const {
    return s.pressure_pa >= params_.min_pressure_pa && s.pressure_pa <= params_.max_pressure_pa;
  }
  // A stamp is corrupt, not the clock jumping, when the next plausible
  // sample falls between the last accepted one and it: the stream goes on
  // from where it was.
  bool ahead_of_next(const PressureSample& s) const {
    for (std::size_t j = i_; j < samples_.size(); ++j) {
      const PressureSample& n = samples_[j];
      if (!std::isfinite(n.pressure_pa) || !std::isfinite(n.stamp) || !in_range(n)) continue;
      return n.stamp < s.stamp && (!last_ || n.stamp > last_->stamp);
    }
    return false;
  }

  const std::vector<PressureSample>& samples_;
  const SampleValidationParams& params_;
  SampleReport& report_;
  std::size_t i_ = 0;
  const PressureSample* last_ = nullptr;
};

}  // namespace

std::vector<PressureSample> validate_pressure(const std::vector<PressureSample>& samples,
                                              const SampleValidationParams& params,
                                              SampleReport& report) {
  std::vector<PressureSample> kept;
  kept.reserve(samples.size());
  PlausibleSamples plausible(samples, params, report);
  const PressureSample* prev = nullptr;
  const PressureSample* cur = plausible.next();
  const PressureSample* next = cur ? plausible.next() : nullptr;
  const bool alone = cur && !next;  // a single sample has nothing to be a spike against
  while (cur) {
    const bool off_prev = !prev || jumps(*prev, *cur, params);
    const bool off_next = !next || jumps(*cur, *next, params);
    // With two neighbours, they must agree with each other: otherwise the odd
    // one out may be a neighbour, or the signal really moved.
    const bool neighbours_agree = !(prev && next) || !jumps(*prev, *next, params);
    if (!alone && off_prev && off_next && neighbours_agree)
      ++report.spikes;
    else
      kept.push_back(*cur);
    prev = cur;
    cur = next;
    next = cur ? plausible.next() : nullptr;
  }
  report.accepted += kept.size();
  return kept;
}

}  // namespace munes::baro
