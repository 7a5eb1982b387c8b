#pragma once
// Which found floor change stands for a true one of a simulated run.
#include <vector>

#include "munes/baro/transition.hpp"
#include "munes/sim/motion.hpp"

namespace munes::eval {

/// The first found change not yet `used` between the same floors that
/// overlaps the true segment `s` with 5 s of slack; marks it used. `epoch` is
/// added to the segment's times (stamps of a recording vs. the motion's).
const baro::Transition* match_transition(const std::vector<baro::Transition>& found,
                                         std::vector<bool>& used, const sim::MotionSegment& s,
                                         double epoch = 0.0);

}  // namespace munes::eval
