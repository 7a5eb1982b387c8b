#pragma once
// Every plateau's level in one fit over the whole recording, so that the
// weather's drift across a floor change is measured from all the plateaus
// around it, not only the two beside it. Beside a ride, two 40 s plateaus
// 30 s apart tell the drift's slope to about 0.002 m/s; extrapolated across
// the gap that is 0.05-0.1 m of dz, most of the error of a ride's dz. The
// drift is one continuous, slowly turning curve through the whole run.
#include <cstddef>
#include <utility>
#include <vector>

#include "munes/baro/altimeter.hpp"
#include "munes/baro/floor_tracker.hpp"

namespace munes::baro {

struct LevelFit {
  std::vector<double> level_m;  ///< per plateau, drift removed (the first knot's frame)
  /// Per gap between plateau i and i + 1: level change and its 1-sigma [m]
  /// (infinite where a plateau had no samples).
  std::vector<double> dz_m, dz_sigma_m;
};

/// A level change known from elsewhere (the LiDAR over a flight of stairs):
/// level[gap + 1] - level[gap] = dz_m, 1-sigma sigma_m. It tells the fit the
/// drift across that gap, where the barometer alone cannot separate drift
/// from dz.
struct LevelTie {
  std::size_t gap = 0;
  double dz_m = 0, sigma_m = 0;
};

/// Levels of the plateaus [t0, t1] (in time order, not overlapping; the
/// caller leaves out floor changes and whatever else is not the floor's
/// air) with one drift curve: z = level_p + d(t), d piecewise linear with
/// knots every `drift_knot_s`, its slope changing by about
/// `drift_slope_change_mps` a knot. Samples count in proportion to the time
/// they cover (noise correlated over `noise_correlation_s`, `level_noise_m`
/// each), with Huber weights beyond `level_huber_m`, and `ties`.
LevelFit fit_levels(const std::vector<AltitudeSample>& altitudes,
                    const std::vector<std::pair<double, double>>& plateaus,
                    const FloorTrackerParams& params, const std::vector<LevelTie>& ties = {});

}  // namespace munes::baro
