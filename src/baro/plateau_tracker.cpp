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

// The levels of the plateaus before and after a movement at t_mid. Both
// share one weather-drift slope (z = a + b t, plus dz after), fitted over the
// baseline they span with a prior that weather moves slowly, since the slope
// is extrapolated to t_mid. Barometer noise is correlated over seconds, so
// samples count in proportion to the time they cover, and Huber weights keep
// a transient or a gust from moving the levels much.
std::pair<double, double> levels_at(const std::vector<std::pair<double, double>>& before,
                                    const std::vector<std::pair<double, double>>& after,
                                    double t_mid, const FloorTrackerParams& p) {
  auto sample_weight = [&](const std::vector<std::pair<double, double>>& pts) {
    if (pts.size() < 2) return 1.0;
    const double dt = (pts.back().first - pts.front().first) / (pts.size() - 1);
    return std::min(1.0, dt / p.noise_correlation_s);
  };
  const double cb = sample_weight(before), ca = sample_weight(after);
  const double prior = std::pow(p.level_noise_m / p.drift_prior_mps, 2);
  Eigen::Vector3d x(0, 0, 0);  // level before at t_mid, slope, dz
  std::vector<double> w(before.size() + after.size(), 1.0);
  for (int iter = 0; iter < 4; ++iter) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    std::size_t i = 0;
    auto add = [&](const std::vector<std::pair<double, double>>& pts, double is_after, double c) {
      for (const auto& [t, z] : pts) {
        const Eigen::Vector3d j(1.0, t - t_mid, is_after);
        A += c * w[i] * j * j.transpose();
        rhs += c * w[i] * j * z;
        ++i;
      }
    };
    add(before, 0.0, cb);
    add(after, 1.0, ca);
    A(1, 1) += prior;
    x = A.ldlt().solve(rhs);
    x(1) = std::clamp(x(1), -p.max_drift_mps, p.max_drift_mps);
    i = 0;
    auto reweight = [&](const std::vector<std::pair<double, double>>& pts, double is_after) {
      for (const auto& [t, z] : pts) {
        const double r = std::abs(z - (x(0) + x(1) * (t - t_mid) + is_after * x(2)));
        w[i++] = r <= p.level_huber_m ? 1.0 : p.level_huber_m / r;
      }
    };
    reweight(before, 0.0);
    reweight(after, 1.0);
  }
  return {x(0), x(0) + x(2)};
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
                              const std::vector<Span>& spans, const FloorTrackerParams& p) {
  std::vector<Movement> out;
  const std::size_t n = altitudes.size();
  // Plateau k lies before span k; plateau spans.size() after the last span.
  auto plateau = [&](std::size_t k) -> std::pair<std::size_t, std::size_t> {
    const std::size_t first = k == 0 ? 0 : spans[k - 1].last + 1;
    const std::size_t last =
        k < spans.size() ? (spans[k].first == 0 ? 0 : spans[k].first - 1) : n - 1;
    return {first, last};
  };
  auto long_enough = [&](std::size_t k) {
    if (k == 0 || k == spans.size()) return true;  // the recording's ends
    const auto [first, last] = plateau(k);
    return last >= first && altitudes[last].stamp - altitudes[first].stamp >= p.settle_s;
  };
  // Groups of spans joined by short stops; group_of[q] = index of q's group.
  std::vector<std::pair<std::size_t, std::size_t>> groups;
  for (std::size_t k = 0; k < spans.size();) {
    std::size_t j = k;  // last span of the group
    while (j + 1 < spans.size() && !long_enough(j + 1)) ++j;
    groups.push_back({k, j});
    k = j + 1;
  }
  std::vector<std::size_t> group_of(spans.size());
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (std::size_t q = groups[g].first; q <= groups[g].second; ++q) group_of[q] = g;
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
    m.t_start = has_before ? altitudes[spans[k].first - 1].stamp : altitudes[spans[k].first].stamp;
    m.t_end = has_after ? altitudes[spans[j].last + 1].stamp : altitudes[spans[j].last].stamp;
    const double t_mid = 0.5 * (m.t_start + m.t_end);
    // Level windows reach across small wiggles (noise bursts the speed test
    // took for movement) so they can be as long as level_window_s.
    auto wiggle = [&](std::size_t q) {  // a lone small span, not part of a floor change
      const auto [g0, g1] = groups[group_of[q]];
      return g0 == g1 && std::abs(altitudes[spans[q].last].altitude_m -
                                  altitudes[spans[q].first].altitude_m) < p.wiggle_m;
    };
    std::size_t wb_first = b_first;
    for (std::size_t q = k; q-- > 0 && wiggle(q) &&
                            altitudes[spans[k].first].stamp - altitudes[spans[q].first].stamp <
                                p.level_window_s + p.level_guard_s;)
      wb_first = q == 0 ? 0 : spans[q - 1].last + 1;
    std::size_t wa_last = a_last;
    for (std::size_t q = j + 1; q < spans.size() && wiggle(q) &&
                                altitudes[spans[q].last].stamp - altitudes[spans[j].last].stamp <
                                    p.level_window_s + p.level_guard_s;
         ++q)
      wa_last = q + 1 < spans.size() ? spans[q + 1].first - 1 : n - 1;
    const auto before = has_before ? level_samples(altitudes, wb_first, spans[k].first - 1, true, p)
                                   : std::vector<std::pair<double, double>>{
                                         {m.t_start, altitudes[spans[k].first].altitude_m}};
    const auto after = has_after ? level_samples(altitudes, spans[j].last + 1, wa_last, false, p)
                                 : std::vector<std::pair<double, double>>{
                                       {m.t_end, altitudes[spans[j].last].altitude_m}};
    std::tie(m.z_before, m.z_after) = levels_at(before, after, t_mid, p);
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
        t.cruise_speed_mps = cruise_speed(speed, altitudes[m.main.first].stamp,
                                          altitudes[m.main.last].stamp, params_.kind);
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
