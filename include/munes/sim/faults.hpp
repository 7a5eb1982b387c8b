#pragma once
// Sensor faults a simulated recording can carry (`munes simulate --fault`):
// a barometer that drops out, sticks, sits in a weather front or has its
// clock stepped; a LiDAR that misses scans, sees only a sector or has its
// clock stepped. Times are seconds from the start of the run.
//
//   baro-none                 no pressure messages at all
//   baro-dropout:T0:T1        no pressure samples in [T0, T1)
//   baro-stuck:T0:T1          the reading at T0 repeated until T1
//   baro-front:R              a pressure ramp of R hPa/h added (signed: + rising)
//   baro-clock-jump:T:S       pressure header stamps from T on shifted by S seconds
//   scan-gap:T0:T1            no scans starting in [T0, T1)
//   lidar-fov:D               returns only within D degrees centred ahead (+x)
//   scan-clock-jump:T:S       scan header stamps from T on shifted by S seconds
#include <string>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::sim {

struct TimeSpan {
  double t0 = 0, t1 = 0;  ///< [s] from the start
  bool contains(double t) const { return t >= t0 && t < t1; }
};

/// A step of a sensor's clock: stamps from at_s on are off by step_s.
struct ClockJump {
  double at_s = 0;
  double step_s = 0;
};

struct SensorFaults {
  bool baro_none = false;
  std::vector<TimeSpan> baro_dropouts;
  std::vector<TimeSpan> baro_stuck;
  double baro_front_hpa_per_hour = 0;
  std::vector<ClockJump> baro_clock_jumps;
  std::vector<TimeSpan> scan_gaps;
  double lidar_fov_deg = 360;
  std::vector<ClockJump> scan_clock_jumps;
  std::vector<std::string> specs;  ///< each fault as given, for the record
  bool any() const { return !specs.empty(); }
};

/// Adds one fault in the syntax above; InputError naming the spec when it
/// is malformed or out of range.
void add_fault(SensorFaults& faults, const std::string& spec);
SensorFaults parse_faults(const std::vector<std::string>& specs);

/// Sum of the jumps at or before t [s].
double clock_offset(const std::vector<ClockJump>& jumps, double t);

/// True when the scan starting at t is lost.
bool scan_lost(const SensorFaults& faults, double t);

/// The barometer's samples (true stamps relative to the start, in order) as
/// the faulty sensor gives them: none, dropouts removed, stuck spans holding
/// one value. Clock jumps are for the caller to apply to the stamps (the
/// order of arrival stays the true one).
std::vector<PressureSample> apply_barometer_faults(const SensorFaults& faults,
                                                   std::vector<PressureSample> samples);

}  // namespace munes::sim
