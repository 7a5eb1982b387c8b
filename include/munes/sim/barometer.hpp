#pragma once
// Barometer model: pressure from true altitude by inverting Eq. 1 around a
// reference pressure, plus the mess of real buildings and real sensors.
#include <cstdint>
#include <functional>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::sim {

struct BarometerConfig {
  double rate_hz = 50.0;
  double reference_pa = 101325.0;    ///< pressure at z = 0 at the start of the run
  double white_sigma_pa = 2.5;       ///< per-sample white noise (BMP180-like)
  double correlated_sigma_pa = 0.8;  ///< slow, filtered noise (phone-like), AR(1)
  double correlated_tau_s = 3.0;
  double quantization_pa = 1.0;             ///< output resolution; 0 = none
  bool clean = false;                       ///< no drift, zone offsets or transients
  double drift_pa_per_hour = 100.0;         ///< magnitude of the weather trend (1 hPa/h)
  double stairwell_overpressure_pa = 20.0;  ///< smoke-control pressurisation
  double shaft_stack_pa_per_m = 1.0;        ///< stack effect in elevator shafts
  double door_transient_pa = 8.0;           ///< amplitude of door pulses
  double door_transient_tau_s = 1.5;
  double zone_time_constant_s = 1.0;  ///< how fast offsets settle
  /// A weather front: a pressure ramp of this rate on top of the trend, with
  /// its sign (+ rising), also when `clean` (a fault, sim/faults.hpp).
  double front_pa_per_hour = 0.0;
};

/// Where the sensor is, for zone effects: 0 outside, 1 stairwell, 2 car.
enum class PressureZone { Open = 0, Stairwell = 1, Elevator = 2 };

struct BarometerInput {
  std::function<double(double)> altitude_at;  ///< true sensor altitude [m] at time t
  std::function<PressureZone(double)> zone_at;
  std::vector<double> door_events;  ///< times of door openings/closings the sensor feels
  double shaft_neutral_z = 0;       ///< neutral plane of the stack effect [m]
};

/// Samples from t0 to t1 at rate_hz.
std::vector<PressureSample> simulate_barometer(const BarometerConfig& config,
                                               const BarometerInput& input, double t0, double t1,
                                               std::uint64_t seed);

}  // namespace munes::sim
