#include "munes/sim/simulate.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace munes::sim {

Eigen::Isometry3d sensor_pose(const Motion& motion, const Eigen::Isometry3d& mount, double t) {
  return motion.base.pose_at(t).isometry() * mount;
}

namespace {

PressureZone zone_of(const BuildingGeometry& geo, const Eigen::Vector3d& p) {
  const Eigen::Vector2d xy = p.head<2>();
  for (const StairwellLayout& s : geo.stairwells)
    if (s.spec->rect.contains(xy)) return PressureZone::Stairwell;
  for (const ElevatorLayout& e : geo.elevators)
    if (e.shaft.contains(xy)) return PressureZone::Elevator;
  return PressureZone::Open;
}

}  // namespace

BarometerInput barometer_input(const BuildingSpec& spec, const BuildingGeometry& geo,
                               const Motion& m, const Eigen::Isometry3d& mount) {
  BarometerInput in;
  in.altitude_at = [&m, mount](double t) { return sensor_pose(m, mount, t).translation().z(); };
  in.zone_at = [&geo, &m](double t) { return zone_of(geo, m.base.pose_at(t).position); };
  in.door_events = m.door_events;
  in.shaft_neutral_z = spec.floor_z(spec.lowest_floor) + spec.floor_count * spec.floor_height / 2;
  return in;
}

std::vector<PressureSample> barometer_stream(const BuildingSpec& spec, const BuildingGeometry& geo,
                                             const Motion& m, const SimulationConfig& cfg,
                                             std::vector<double>* arrival) {
  BarometerConfig baro = cfg.barometer;
  baro.front_pa_per_hour += 100.0 * cfg.faults.baro_front_hpa_per_hour;
  std::vector<PressureSample> out = apply_barometer_faults(
      cfg.faults, simulate_barometer(baro, barometer_input(spec, geo, m, cfg.mount), 0.0,
                                     m.duration, cfg.seed));
  if (arrival) arrival->clear();
  for (PressureSample& s : out) {
    if (arrival) arrival->push_back(s.stamp);
    s.stamp += clock_offset(cfg.faults.baro_clock_jumps, s.stamp);
  }
  return out;
}

SimulationResult simulate(const BuildingSpec& spec, const SimulationConfig& cfg,
                          const SimulationSink& sink) {
  const BuildingGeometry geo = build_geometry(spec);
  SimulationResult res;
  res.epoch = cfg.epoch;
  res.motion = cfg.route
                   ? plan_route(spec, geo, *cfg.route, cfg.motion)
                   : plan_scenario(spec, geo, cfg.scenario, cfg.seed, cfg.duration, cfg.motion);
  const Motion& m = res.motion;
  if (sink.on_motion) sink.on_motion(m);

  for (const MotionSegment& s : m.segments)
    if (s.kind == "floor" && (res.floors_visited.empty() || res.floors_visited.back() != s.floor))
      res.floors_visited.push_back(s.floor);

  // Ground truth of the LiDAR at a fixed rate.
  const double dt_gt = 1.0 / cfg.ground_truth_rate_hz;
  for (long k = 0;; ++k) {
    const double t = std::min(k * dt_gt, m.duration);
    res.ground_truth.push_back(
        StampedPose::from_isometry(cfg.epoch + t, sensor_pose(m, cfg.mount, t)));
    if (t >= m.duration) break;
  }

  // Pressure for the whole run (cheap), merged into the scan stream by time.
  // Faults (sim/faults.hpp): samples in the order they arrive, by true time.
  std::vector<double> arrival;
  const std::vector<PressureSample> pressure = barometer_stream(spec, geo, m, cfg, &arrival);
  res.pressure_samples = pressure.size();

  RayCaster caster(geo.solids);
  Vlp16Config lidar = cfg.lidar;
  lidar.fov_deg = std::min(lidar.fov_deg, cfg.faults.lidar_fov_deg);
  const double period = 1.0 / cfg.lidar.rate_hz;
  const auto n_scans = static_cast<std::size_t>(std::floor(m.duration / period));
  size_t next_pressure = 0;
  auto flush_pressure = [&](double until) {
    while (next_pressure < pressure.size() && arrival[next_pressure] < until) {
      const double received = cfg.epoch + arrival[next_pressure];
      PressureSample s = pressure[next_pressure++];
      s.stamp += cfg.epoch;
      if (sink.on_pressure_received)
        sink.on_pressure_received(s, received);
      else if (sink.on_pressure)
        sink.on_pressure(s);
    }
  };
  const PoseAt pose_at = [&](double t) { return sensor_pose(m, cfg.mount, t); };
  const DynamicAt dynamic_at = [&](double t, DynamicBoxes& out) {
    elevator_boxes_at(spec, geo, m.elevators, t, out);
  };
  for (size_t k = 0; k < n_scans; ++k) {
    const double t0 = k * period;
    flush_pressure(t0);
    if (scan_lost(cfg.faults, t0)) {
      if (sink.on_progress) sink.on_progress(k + 1, n_scans);
      continue;
    }
    ScanStats stats;
    Scan scan = simulate_vlp16_scan(caster, lidar, t0, pose_at, dynamic_at,
                                    cfg.seed * 1000003ull + k, &stats);
    scan.stamp = cfg.epoch + t0 + clock_offset(cfg.faults.scan_clock_jumps, t0);
    res.scans++;
    res.points += scan.points.size();
    res.beams += stats.beams;
    if (sink.on_scan_received)
      sink.on_scan_received(scan, cfg.epoch + t0);
    else if (sink.on_scan)
      sink.on_scan(scan);
    if (sink.on_progress) sink.on_progress(k + 1, n_scans);
  }
  flush_pressure(m.duration + 1);
  return res;
}

std::string segments_json(const BuildingSpec& spec, const SimulationConfig& cfg,
                          const SimulationResult& res) {
  using nlohmann::json;
  json j;
  j["building"] = spec.name;
  j["scenario"] = cfg.route ? "route" : cfg.scenario;
  j["seed"] = cfg.seed;
  j["epoch"] = res.epoch;
  j["duration_s"] = res.motion.duration;
  j["floor_height_m"] = spec.floor_height;
  j["sensor_height_m"] = cfg.mount.translation().z();
  j["faults"] = cfg.faults.specs;
  j["segments"] = json::array();
  for (const MotionSegment& s : res.motion.segments) {
    json o;
    o["kind"] = s.kind;
    o["t_start_s"] = res.epoch + s.t_start;
    o["t_end_s"] = res.epoch + s.t_end;
    if (s.kind == "floor") {
      o["floor"] = s.floor;
      o["altitude_m"] = spec.floor_z(s.floor);
      o["sensor_altitude_m"] = spec.floor_z(s.floor) + cfg.mount.translation().z();
    } else {
      o["from_floor"] = s.from_floor;
      o["to_floor"] = s.to_floor;
      o["via"] = s.via;
      o["dz_m"] = spec.floor_z(s.to_floor) - spec.floor_z(s.from_floor);
    }
    j["segments"].push_back(o);
  }
  return j.dump(2) + "\n";
}

}  // namespace munes::sim
