// The paper's rule: the floor index changes by one when |dz| from the current
// floor's reference altitude passes the threshold (2.5 m). The new floor's
// reference is its table altitude, or one storey on.
#include <cmath>
#include <tuple>

#include "trackers.hpp"

namespace munes::baro::detail {
namespace {

class ThresholdTracker : public FloorTracker {
 public:
  ThresholdTracker(const FloorTrackerParams& params, const FloorTable& known, int start_floor)
      : params_(params), known_(known), start_floor_(start_floor) {}

  FloorTrack track(const std::vector<AltitudeSample>& altitudes) const override {
    FloorTable table = initial_table(known_, start_floor_);
    const double start_altitude = table.find(start_floor_)->altitude_m;
    const std::vector<AltitudeSample> speed =
        vertical_speed(altitudes, params_.speed_half_window_s);
    auto still = [&](std::size_t j) {
      return std::abs(speed[j].altitude_m) <= params_.moving_speed_mps;
    };
    const std::size_t n = altitudes.size();

    FloorTrack out;
    out.start_floor = start_floor_;
    out.floor_per_sample.resize(n);
    std::vector<std::size_t> first_index, last_index;  // per transition
    int floor = start_floor_;
    double reference = start_altitude;
    for (std::size_t i = 0; i < n; ++i) {
      const double z = start_altitude + altitudes[i].altitude_m;
      int last_step = 0;
      while (std::abs(z - reference) > params_.floor_change_m) {
        const int step = z > reference ? 1 : -1;
        // A table with uneven storeys can put z between two floors, each more
        // than the threshold away: stay on the one reached instead of
        // stepping back and forth.
        if (last_step != 0 && step != last_step) break;
        last_step = step;
        const int next = floor + step;
        if (!table.find(next))
          table.add(
              {next, reference + step * table.storey_near(reference, params_.storey_m), 0, false});
        // The movement around the crossing: from the last still sample to the next one.
        std::size_t a = i, b = i;
        while (a > 0 && !still(a)) --a;
        if (a == i)  // crept over the threshold (drift): start where it left the floor's band
          while (a > 0 && std::abs(start_altitude + altitudes[a].altitude_m - reference) >
                              0.5 * params_.floor_change_m)
            --a;
        while (b + 1 < n && !still(b)) ++b;
        if (!out.transitions.empty() && out.transitions.back().t_end >= altitudes[i].stamp) {
          out.transitions.back().to_floor = next;  // same ride, one more storey
        } else {
          Transition t;
          t.t_start = altitudes[a].stamp;
          t.t_end = altitudes[b].stamp;
          t.from_floor = floor;
          t.to_floor = next;
          out.transitions.push_back(t);
          first_index.push_back(a);
          last_index.push_back(b);
        }
        floor = next;
        reference = table.find(next)->altitude_m;
      }
      out.floor_per_sample[i] = floor;
    }
    for (std::size_t k = 0; k < out.transitions.size(); ++k) {
      Transition& t = out.transitions[k];
      t.dz_m = altitudes[last_index[k]].altitude_m - altitudes[first_index[k]].altitude_m;
      std::tie(t.t_motion_start, t.t_motion_end) = change_core(altitudes, t.t_start, t.t_end);
      t.cruise_speed_mps = cruise_speed(speed, t.t_start, t.t_end, params_.kind);
    }
    for (const FloorEntry& f : table.floors()) out.floors.push_back(f);
    out.final_floor = floor;
    out.final_altitude_m = n ? start_altitude + altitudes.back().altitude_m : start_altitude;
    return out;
  }

 private:
  FloorTrackerParams params_;
  FloorTable known_;
  int start_floor_;
};

}  // namespace

std::unique_ptr<FloorTracker> make_threshold_tracker(const FloorTrackerParams& params,
                                                     const FloorTable& known, int start_floor) {
  return std::make_unique<ThresholdTracker>(params, known, start_floor);
}

}  // namespace munes::baro::detail
