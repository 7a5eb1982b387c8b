#include "munes/baro/sample_validation.hpp"

#include <cmath>
#include <cstdio>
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
  add(stuck, "stuck (one reading repeated)");
  add(clock_jumps, "clock steps back undone");
  return s;
}

std::vector<std::string> SampleReport::warnings() const {
  std::vector<std::string> out;
  if (rejected() > 0 || clock_jumps > 0) out.push_back("pressure samples: " + summary());
  out.insert(out.end(), events.begin(), events.end());
  return out;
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

std::string seconds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

bool usable_stamp(const PressureSample& s) { return std::isfinite(s.stamp); }

// Undoes steps back of the sensor's clock (SampleValidationParams::clock_step_min_s).
std::vector<PressureSample> undo_clock_steps(const std::vector<PressureSample>& samples,
                                             const SampleValidationParams& p,
                                             SampleReport& report) {
  std::vector<PressureSample> out = samples;
  std::vector<std::size_t> idx;  // samples with a finite stamp
  for (std::size_t i = 0; i < out.size(); ++i)
    if (usable_stamp(out[i])) idx.push_back(i);
  constexpr std::size_t kFollowers = 5;  // samples that must follow on from the step
  double offset = 0;
  for (std::size_t k = 2; k < idx.size(); ++k) {
    const double before = out[idx[k - 1]].stamp;  // already moved
    const double raw = samples[idx[k]].stamp;
    const double step = raw + offset - before;
    out[idx[k]].stamp = raw + offset;
    // Back from the one before too: not the stream's return from a stamp ahead.
    if (step >= -p.clock_step_min_s || raw + offset >= out[idx[k - 2]].stamp) continue;
    // The samples after it follow it at a sensor's pace...
    bool follows = k + kFollowers < idx.size();
    for (std::size_t j = k + 1; follows && j <= k + kFollowers; ++j) {
      const double d = samples[idx[j]].stamp - samples[idx[j - 1]].stamp;
      follows = d > 0 && d < p.clock_step_min_s;
    }
    // ...and never jump forward again by about as much (a burst of late samples).
    for (std::size_t j = k + 1; follows && j < idx.size(); ++j) {
      const double d = samples[idx[j]].stamp - samples[idx[j - 1]].stamp;
      if (std::abs(d + step) < 0.2 * std::abs(step)) follows = false;
    }
    if (!follows) continue;
    const double pace = std::max(0.0, before - out[idx[k - 2]].stamp);
    const double shift = before + pace - (raw + offset);
    offset += shift;
    out[idx[k]].stamp = raw + offset;
    ++report.clock_jumps;
    report.events.push_back("the barometer's clock stepped back " + seconds(shift) +
                            " s after its stamp " + seconds(before) +
                            ": its later stamps were moved forward to follow on");
  }
  return out;
}

// Rejects the repeats of a stuck sensor (SampleValidationParams::stuck_min_s).
std::vector<PressureSample> drop_stuck(std::vector<PressureSample> kept,
                                       const SampleValidationParams& p, SampleReport& report) {
  if (kept.size() < 3) return kept;
  std::size_t equal = 0;
  for (std::size_t i = 1; i < kept.size(); ++i)
    equal += kept[i].pressure_pa == kept[i - 1].pressure_pa;
  const double q = static_cast<double>(equal) / (kept.size() - 1);
  if (q >= 1) return kept;  // never changes: nothing to tell a stuck run from
  // Fewest equal pairs in a row whose chance is below stuck_chance.
  const double min_pairs = q > 0 ? std::log(p.stuck_chance) / std::log(q) : 1.0;
  std::vector<PressureSample> out;
  out.reserve(kept.size());
  for (std::size_t i = 0; i < kept.size();) {
    std::size_t j = i;
    while (j + 1 < kept.size() && kept[j + 1].pressure_pa == kept[i].pressure_pa) ++j;
    const double pairs = static_cast<double>(j - i);
    const double span = kept[j].stamp - kept[i].stamp;
    out.push_back(kept[i]);
    if (pairs >= min_pairs && span >= p.stuck_min_s) {
      report.stuck += j - i;
      report.events.push_back("the barometer read " + seconds(kept[i].pressure_pa) +
                              " Pa exactly for " + seconds(span) + " s from " +
                              seconds(kept[i].stamp) + " s: stuck, " + std::to_string(j - i) +
                              " samples rejected");
    } else {
      out.insert(out.end(), kept.begin() + i + 1, kept.begin() + j + 1);
    }
    i = j + 1;
  }
  return out;
}

}  // namespace

std::vector<PressureSample> validate_pressure(const std::vector<PressureSample>& samples,
                                              const SampleValidationParams& params,
                                              SampleReport& report) {
  std::vector<PressureSample> kept;
  kept.reserve(samples.size());
  const std::vector<PressureSample> stepped = undo_clock_steps(samples, params, report);
  PlausibleSamples plausible(stepped, params, report);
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
  kept = drop_stuck(std::move(kept), params, report);
  report.accepted += kept.size();
  return kept;
}

}  // namespace munes::baro
