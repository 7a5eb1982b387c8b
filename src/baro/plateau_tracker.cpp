// The default floor tracker. The vertical speed splits a recording into
// plateaus (still) and movements; a movement's dz is measured between the
// edges of the plateaus around it, so weather drift on a plateau never adds
// up, and a floor reached again is snapped back to its table altitude
// (re-anchoring). Plateaus are labelled with the nearest floor within half a
// storey; a new floor is added only where none fits and dz passes the
// floor-change threshold.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "munes/baro/plateau_levels.hpp"
#include "trackers.hpp"

namespace munes::baro::detail {
namespace {

struct Span {
  std::size_t first = 0, last = 0;  // inclusive sample indices
};

// Movements: runs of moving samples joined across still gaps shorter than
// merge_gap_s. A run at either end of a movement that stays within wiggle_m of
// the movement's start (or end) is cut off: correlated barometer noise (a
// phone's filtered wander of a few Pa over seconds) crosses the speed
// threshold now and then without taking the altitude far, and must not
// stretch a movement.
struct Movements {
  std::vector<Span> spans;
  std::vector<bool> starts_group;  ///< per span: first of a floor change
  std::vector<bool> real;          ///< per span: took the altitude wiggle_m or more
};

std::vector<Span> joined_runs(const std::vector<AltitudeSample>& altitudes,
                              const std::vector<AltitudeSample>& speed, const FloorTrackerParams& p,
                              std::vector<bool>& real) {
  // Moving samples: fast in the speed, or bounding a gap in the samples wider
  // than the speed's window across which the altitude moved wiggle_m or more
  // (no sample's window holds both sides, so the speed is blind to a floor
  // change made in the gap; the sensor cannot get that far without moving).
  // Both samples around such a gap are moving.
  auto moving = [&](std::size_t i) {
    if (std::abs(speed[i].altitude_m) > p.moving_speed_mps) return true;
    auto jump = [&](std::size_t b) {  // the gap between samples b - 1 and b
      return b > 0 && b < altitudes.size() &&
             altitudes[b].stamp - altitudes[b - 1].stamp > 2 * p.speed_half_window_s &&
             std::abs(altitudes[b].altitude_m - altitudes[b - 1].altitude_m) >= p.wiggle_m;
    };
    return jump(i) || jump(i + 1);
  };
  std::vector<Span> runs;
  for (std::size_t i = 0; i < speed.size(); ++i) {
    if (!moving(i)) continue;
    if (!runs.empty() && runs.back().last + 1 == i)
      runs.back().last = i;
    else
      runs.push_back({i, i});
  }
  // How far the samples of [first, last] get from the altitude z.
  auto reach = [&](std::size_t first, std::size_t last, double z) {
    double r = 0;
    for (std::size_t i = first; i <= last; ++i)
      r = std::max(r, std::abs(altitudes[i].altitude_m - z));
    return r;
  };
  std::vector<Span> joined;
  for (std::size_t a = 0; a < runs.size();) {
    std::size_t b = a;  // runs a..b are joined
    while (b + 1 < runs.size() &&
           altitudes[runs[b + 1].first].stamp - altitudes[runs[b].last].stamp < p.merge_gap_s)
      ++b;
    const std::size_t next = b + 1;
    const double z0 = altitudes[runs[a].first].altitude_m, z1 = altitudes[runs[b].last].altitude_m;
    const bool moved = reach(runs[a].first, runs[b].last, z0) >= p.wiggle_m;
    if (moved) {
      while (a < b && reach(runs[a].first, runs[a].last, z0) < p.wiggle_m) ++a;
      while (b > a && reach(runs[b].first, runs[b].last, z1) < p.wiggle_m) --b;
    }
    joined.push_back({runs[a].first, runs[b].last});
    real.push_back(moved);
    a = next;
  }
  return joined;
}

// Floor changes are the movements that take the altitude wiggle_m or more,
// joined while less than settle_s lies between them: a stretch that long
// between two of them is a floor, whatever small movements lie on it. A small
// movement within settle_s of a floor change is part of it (a pressure step
// at a stairwell or shaft door, a door's pulse: the floor's level is measured
// outside them); any other is noise on a floor and dropped.
Movements find_movements(const std::vector<AltitudeSample>& altitudes,
                         const std::vector<AltitudeSample>& speed, const FloorTrackerParams& p) {
  std::vector<bool> real;
  const std::vector<Span> joined = joined_runs(altitudes, speed, p, real);
  auto gap = [&](const Span& x, const Span& y) {  // x before y
    return altitudes[y.first].stamp - altitudes[x.last].stamp;
  };
  // Group id of each real movement.
  std::vector<int> group(joined.size(), -1);
  int groups = 0;
  std::size_t last_real = joined.size();
  for (std::size_t q = 0; q < joined.size(); ++q) {
    if (!real[q]) continue;
    const bool joins = last_real < joined.size() && gap(joined[last_real], joined[q]) < p.settle_s;
    group[q] = joins ? group[last_real] : groups++;
    last_real = q;
  }
  // Small movements take the group of the nearer real movement within settle_s.
  const std::size_t none = joined.size();
  std::vector<std::size_t> next_real(joined.size() + 1, none);
  for (std::size_t q = joined.size(); q-- > 0;) next_real[q] = real[q] ? q : next_real[q + 1];
  std::size_t prev_real = none;
  for (std::size_t q = 0; q < joined.size(); ++q) {
    if (real[q]) {
      prev_real = q;
      continue;
    }
    const std::size_t after = next_real[q];
    const double d_before = prev_real != none ? gap(joined[prev_real], joined[q]) : p.settle_s;
    const double d_after = after != none ? gap(joined[q], joined[after]) : p.settle_s;
    if (std::min(d_before, d_after) < p.settle_s)
      group[q] = d_before <= d_after ? group[prev_real] : group[after];
  }
  Movements out;
  int previous = -1;
  for (std::size_t q = 0; q < joined.size(); ++q) {
    if (group[q] < 0) continue;
    out.spans.push_back(joined[q]);
    out.starts_group.push_back(group[q] != previous);
    out.real.push_back(real[q]);
    previous = group[q];
  }
  return out;
}

// Samples of a plateau [first, last] that measure its level next to a
// movement: within level_window_s of the movement's side, less a guard of
// level_guard_s (door transients, the lag of the mean in Eq. 1).
std::vector<std::pair<double, double>> level_samples(const std::vector<AltitudeSample>& altitudes,
                                                     std::size_t first, std::size_t last,
                                                     bool near_end, const FloorTrackerParams& p) {
  const double t_edge = near_end ? altitudes[last].stamp : altitudes[first].stamp;
  const double span = altitudes[last].stamp - altitudes[first].stamp;
  const double guard = span > 2 * p.level_guard_s ? p.level_guard_s : 0.0;
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = first; i <= last; ++i) {
    const double d = std::abs(altitudes[i].stamp - t_edge);
    if (d >= guard && d <= guard + p.level_window_s)
      pts.push_back({altitudes[i].stamp, altitudes[i].altitude_m});
  }
  if (pts.empty())
    pts.push_back({t_edge, near_end ? altitudes[last].altitude_m : altitudes[first].altitude_m});
  return pts;
}

// A floor change candidate: one or more movements between two plateaus long
// enough to be "on a floor" (short stops inside a pressurised stairwell or a
// car are part of it, so their pressure offsets cancel), with the levels of
// those two plateaus extrapolated to the middle of the change.
struct Movement {
  Span span;
  Span main;                      // the part with the largest altitude change: tells the kind
  double t_start = 0, t_end = 0;  // last still sample before, first still sample after
  double z_before = 0, z_after = 0;
};

std::vector<Movement> measure(const std::vector<AltitudeSample>& altitudes,
                              const Movements& movements, const FloorTrackerParams& p) {
  const std::vector<Span>& spans = movements.spans;
  std::vector<Movement> out;
  const std::size_t n = altitudes.size();
  // Plateau k lies before span k; plateau spans.size() after the last span.
  auto plateau = [&](std::size_t k) -> std::pair<std::size_t, std::size_t> {
    const std::size_t first = k == 0 ? 0 : spans[k - 1].last + 1;
    const std::size_t last =
        k < spans.size() ? (spans[k].first == 0 ? 0 : spans[k].first - 1) : n - 1;
    return {first, last};
  };
  // Groups of spans that make one floor change.
  std::vector<std::pair<std::size_t, std::size_t>> groups;
  for (std::size_t k = 0; k < spans.size();) {
    std::size_t j = k;  // last span of the group
    while (j + 1 < spans.size() && !movements.starts_group[j + 1]) ++j;
    groups.push_back({k, j});
    k = j + 1;
  }
  for (const auto& [k, j] : groups) {
    Movement m;
    m.span = {spans[k].first, spans[j].last};
    m.main = spans[k];
    for (std::size_t q = k; q <= j; ++q)
      if (std::abs(altitudes[spans[q].last].altitude_m - altitudes[spans[q].first].altitude_m) >
          std::abs(altitudes[m.main.last].altitude_m - altitudes[m.main.first].altitude_m))
        m.main = spans[q];
    const auto [b_first, b_last] = plateau(k);
    const auto [a_first, a_last] = plateau(j + 1);
    const bool has_before = spans[k].first > b_first || (k == 0 && spans[k].first > 0);
    const bool has_after = spans[j].last < a_last;
    const double t_first =
        has_before ? altitudes[spans[k].first - 1].stamp : altitudes[spans[k].first].stamp;
    const double t_last =
        has_after ? altitudes[spans[j].last + 1].stamp : altitudes[spans[j].last].stamp;
    const double t_mid = 0.5 * (t_first + t_last);
    const auto before = has_before ? level_samples(altitudes, b_first, spans[k].first - 1, true, p)
                                   : std::vector<std::pair<double, double>>{
                                         {t_first, altitudes[spans[k].first].altitude_m}};
    const auto after =
        has_after
            ? level_samples(altitudes, spans[j].last + 1, a_last, false, p)
            : std::vector<std::pair<double, double>>{{t_last, altitudes[spans[j].last].altitude_m}};
    std::tie(m.z_before, m.z_after) = fit_plateau_levels(before, after, t_mid, p);
    // The change itself starts and ends with its real movements: the small
    // ones around it only keep the levels clear of door and zone steps.
    std::size_t r0 = k, r1 = j;
    while (r0 < j && !movements.real[r0]) ++r0;
    while (r1 > r0 && !movements.real[r1]) --r1;
    m.t_start = spans[r0].first > 0 ? altitudes[spans[r0].first - 1].stamp : t_first;
    m.t_end = spans[r1].last + 1 < n ? altitudes[spans[r1].last + 1].stamp : t_last;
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
        measure(altitudes, find_movements(altitudes, speed, params_), params_);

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
        const double main_start = altitudes[m.main.first].stamp;
        const double main_end = altitudes[m.main.last].stamp;
        // The LiDAR is asked about the middle of the part, where a robot in a lift
        // is surely in the closed car; the speed is taken over all of it, since in
        // a pressurised stairwell the door's pressure step can be most of the
        // part's change, and its middle then the step, not the flights.
        std::tie(t.t_motion_start, t.t_motion_end) = change_core(altitudes, main_start, main_end);
        t.cruise_speed_mps = cruise_speed(speed, main_start, main_end, params_.kind);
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
