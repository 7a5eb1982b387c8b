#include "munes/sim/barometer.hpp"

#include <cmath>
#include <random>

#include "munes/baro/pressure_altitude.hpp"

namespace munes::sim {

std::vector<PressureSample> simulate_barometer(const BarometerConfig& c, const BarometerInput& in,
                                               double t0, double t1, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0xBA20BA20ull);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  // Weather: a random trend of about drift_pa_per_hour plus a slow wander.
  const double trend = (0.5 + uni(rng)) * c.drift_pa_per_hour / 3600.0 * (uni(rng) < 0.5 ? -1 : 1);
  // Wander: a few Pa over tens of minutes (its slope stays under the trend's).
  const double wander_amp = 0.05 * c.drift_pa_per_hour;
  const double wander_period = 1200.0 + 1200.0 * uni(rng);
  const double wander_phase = 2 * M_PI * uni(rng);
  const double stair_offset = c.stairwell_overpressure_pa * (0.5 + uni(rng));
  const double stack = c.shaft_stack_pa_per_m * (0.5 + uni(rng)) * (uni(rng) < 0.5 ? -1 : 1);
  std::vector<double> door_amp;
  for (size_t i = 0; i < in.door_events.size(); ++i)
    door_amp.push_back(c.door_transient_pa * gauss(rng));

  const double dt = 1.0 / c.rate_hz;
  const double ar = std::exp(-dt / c.correlated_tau_s);
  double correlated = c.correlated_sigma_pa * gauss(rng);
  double zone_offset = 0;
  std::vector<PressureSample> out;
  out.reserve(static_cast<size_t>((t1 - t0) * c.rate_hz) + 2);
  for (long k = 0;; ++k) {
    const double t = t0 + k * dt;
    if (t > t1 + 1e-9) break;
    const double z = in.altitude_at(t);
    double p =
        baro::pressure_from_altitude(z, c.reference_pa) + c.front_pa_per_hour / 3600.0 * (t - t0);
    if (!c.clean) {
      const double rel = t - t0;
      p += trend * rel + wander_amp * (std::sin(2 * M_PI * rel / wander_period + wander_phase) -
                                       std::sin(wander_phase));
      double target = 0;
      switch (in.zone_at ? in.zone_at(t) : PressureZone::Open) {
        case PressureZone::Stairwell:
          target = stair_offset;
          break;
        case PressureZone::Elevator:
          target = stack * (z - in.shaft_neutral_z);
          break;
        case PressureZone::Open:
          break;
      }
      const double a = std::exp(-dt / c.zone_time_constant_s);
      zone_offset = a * zone_offset + (1 - a) * target;
      p += zone_offset;
      for (size_t i = 0; i < in.door_events.size(); ++i) {
        const double since = t - in.door_events[i];
        if (since >= 0 && since < 8 * c.door_transient_tau_s)
          p += door_amp[i] * std::exp(-since / c.door_transient_tau_s);
      }
    }
    correlated = ar * correlated + std::sqrt(1 - ar * ar) * c.correlated_sigma_pa * gauss(rng);
    p += correlated + c.white_sigma_pa * gauss(rng);
    if (c.quantization_pa > 0) p = std::round(p / c.quantization_pa) * c.quantization_pa;
    const double sigma2 =
        c.white_sigma_pa * c.white_sigma_pa + c.correlated_sigma_pa * c.correlated_sigma_pa;
    out.push_back({t, p, sigma2});
  }
  return out;
}

}  // namespace munes::sim
