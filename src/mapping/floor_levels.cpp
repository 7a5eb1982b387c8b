#include "munes/mapping/floor_levels.hpp"

#include <cmath>
#include <limits>

#include "munes/baro/level_fit.hpp"
#include "munes/core/statistics.hpp"
#include "munes/mapping/map_objects.hpp"

namespace munes::mapping {

std::optional<std::pair<double, double>> time_in_car(const baro::Transition& ride,
                                                     const std::vector<ScanRecord>& scans,
                                                     const FloorLevelParams& params) {
  // The core: the car surely moves, so the robot is surely in it.
  std::size_t first = scans.size(), last = 0;
  for (std::size_t s = 0; s < scans.size(); ++s)
    if (scans[s].stamp >= ride.t_motion_start && scans[s].stamp <= ride.t_motion_end) {
      first = std::min(first, s);
      last = s;
    }
  if (first == scans.size()) return std::nullopt;

  std::vector<Eigen::Isometry3d> odometry;
  odometry.reserve(scans.size());
  for (const ScanRecord& s : scans) odometry.push_back(s.odometry);
  RideObservation car = observe_ride(ride, scans, odometry);
  if (!(car.width_m > 0 && car.depth_m > 0)) {
    car.centre = odometry[(first + last) / 2].translation().head<2>();
    car.width_m = car.depth_m = params.unseen_car_side_m;
    car.yaw = 0;
  }
  const Eigen::Rotation2Dd to_car(-car.yaw);
  const double margin_m = params.car_air_margin_m;
  auto inside = [&](std::size_t s) {
    const Eigen::Vector2d u = to_car * (odometry[s].translation().head<2>() - car.centre);
    return std::abs(u.x()) <= 0.5 * car.width_m + margin_m &&
           std::abs(u.y()) <= 0.5 * car.depth_m + margin_m;
  };
  while (first > 0 && inside(first - 1)) --first;
  while (last + 1 < scans.size() && inside(last + 1)) ++last;
  return std::make_pair(scans[first].stamp, scans[last].stamp);
}

namespace {

// Median odometry z of the scans in [t0, t1]; NaN without one.
double median_scan_z(const std::vector<ScanRecord>& scans, double t0, double t1) {
  std::vector<double> z;
  for (const ScanRecord& s : scans)
    if (s.stamp >= t0 && s.stamp <= t1 && !s.failed) z.push_back(s.odometry.translation().z());
  return z.empty() ? std::numeric_limits<double>::quiet_NaN() : median(z);
}

// The LiDAR's dz over every flight of stairs it saw, as ties of the fit.
std::vector<baro::LevelTie> lidar_flights(const std::vector<baro::Transition>& tr,
                                          const std::vector<std::pair<double, double>>& plateaus,
                                          const std::vector<ScanRecord>& scans,
                                          const FloorLevelParams& p) {
  std::vector<baro::LevelTie> ties;
  for (std::size_t i = 0; i < tr.size() && i + 1 < plateaus.size(); ++i) {
    if (tr[i].kind == transit::TransitionKind::kElevator) continue;
    const double dz = median_scan_z(scans, plateaus[i + 1].first, plateaus[i + 1].second) -
                      median_scan_z(scans, plateaus[i].first, plateaus[i].second);
    const double agree =
        std::max(p.lidar_agreement_m, p.lidar_agreement_fraction * std::abs(tr[i].dz_m));
    if (std::abs(dz - tr[i].dz_m) <= agree) ties.push_back({i, dz, p.lidar_flight_dz_sigma_m});
  }
  return ties;
}

}  // namespace

std::size_t remeasure_transitions(baro::FloorTrack& track, const std::vector<ScanRecord>& scans,
                                  const std::vector<baro::AltitudeSample>& altitudes,
                                  const baro::FloorTrackerParams& tracker,
                                  const FloorLevelParams& params) {
  auto& tr = track.transitions;
  if (tr.empty() || altitudes.empty()) return 0;
  // Each change's span of air that is not a floor's: the change itself and,
  // for a ride, the time in the car.
  std::vector<std::pair<double, double>> away;
  for (const baro::Transition& t : tr) {
    std::pair<double, double> a{t.t_start, t.t_end};
    if (t.kind == transit::TransitionKind::kElevator)
      if (const auto in_car = time_in_car(t, scans, params))
        a = {std::min(a.first, in_car->first), std::max(a.second, in_car->second)};
    away.push_back({a.first - tracker.level_guard_s, a.second + tracker.level_guard_s});
  }
  std::vector<std::pair<double, double>> plateaus;
  double from = altitudes.front().stamp;
  for (const auto& a : away) {
    plateaus.push_back({from, std::max(from, a.first)});
    from = std::max(from, a.second);
  }
  plateaus.push_back({from, std::max(from, altitudes.back().stamp)});

  const baro::LevelFit alone = baro::fit_levels(altitudes, plateaus, tracker);
  const baro::LevelFit anchored =
      baro::fit_levels(altitudes, plateaus, tracker, lidar_flights(tr, plateaus, scans, params));
  std::size_t count = 0;
  for (std::size_t i = 0; i < tr.size() && i < alone.dz_m.size(); ++i) {
    const baro::LevelFit& fit = tr[i].kind == transit::TransitionKind::kElevator ? anchored : alone;
    if (!std::isfinite(fit.dz_sigma_m[i])) continue;
    tr[i].dz_m = fit.dz_m[i];
    tr[i].dz_sigma_m = fit.dz_sigma_m[i];
    ++count;
  }
  return count;
}

}  // namespace munes::mapping
