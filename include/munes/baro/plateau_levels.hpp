#pragma once
// The levels of the two plateaus either side of a floor change, as the
// plateau tracker measures a change's dz.
#include <utility>
#include <vector>

#include "munes/baro/altimeter.hpp"
#include "munes/baro/floor_tracker.hpp"

namespace munes::baro {

/// (stamp [s], altitude [m]) samples of one plateau.
using LevelSamples = std::vector<std::pair<double, double>>;

/// The levels before and after a change at `t_mid`. Both plateaus share one
/// weather-drift slope (z = a + b t, plus dz after), fitted over the
/// baseline they span with a prior that weather moves slowly, since the
/// slope is extrapolated to t_mid. Barometer noise is correlated over
/// seconds, so samples count in proportion to the time they cover, and Huber
/// weights keep a transient or a gust from moving the levels much.
std::pair<double, double> fit_plateau_levels(const LevelSamples& before, const LevelSamples& after,
                                             double t_mid, const FloorTrackerParams& params);

}  // namespace munes::baro
