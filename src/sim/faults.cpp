#include "munes/sim/faults.hpp"

#include <cmath>
#include <cstdlib>

#include "munes/core/error.hpp"

namespace munes::sim {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t colon = s.find(':', start);
    parts.push_back(s.substr(start, colon == std::string::npos ? colon : colon - start));
    if (colon == std::string::npos) return parts;
    start = colon + 1;
  }
}

double number(const std::string& text, const std::string& spec, const char* usage) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw InputError("--fault '" + spec + "': '" + text + "' is not a number (" + usage + ")");
  return v;
}

}  // namespace

void add_fault(SensorFaults& f, const std::string& spec) {
  const std::vector<std::string> p = split(spec);
  const std::string& kind = p[0];
  auto expect = [&](std::size_t values, const char* usage) {
    if (p.size() != values + 1) throw InputError("--fault '" + spec + "': expected " + usage);
  };
  auto span = [&](const char* usage) {
    expect(2, usage);
    const TimeSpan s{number(p[1], spec, usage), number(p[2], spec, usage)};
    if (!(s.t0 >= 0 && s.t1 > s.t0))
      throw InputError("--fault '" + spec + "': the span must have 0 <= T0 < T1 (" + usage + ")");
    return s;
  };
  auto jump = [&](const char* usage) {
    expect(2, usage);
    const ClockJump j{number(p[1], spec, usage), number(p[2], spec, usage)};
    if (!(j.at_s >= 0)) throw InputError("--fault '" + spec + "': T must not be negative");
    if (j.step_s == 0 || std::abs(j.step_s) > 3600)
      throw InputError("--fault '" + spec + "': the step must be non-zero and within 1 h");
    return j;
  };
  if (kind == "baro-none") {
    expect(0, "baro-none");
    f.baro_none = true;
  } else if (kind == "baro-dropout") {
    f.baro_dropouts.push_back(span("baro-dropout:T0:T1 in seconds from the start"));
  } else if (kind == "baro-stuck") {
    f.baro_stuck.push_back(span("baro-stuck:T0:T1 in seconds from the start"));
  } else if (kind == "baro-front") {
    const char* usage = "baro-front:RATE in hPa/h, + rising";
    expect(1, usage);
    const double r = number(p[1], spec, usage);
    if (std::abs(r) > 20)
      throw InputError("--fault '" + spec + "': a front moves pressure by at most 20 hPa/h");
    f.baro_front_hpa_per_hour += r;
  } else if (kind == "baro-clock-jump") {
    f.baro_clock_jumps.push_back(jump("baro-clock-jump:T:STEP in seconds"));
  } else if (kind == "scan-gap") {
    f.scan_gaps.push_back(span("scan-gap:T0:T1 in seconds from the start"));
  } else if (kind == "lidar-fov") {
    const char* usage = "lidar-fov:DEGREES, 0 < DEGREES <= 360";
    expect(1, usage);
    const double d = number(p[1], spec, usage);
    if (!(d > 0 && d <= 360)) throw InputError("--fault '" + spec + "': expected " + usage);
    f.lidar_fov_deg = d;
  } else if (kind == "scan-clock-jump") {
    f.scan_clock_jumps.push_back(jump("scan-clock-jump:T:STEP in seconds"));
  } else {
    throw InputError("--fault '" + spec +
                     "': unknown fault (baro-none, baro-dropout, baro-stuck, baro-front, "
                     "baro-clock-jump, scan-gap, lidar-fov, scan-clock-jump)");
  }
  f.specs.push_back(spec);
}

SensorFaults parse_faults(const std::vector<std::string>& specs) {
  SensorFaults f;
  for (const std::string& s : specs) add_fault(f, s);
  return f;
}

double clock_offset(const std::vector<ClockJump>& jumps, double t) {
  double offset = 0;
  for (const ClockJump& j : jumps)
    if (t >= j.at_s) offset += j.step_s;
  return offset;
}

bool scan_lost(const SensorFaults& f, double t) {
  for (const TimeSpan& s : f.scan_gaps)
    if (s.contains(t)) return true;
  return false;
}

std::vector<PressureSample> apply_barometer_faults(const SensorFaults& f,
                                                   std::vector<PressureSample> samples) {
  if (f.baro_none) return {};
  for (const TimeSpan& s : f.baro_stuck) {
    const PressureSample* held = nullptr;
    for (PressureSample& p : samples) {
      if (!s.contains(p.stamp)) continue;
      if (!held) held = &p;
      p.pressure_pa = held->pressure_pa;
    }
  }
  std::vector<PressureSample> out;
  out.reserve(samples.size());
  for (const PressureSample& p : samples) {
    bool lost = false;
    for (const TimeSpan& s : f.baro_dropouts) lost = lost || s.contains(p.stamp);
    if (!lost) out.push_back(p);
  }
  return out;
}

}  // namespace munes::sim
