#include "munes/eval/transition_match.hpp"

namespace munes::eval {

const baro::Transition* match_transition(const std::vector<baro::Transition>& found,
                                         std::vector<bool>& used, const sim::MotionSegment& s,
                                         double epoch) {
  for (std::size_t k = 0; k < found.size(); ++k) {
    const baro::Transition& d = found[k];
    const bool overlaps = d.t_start <= epoch + s.t_end + 5.0 && d.t_end >= epoch + s.t_start - 5.0;
    if (used[k] || !overlaps || d.from_floor != s.from_floor || d.to_floor != s.to_floor) continue;
    used[k] = true;
    return &d;
  }
  return nullptr;
}

}  // namespace munes::eval
