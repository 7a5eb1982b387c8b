// The default floor tracker. The vertical speed splits a recording into
// plateaus (still) and movements; a movement's dz is measured between the
// edges of the plateaus around it, so weather drift on a plateau never adds
// up, and a floor reached again is snapped back to its table altitude
// (re-anchoring). Plateaus are labelled with the nearest floor within half a
// storey; a new floor is added only where none fits and dz passes the
// floor-change threshold.
#include <cmath>

#include "trackers.hpp"

namespace munes::baro::detail {
namespace {

struct Span {
  std::size_t first = 0, last = 0;  // inclusive sample indices
};

// Runs of moving samples, joined across still gaps shorter than merge_gap_s.
std::vector<Span> find_movements(const std::vector<AltitudeSample>& altitudes,
                                 const std::vector<AltitudeSample>& speed,
                                 const FloorTrackerParams& p) {
  std::vector<Span> runs;
  for (std::size_t i = 0; i < speed.size(); ++i) {
    if (std::abs(speed[i].altitude_m) <= p.moving_speed_mps) continue;
    if (!runs.empty() && (runs.back().last + 1 == i ||
                          altitudes[i].stamp - altitudes[runs.back().last].stamp < p.merge_gap_s))
      runs.back().last = i;
    else
      runs.push_back({i, i});
  }
  return runs;
}

// Mean altitude of the plateau samples [first, last] within edge_s of `edge_stamp`.
double edge_altitude(const std::vector<AltitudeSample>& altitudes, std::size_t first,
                     std::size_t last, double edge_stamp, double edge_s) {
  double sum = 0;
  int count = 0;
  for (std::size_t i = first; i <= last; ++i)
    if (std::abs(altitudes[i].stamp - edge_stamp) <= edge_s)
      sum += altitudes[i].altitude_m, ++count;
  return sum / count;  // the edge sample itself always counts
}

// A movement with the plateaus on either side measured.
struct Movement {
  Span span;
  double t_start = 0, t_end = 0;  // last still sample before, first still sample after
  double z_before = 0, z_after = 0;
};

std::vector<Movement> measure(const std::vector<AltitudeSample>& altitudes,
                              const std::vector<Span>& spans, double edge_s) {
  std::vector<Movement> out;
  const std::size_t n = altitudes.size();
  for (std::size_t k = 0; k < spans.size(); ++k) {
    Movement m;
    m.span = spans[k];
    const std::size_t before_first = k == 0 ? 0 : spans[k - 1].last + 1;
    const std::size_t after_last = k + 1 < spans.size() ? spans[k + 1].first - 1 : n - 1;
    if (m.span.first > before_first) {
      const std::size_t edge = m.span.first - 1;
      m.t_start = altitudes[edge].stamp;
      m.z_before = edge_altitude(altitudes, before_first, edge, m.t_start, edge_s);
    } else {
      m.t_start = altitudes[m.span.first].stamp;
      m.z_before = altitudes[m.span.first].altitude_m;
    }
    if (m.span.last < after_last) {
      const std::size_t edge = m.span.last + 1;
      m.t_end = altitudes[edge].stamp;
      m.z_after = edge_altitude(altitudes, edge, after_last, m.t_end, edge_s);
    } else {
      m.t_end = altitudes[m.span.last].stamp;
      m.z_after = altitudes[m.span.last].altitude_m;
    }
    out.push_back(m);
  }
  return out;
}

class PlateauTracker : public FloorTracker {
 public:
  PlateauTracker(const FloorTrackerParams& params, const FloorTable& known, int start_floor)
      : params_(params), known_(known), start_floor_(start_floor) {}

  FloorTrack track(const std::vector<AltitudeSample>& altitudes) const override {
    FloorTable table = initial_table(known_, start_floor_);
    const std::size_t n = altitudes.size();
    FloorTrack out;
    out.start_floor = out.final_floor = start_floor_;
    out.floor_per_sample.assign(n, start_floor_);
    const double start_altitude = table.find(start_floor_)->altitude_m;
    out.final_altitude_m = start_altitude;
    table.record_visit(start_floor_, start_altitude);
    if (n == 0) {
      out.floors = table.floors();
      return out;
    }
    const std::vector<AltitudeSample> speed =
        vertical_speed(altitudes, params_.speed_half_window_s);
    const std::vector<Movement> movements =
        measure(altitudes, find_movements(altitudes, speed, params_), params_.edge_s);

    int floor = start_floor_;
    double frame = start_altitude;  // the current plateau's altitude in the table's frame
    bool settled = true;            // the plateau is at the current floor's own altitude
    double leave_t = 0, leave_frame = frame;
    for (std::size_t k = 0; k < movements.size(); ++k) {
      const Movement& m = movements[k];
      if (settled) leave_t = m.t_start, leave_frame = frame;
      const double arrived = frame + (m.z_after - m.z_before);
      const double floor_altitude = table.find(floor)->altitude_m;
      std::optional<int> label = table.match(arrived, params_.storey_m, params_.match_min_m,
                                             params_.match_storey_fraction);
      if (!label && std::abs(arrived - floor_altitude) >= params_.floor_change_m) {
        label = table.index_for_new_floor(arrived, params_.storey_m);
        if (!table.find(*label)) table.add({*label, arrived, 0, false});
      }
      const int from = floor;
      if (label && *label != floor) {
        Transition t;
        t.t_start = leave_t;
        t.t_end = m.t_end;
        t.from_floor = floor;
        t.to_floor = *label;
        t.dz_m = arrived - leave_frame;
        t.cruise_speed_mps = cruise_speed(speed, t.t_start, t.t_end, params_.kind);
        t.kind = classify_kind(t.cruise_speed_mps, params_.kind);
        out.transitions.push_back(t);
        table.record_visit(*label, arrived);
        floor = *label;
        frame = table.find(floor)->altitude_m;  // re-anchor on the floor's altitude
        settled = true;
      } else {
        frame = arrived;  // a ramp, a landing, a door transient: same floor
        settled = std::abs(arrived - floor_altitude) < 0.5 * params_.floor_change_m;
      }
      out.final_altitude_m = arrived;
      const std::size_t plateau_end = k + 1 < movements.size() ? movements[k + 1].span.first : n;
      label_samples(altitudes, m, plateau_end, from, floor, table, frame, out.floor_per_sample);
    }
    out.final_floor = floor;
    out.floors = table.floors();
    return out;
  }

 private:
  // Samples inside the movement take whichever of its two floors is nearer;
  // the plateau after it takes the floor reached.
  static void label_samples(const std::vector<AltitudeSample>& altitudes, const Movement& m,
                            std::size_t plateau_end, int from, int to, const FloorTable& table,
                            double frame_after, std::vector<int>& labels) {
    const double a_from = table.find(from)->altitude_m, a_to = table.find(to)->altitude_m;
    for (std::size_t i = m.span.first; i <= m.span.last; ++i) {
      const double z = frame_after + (altitudes[i].altitude_m - m.z_after);
      labels[i] = std::abs(z - a_from) <= std::abs(z - a_to) ? from : to;
    }
    for (std::size_t i = m.span.last + 1; i < plateau_end; ++i) labels[i] = to;
  }

  FloorTrackerParams params_;
  FloorTable known_;
  int start_floor_;
};

}  // namespace

std::unique_ptr<FloorTracker> make_plateau_tracker(const FloorTrackerParams& params,
                                                   const FloorTable& known, int start_floor) {
  return std::make_unique<PlateauTracker>(params, known, start_floor);
}

}  // namespace munes::baro::detail
