#pragma once
// Synthetic barometer recordings for the baro tests: a true altitude profile
// built from holds, stairs and elevator rides, turned into pressure by the
// inverse of Eq. 1, with white noise, weather drift, a pressurised stairwell
// and door transients on top.
#include <cmath>
#include <random>
#include <vector>

#include "munes/baro/pressure_altitude.hpp"
#include "munes/core/types.hpp"

namespace munes::test {

struct SyntheticEffects {
  double rate_hz = 100.0;
  double sea_pressure_pa = 101325.0;
  double noise_pa = 2.5;                   // white, per sample
  double drift_pa_per_s = 100.0 / 3600.0;  // 1 hPa per hour
  double stairwell_offset_pa = 20.0;       // stairwell kept above the floors
  double door_transient_pa = 12.0;         // pressure bump when a door opens
  double door_decay_s = 1.5;
  // Phone barometers filter: no white noise to speak of, but a wander of a
  // few Pa over seconds (AR(1) with this sigma and correlation time).
  double wander_pa = 0.0;
  double wander_tau_s = 3.0;
  unsigned seed = 7;
};

class SyntheticRecording {
 public:
  explicit SyntheticRecording(SyntheticEffects fx = {}) : fx_(fx) {}

  /// Stay at the current altitude (the robot may drive around on the floor).
  SyntheticRecording& hold(double seconds) {
    const double z = z_;
    add(seconds, [z](double) { return z; });
    return *this;
  }

  /// Stairs: a door into the stairwell, 2 s to the first step, a climb of dz at a
  /// constant rate with footstep wobble, 2 s to the door out.
  SyntheticRecording& stairs(double dz, double seconds) {
    door();
    stairwell_.push_back({t_, t_ + seconds + 4.0});
    hold(2.0);
    const double z0 = z_;
    add(seconds,
        [=](double u) { return z0 + dz * u / seconds + 0.04 * std::sin(2 * M_PI * 1.6 * u); });
    z_ = z0 + dz;
    hold(2.0);
    door();
    return *this;
  }

  /// Elevator: doors close, a trapezoid ride (speed v, acceleration a), doors open.
  SyntheticRecording& elevator(double dz, double v = 1.0, double a = 1.0) {
    door();
    hold(4.0);
    const double d = std::abs(dz), sign = dz < 0 ? -1.0 : 1.0;
    const double t_acc = std::min(v / a, std::sqrt(d / a));
    const double v_top = a * t_acc;
    const double t_cruise = (d - a * t_acc * t_acc) / v_top;
    const double total = 2 * t_acc + t_cruise;
    const double z0 = z_;
    add(total, [=](double u) {
      double s;
      if (u < t_acc)
        s = 0.5 * a * u * u;
      else if (u < t_acc + t_cruise)
        s = 0.5 * a * t_acc * t_acc + v_top * (u - t_acc);
      else {
        const double r = total - u;
        s = d - 0.5 * a * r * r;
      }
      return z0 + sign * s;
    });
    z_ = z0 + dz;
    door();
    hold(4.0);
    return *this;
  }

  /// A door opens and closes nearby (a transient only, no movement).
  SyntheticRecording& door_event() {
    door();
    return *this;
  }

  double duration() const { return t_; }

  std::vector<PressureSample> pressure() const {
    std::mt19937 rng(fx_.seed);
    std::normal_distribution<double> noise(0.0, fx_.noise_pa);
    std::mt19937 wander_rng(fx_.seed + 1);  // its own stream: white noise as without it
    std::normal_distribution<double> unit(0.0, 1.0);
    const double keep = std::exp(-1.0 / (fx_.rate_hz * fx_.wander_tau_s));
    double wander = fx_.wander_pa * unit(wander_rng);
    std::vector<PressureSample> out;
    out.reserve(z_true_.size());
    for (std::size_t i = 0; i < z_true_.size(); ++i) {
      const double t = i / fx_.rate_hz;
      double p = baro::pressure_from_altitude(z_true_[i], fx_.sea_pressure_pa);
      wander = keep * wander + fx_.wander_pa * std::sqrt(1 - keep * keep) * unit(wander_rng);
      p += fx_.drift_pa_per_s * t + noise(rng) + wander;
      for (const auto& s : stairwell_)
        if (t >= s.first && t < s.second) p += fx_.stairwell_offset_pa;
      for (double d : doors_)
        if (t >= d) p += fx_.door_transient_pa * std::exp(-(t - d) / fx_.door_decay_s);
      out.push_back({t, p, fx_.noise_pa * fx_.noise_pa});
    }
    return out;
  }

 private:
  template <typename Profile>
  void add(double seconds, Profile z_of_u) {
    const auto n = static_cast<std::size_t>(std::lround(seconds * fx_.rate_hz));
    for (std::size_t k = 0; k < n; ++k) z_true_.push_back(z_of_u(k / fx_.rate_hz));
    t_ += n / fx_.rate_hz;
  }
  void door() { doors_.push_back(t_); }

  SyntheticEffects fx_;
  double t_ = 0, z_ = 0;
  std::vector<double> z_true_;
  std::vector<std::pair<double, double>> stairwell_;
  std::vector<double> doors_;
};

}  // namespace munes::test
