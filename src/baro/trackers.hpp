#pragma once
// Private to src/baro: the two floor-tracker methods and what they share.
#include <memory>

#include "munes/baro/floor_tracker.hpp"

namespace munes::baro::detail {

/// The table a run starts from: `known`, or the start floor alone at 0 m.
/// Throws InputError when a known table lacks the start floor.
FloorTable initial_table(const FloorTable& known, int start_floor);

/// Index of the first sample at or after `stamp` (size() if none).
std::size_t first_at_or_after(const std::vector<AltitudeSample>& samples, double stamp);

std::unique_ptr<FloorTracker> make_threshold_tracker(const FloorTrackerParams& params,
                                                     const FloorTable& known, int start_floor);
std::unique_ptr<FloorTracker> make_plateau_tracker(const FloorTrackerParams& params,
                                                   const FloorTable& known, int start_floor);

}  // namespace munes::baro::detail
