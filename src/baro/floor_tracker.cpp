#include "munes/baro/floor_tracker.hpp"

#include <algorithm>

#include "munes/core/error.hpp"
#include "trackers.hpp"

namespace munes::baro {

FloorMethod parse_floor_method(const std::string& name) {
  if (name == "threshold") return FloorMethod::kThreshold;
  if (name == "plateau") return FloorMethod::kPlateau;
  throw InputError("unknown floor method '" + name + "' (use threshold or plateau)");
}

const char* to_string(FloorMethod method) {
  return method == FloorMethod::kThreshold ? "threshold" : "plateau";
}

std::unique_ptr<FloorTracker> make_floor_tracker(FloorMethod method,
                                                 const FloorTrackerParams& params,
                                                 const FloorTable& known, int start_floor) {
  detail::initial_table(known, start_floor);  // fail early on a table without the start floor
  if (method == FloorMethod::kThreshold)
    return detail::make_threshold_tracker(params, known, start_floor);
  return detail::make_plateau_tracker(params, known, start_floor);
}

std::vector<AltitudeSample> vertical_speed(const std::vector<AltitudeSample>& altitudes,
                                           double half_window_s) {
  // Sliding sums over [t - h, t + h], in long double and relative to the first
  // stamp so an hour at 100 Hz keeps its precision.
  const std::size_t n = altitudes.size();
  std::vector<AltitudeSample> out(n);
  if (n == 0) return out;
  const double t0 = altitudes.front().stamp;
  long double st = 0, sz = 0, stt = 0, stz = 0;
  std::size_t lo = 0, hi = 0;  // window [lo, hi)
  for (std::size_t i = 0; i < n; ++i) {
    const double t = altitudes[i].stamp;
    while (hi < n && altitudes[hi].stamp <= t + half_window_s) {
      const long double x = altitudes[hi].stamp - t0, z = altitudes[hi].altitude_m;
      st += x, sz += z, stt += x * x, stz += x * z;
      ++hi;
    }
    while (altitudes[lo].stamp < t - half_window_s) {
      const long double x = altitudes[lo].stamp - t0, z = altitudes[lo].altitude_m;
      st -= x, sz -= z, stt -= x * x, stz -= x * z;
      ++lo;
    }
    const long double m = static_cast<long double>(hi - lo);
    const long double sxx = stt - st * st / m;
    const long double sxz = stz - st * sz / m;
    out[i].stamp = t;
    out[i].altitude_m = sxx > 1e-12L ? static_cast<double>(sxz / sxx) : 0.0;
  }
  return out;
}

namespace detail {

FloorTable initial_table(const FloorTable& known, int start_floor) {
  if (known.empty()) return FloorTable({FloorEntry{start_floor, 0.0, 0, true}});
  if (!known.find(start_floor))
    throw InputError("the floor table has no floor " + std::to_string(start_floor) +
                     " (the start floor)");
  return known;
}

std::size_t first_at_or_after(const std::vector<AltitudeSample>& samples, double stamp) {
  return static_cast<std::size_t>(
      std::lower_bound(samples.begin(), samples.end(), stamp,
                       [](const AltitudeSample& s, double t) { return s.stamp < t; }) -
      samples.begin());
}

}  // namespace detail
}  // namespace munes::baro
