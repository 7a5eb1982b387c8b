#include "munes/mapping/mapper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "munes/core/error.hpp"
#include "munes/core/statistics.hpp"
#include "munes/mapping/floor_levels.hpp"
#include "munes/mapping/graph_builder.hpp"
#include "munes/mapping/landing_doors.hpp"
#include "munes/mapping/map_assembly.hpp"
#include "munes/mapping/map_objects.hpp"

namespace munes::mapping {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

odometry::OdometryConfig with_keyframes(odometry::OdometryConfig c) {
  c.keep_keyframes = true;
  return c;
}

// A pressure stream's gaps: intervals over 1 s, or five times the median
// spacing when that is longer (a slow sensor).
std::size_t count_gaps(const std::vector<PressureSample>& samples) {
  if (samples.size() < 3) return 0;
  std::vector<double> dt;
  for (std::size_t i = 1; i < samples.size(); ++i)
    dt.push_back(samples[i].stamp - samples[i - 1].stamp);
  const double limit = std::max(1.0, 5 * median(dt));
  return static_cast<std::size_t>(
      std::count_if(dt.begin(), dt.end(), [&](double d) { return d > limit; }));
}

// The track from the LiDAR's z when there is no barometer: stairs show, rides do not.
std::vector<baro::AltitudeSample> lidar_altitudes(const std::vector<ScanRecord>& scans) {
  std::vector<baro::AltitudeSample> altitudes;
  const double z0 = scans.front().odometry.translation().z();
  for (const ScanRecord& s : scans)
    altitudes.push_back({s.stamp, s.odometry.translation().z() - z0});
  return altitudes;
}

baro::FloorTrack lidar_floor_track(const std::vector<baro::AltitudeSample>& altitudes,
                                   const std::vector<transit::ScanCue>& cues,
                                   const MappingConfig& config) {
  const auto tracker = baro::make_floor_tracker(baro::FloorMethod::kPlateau, config.baro.tracker,
                                                {}, config.baro.start_floor);
  baro::FloorTrack track = tracker->track(altitudes);
  baro::classify_kinds(track.transitions, cues, config.baro.tracker.kind, config.scan_cues);
  return track;
}

// The altitude series the floors were found from, each sample with its floor
// label and, where the barometer gave it, the pressure of the same stamp
// (validation drops samples, so the two are matched by stamp).
std::vector<io::MapAltitude> altitude_records(const std::vector<baro::AltitudeSample>& altitudes,
                                              const std::vector<int>& floors,
                                              std::vector<PressureSample> pressure) {
  std::stable_sort(
      pressure.begin(), pressure.end(),
      [](const PressureSample& a, const PressureSample& b) { return a.stamp < b.stamp; });
  std::vector<io::MapAltitude> out;
  out.reserve(altitudes.size());
  std::size_t p = 0;
  for (std::size_t i = 0; i < altitudes.size(); ++i) {
    const double t = altitudes[i].stamp;
    while (p < pressure.size() && pressure[p].stamp < t) ++p;
    const double pa = p < pressure.size() && pressure[p].stamp == t
                          ? pressure[p].pressure_pa
                          : std::numeric_limits<double>::quiet_NaN();
    out.push_back({t, pa, altitudes[i].altitude_m, i < floors.size() ? floors[i] : 0});
  }
  return out;
}

// The car's movement as the barometer saw it: its speed, the fastest vertical
// speed (over +-half_window_s) in the ride's direction, and its middle, of
// the longest run of samples at least half as fast. Door pulses and the
// shaft's offset as the doors close move the altitude by a fraction of a
// storey, slowly. None (NaN) when nothing moved at a lift's pace.
struct CarMovement {
  double middle = std::numeric_limits<double>::quiet_NaN();
  double speed_mps = 0;
};
CarMovement car_movement(const baro::Transition& ride,
                         const std::vector<baro::AltitudeSample>& altitudes, double half_window_s) {
  constexpr double kLiftPace = 0.3;  // [m/s] stairs are climbed at 0.15-0.35 m/s
  std::vector<baro::AltitudeSample> window;
  for (const baro::AltitudeSample& a : altitudes)
    if (a.stamp >= ride.t_start - half_window_s && a.stamp <= ride.t_end + half_window_s)
      window.push_back(a);
  const std::vector<baro::AltitudeSample> v = baro::vertical_speed(window, half_window_s);
  const double sign = ride.dz_m > 0 ? 1.0 : -1.0;
  CarMovement out;
  for (const baro::AltitudeSample& s : v)
    out.speed_mps = std::max(out.speed_mps, sign * s.altitude_m);
  if (out.speed_mps < kLiftPace) return {};
  double best = -1;
  for (std::size_t i = 0; i < v.size();) {
    if (!(sign * v[i].altitude_m >= 0.5 * out.speed_mps)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < v.size() && sign * v[j + 1].altitude_m >= 0.5 * out.speed_mps) ++j;
    if (v[j].stamp - v[i].stamp > best)
      best = v[j].stamp - v[i].stamp, out.middle = 0.5 * (v[i].stamp + v[j].stamp);
    i = j + 1;
  }
  return out;
}

// Inside a ride the LiDAR is blind to z: the scans between the keyframes
// either side of it move from the one's z to the other's (the graph holds
// the ride's dz) at the car's speed, centred on its movement as the
// barometer saw it (car_movement), shifted back by `lag_s` (Eq. 1's trailing
// mean lags by half its window). The pressure in a car is the shaft's and pulses with the
// doors, so its own profile would put the robot metres off while the car
// stands at a floor. Where no movement at a lift's pace shows, over the
// movement's core (25 to 75 % of the change is half the ramp).
void ride_heights(const baro::Transition& ride, const std::vector<KeyframeRecord>& keyframes,
                  const std::vector<double>& stamps,
                  const std::vector<baro::AltitudeSample>& altitudes, double lag_s,
                  std::vector<Eigen::Isometry3d>& poses) {
  std::size_t a = stamps.size(), b = stamps.size();
  for (const KeyframeRecord& k : keyframes) {
    if (k.stamp <= ride.t_start) a = k.scan;
    if (k.stamp >= ride.t_end && b == stamps.size()) b = k.scan;
  }
  if (a >= stamps.size() || b >= stamps.size() || b <= a + 1) return;
  double centre = 0.5 * (ride.t_motion_start + ride.t_motion_end);
  double half = std::max(ride.t_motion_end - ride.t_motion_start, 0.1);
  const CarMovement car = car_movement(ride, altitudes, 1.5);
  if (std::isfinite(car.middle)) {
    centre = car.middle;
    half = 0.5 * std::abs(ride.dz_m) / car.speed_mps;
  }
  centre -= lag_s;
  const double za = poses[a].translation().z(), zb = poses[b].translation().z();
  for (std::size_t i = a + 1; i < b; ++i) {
    const double share = std::clamp((stamps[i] - (centre - half)) / (2 * half), 0.0, 1.0);
    poses[i].translation().z() = za + share * (zb - za);
  }
}

// The sensor's height above the floor: the median over the keyframes that
// saw the floor under them (one scan's ground fit can miss it: a start beside
// a wall, on a small patch); `fallback` when none did.
double sensor_height(const std::vector<KeyframeRecord>& keyframes, double fallback) {
  std::vector<double> h;
  for (const KeyframeRecord& k : keyframes)
    if (std::isfinite(k.height_above_floor)) h.push_back(k.height_above_floor);
  return h.empty() ? fallback : median(std::move(h));
}

}  // namespace

Mapper::Mapper(MappingConfig config, std::function<void(const std::string&)> warn)
    : config_(std::move(config)),
      warn_(std::move(warn)),
      odometry_(with_keyframes(config_.odometry), warn_),
      cues_(config_.scan_cues) {
  loop_descriptors_.context = config_.loops.detector.context;
  loop_descriptors_.walls = config_.loops.detector.walls;
}

void Mapper::describe(std::size_t k) {
  if (!config_.loops.enabled) return;
  const auto t0 = Clock::now();
  loop::LoopDescriptor d = describe_keyframe(keyframes_[k], keyframes_[k].odometry,
                                             odometry_.sensor_height(), config_.loops);
  const double ms = 1e3 * seconds_since(t0);
  if (k < loop_descriptors_.descriptors.size()) {
    loop_descriptors_.descriptors[k] = std::move(d);
    loop_descriptors_.ms[k] = ms;
    return;
  }
  loop_descriptors_.descriptors.push_back(std::move(d));
  loop_descriptors_.ms.push_back(ms);
}

double Mapper::arrive(StreamClock& own, StreamClock& other, double stamp, const char* sensor) {
  const double tol = config_.baro.validation.clock_step_min_s;
  double c = stamp + own.offset;
  if (!std::isfinite(c)) return c;
  ++other.other_since;
  if (std::isfinite(own.last)) {
    const double step = c - own.last;
    // Back from the one before too: not the return from a single stamp ahead.
    const bool back = step < -tol && !(c >= own.before_last);
    // Forward while the other stream, arriving in between, stayed where it was.
    const bool ahead = step > tol && own.other_since > 0 && std::isfinite(other.last) &&
                       std::isfinite(own.other_then) && other.last - own.other_then < tol &&
                       c - other.last > tol;
    if (back || ahead) {
      const double shift = own.last + own.pace - c;
      own.offset += shift;
      c += shift;
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "the %s clock stepped %s %.2f s after its stamp %.2f: its later stamps "
                    "were moved %s to follow on",
                    sensor, back ? "back" : "forward", std::abs(shift), own.last,
                    back ? "forward" : "back");
      clock_events_.push_back(buf);
    } else if (step > 0 && step < tol) {
      own.pace = step;
    }
  }
  own.before_last = own.last;
  own.last = c;
  own.other_then = other.last;
  own.other_since = 0;
  return c;
}

void Mapper::add_scan(const Scan& input) {
  const auto t0 = Clock::now();
  const double stamp = arrive(scan_clock_, pressure_clock_, input.stamp, "LiDAR's");
  Scan moved;
  if (stamp != input.stamp) {
    moved = input;
    moved.stamp = stamp;
  }
  const Scan& scan = stamp != input.stamp ? moved : input;
  if (!scan.points.empty()) {
    std::uint64_t seen = 0;  // bit k: a return in [10k, 10k + 10) deg
    for (std::size_t i = 0; i < scan.points.size(); i += 7) {
      const PointXYZIRT& p = scan.points[i];
      const double deg = std::atan2(p.y, p.x) * 180 / M_PI + 180;
      if (std::isfinite(deg)) seen |= 1ull << std::clamp(static_cast<int>(deg / 10), 0, 35);
    }
    azimuth_sectors_.push_back(__builtin_popcountll(seen));
  }
  cues_.add(scan);
  const odometry::OdometryStep step = odometry_.process(scan);
  if (step.frame_levelled) {
    // The odometry levelled its frame only now: what came before turns with it.
    const Eigen::Matrix3d R = step.reframed.linear();
    for (ScanRecord& r : scans_) {
      r.odometry = step.reframed * r.odometry;
      r.information = R * r.information * R.transpose();
    }
    for (KeyframeRecord& k : keyframes_) {
      k.odometry = step.reframed * k.odometry;
      k.wall_angle = std::numeric_limits<double>::quiet_NaN();  // seen in the old frame
    }
    for (std::size_t k = 0; k < loop_descriptors_.descriptors.size(); ++k) describe(k);
  }
  if (step.accepted) {
    ScanRecord r;
    r.stamp = step.pose.stamp;
    r.odometry = step.pose.isometry();
    r.information = step.translation_information;
    r.enclosed = step.enclosed;
    r.failed = step.quality.failed;
    if (step.enclosed) r.has_footprint = car_footprint(scan, config_.car_max_range_m, &r.footprint);
    scans_.push_back(r);
    for (odometry::Keyframe& k : odometry_.take_keyframes()) {
      KeyframeRecord record{k.stamp, k.pose, scans_.size() - 1,
                            downsample(k.scan, config_.keyframe_voxel_m)};
      const WallDirection wall =
          wall_direction(odometry_.local_map(), k.pose.translation(), config_.walls);
      if (wall.valid) record.wall_angle = wall.angle_rad;
      record.height_above_floor = floor_below(k.scan, k.pose.linear(), config_.max_ground_ring);
      keyframes_.push_back(std::move(record));
      describe(keyframes_.size() - 1);
    }
  }
  odometry_s_ += seconds_since(t0);
}

void Mapper::add_pressure(const PressureSample& input) {
  PressureSample sample = input;
  sample.stamp = arrive(pressure_clock_, scan_clock_, input.stamp, "barometer's");
  pressure_.push_back(sample);
}

MapResult Mapper::finish(bool use_pressure,
                         const std::optional<Eigen::Isometry3d>& first_pose) const {
  const auto t0 = Clock::now();
  if (scans_.empty() || keyframes_.empty())
    throw InputError("no scan could be used for the map (all empty or invalid)");
  MapResult out;
  MappingSummary& sum = out.summary;
  sum.scans = odometry_.summary().scans;
  sum.skipped_scans = odometry_.summary().skipped;
  sum.keyframes = keyframes_.size();
  sum.pressure_samples = pressure_.size();
  sum.pressure_gaps = count_gaps(pressure_);
  sum.sensor_height_m = sensor_height(keyframes_, odometry_.sensor_height());
  sum.odometry_s = odometry_s_;
  if (use_pressure && pressure_.size() < 2) {
    sum.warnings.push_back("no pressure samples: the map uses the LiDAR alone (no elevator rides)");
    use_pressure = false;
  }
  sum.used_pressure = use_pressure;
  if (sum.pressure_gaps > 0)
    sum.warnings.push_back(std::to_string(sum.pressure_gaps) +
                           " gaps in the pressure stream were bridged");
  sum.warnings.insert(sum.warnings.end(), clock_events_.begin(), clock_events_.end());
  if (!azimuth_sectors_.empty()) {
    std::vector<int> sectors = azimuth_sectors_;
    std::nth_element(sectors.begin(), sectors.begin() + sectors.size() / 2, sectors.end());
    const int coverage = 10 * sectors[sectors.size() / 2];
    if (coverage < config_.min_azimuth_coverage_deg)
      sum.warnings.push_back("the scans' returns cover only " + std::to_string(coverage) +
                             " deg of azimuth (the median scan): the LiDAR is blocked to a "
                             "sector, so the odometry and the map may be off");
  }

  // Floors and transitions.
  std::vector<baro::AltitudeSample> altitudes;
  if (use_pressure) {
    baro::BaroOptions options = config_.baro;
    options.scan_cues = cues_.cues();
    options.scan_cue_config = config_.scan_cues;
    baro::BaroResult baro = baro::process_pressure(pressure_, options);
    const std::vector<std::string> dropped = baro.samples.warnings();
    sum.warnings.insert(sum.warnings.end(), dropped.begin(), dropped.end());
    out.track = std::move(baro.track);
    altitudes = std::move(baro.altitudes);
    remeasure_transitions(out.track, scans_, altitudes, config_.baro.tracker, config_.levels);
  } else {
    altitudes = lidar_altitudes(scans_);
    out.track = lidar_floor_track(altitudes, cues_.cues(), config_);
  }
  out.folder.altitude = altitude_records(altitudes, out.track.floor_per_sample,
                                         use_pressure ? pressure_ : std::vector<PressureSample>{});

  // The graph.
  const std::vector<KeyframePlace> places =
      place_keyframes(keyframes_, out.track, config_.graph.floor_guard_s);
  const Eigen::Isometry3d origin =
      first_pose ? Eigen::Isometry3d(*first_pose * scans_.front().odometry.inverse())
                 : Eigen::Isometry3d::Identity();
  BuiltGraph built = build_graph(keyframes_, scans_, out.track, places, sum.sensor_height_m,
                                 use_pressure, config_.graph, origin);
  sum.optimisation = built.graph.optimize(config_.graph.max_iterations);
  std::optional<std::vector<io::MapLoop>> loop_records;
  if (config_.loops.enabled) {
    std::vector<Eigen::Isometry3d> before(keyframes_.size());
    for (std::size_t k = 0; k < keyframes_.size(); ++k) before[k] = built.graph.pose(k);
    std::map<int, double> level;
    for (const auto& [label, var] : built.floor_variable)
      level[label] = built.graph.floor_altitude(var);
    const LoopFloorLabels floor_of =
        loop_floor_labels(keyframes_, places, out.track, before, level, sum.sensor_height_m,
                          config_.graph.floor_guard_s);
    LoopSearch loops =
        search_loops(keyframes_, loop_descriptors_, floor_of, before, sum.sensor_height_m,
                     config_.baro.tracker.storey_m, config_.loops);
    add_loop_factors(built.graph, loops.accepted, config_.loops);
    if (!loops.accepted.empty())
      sum.optimisation = built.graph.optimize(config_.graph.max_iterations);
    sum.loop_candidates = loops.candidates.size();
    sum.loops_accepted = loops.accepted.size();
    sum.loop_queries = loops.query_ms.size();
    for (const io::MapLoop& l : loops.candidates)
      sum.loops_accepted_by_position += l.accepted && l.source == "position";
    if (!loops.query_ms.empty()) sum.loop_query_ms = median(loops.query_ms);
    loop_records = std::move(loops.candidates);
    out.loop_queried = std::move(loops.queried);
  }
  sum.factors = built.graph.counts();

  std::vector<double> kf_stamps, scan_stamps;
  std::vector<Eigen::Isometry3d> kf_odometry, kf_poses, scan_odometry;
  for (std::size_t k = 0; k < keyframes_.size(); ++k) {
    kf_stamps.push_back(keyframes_[k].stamp);
    kf_odometry.push_back(keyframes_[k].odometry);
    kf_poses.push_back(built.graph.pose(k));
  }
  for (const ScanRecord& s : scans_) {
    scan_stamps.push_back(s.stamp);
    scan_odometry.push_back(s.odometry);
    out.odometry.push_back(StampedPose::from_isometry(s.stamp, s.odometry));
  }
  std::vector<Eigen::Isometry3d> scan_poses =
      graph::corrected_poses(scan_stamps, scan_odometry, kf_stamps, kf_odometry, kf_poses);
  if (use_pressure)
    for (const baro::Transition& t : out.track.transitions)
      if (t.kind == transit::TransitionKind::kElevator)
        ride_heights(t, keyframes_, scan_stamps, altitudes,
                     0.5 * config_.baro.altimeter.max_window_s, scan_poses);

  // Floors' ground levels; keyframes in a transition take the floor nearest their feet.
  std::map<int, double> ground_z;
  for (const auto& [label, var] : built.floor_variable)
    ground_z[label] = built.graph.floor_altitude(var);
  std::vector<int> labels(keyframes_.size());
  std::map<int, std::size_t> keyframes_on;
  for (std::size_t k = 0; k < keyframes_.size(); ++k) {
    labels[k] = places[k].floor;
    if (places[k].on_floor) {
      ++keyframes_on[labels[k]];
      continue;
    }
    const double feet = kf_poses[k].translation().z() - sum.sensor_height_m;
    double best = 1e300;
    for (const auto& [label, z] : ground_z)
      if (std::abs(feet - z) < best) best = std::abs(feet - z), labels[k] = label;
  }

  io::MapFolder& f = out.folder;
  f.loops = std::move(loop_records);
  AssembledClouds clouds =
      assemble_clouds(keyframes_, kf_poses, labels, config_.map_voxel_m, config_.max_ground_ring);
  f.map = std::move(clouds.map);
  f.ground = std::move(clouds.ground);
  for (std::size_t s = 0; s < scans_.size(); ++s)
    f.trajectory.push_back(StampedPose::from_isometry(scans_[s].stamp, scan_poses[s]));
  for (std::size_t k = 0; k < keyframes_.size(); ++k)
    f.keyframes.push_back(StampedPose::from_isometry(kf_stamps[k], kf_poses[k]));

  const int start = out.track.start_floor;
  const double start_z = ground_z.count(start) ? ground_z.at(start) : 0.0;
  for (const auto& [label, z] : ground_z) {
    const GroundPlane plane = fit_floor_plane(f.ground, label, z);
    f.floors.push_back({label, z - start_z, z, keyframes_on[label], plane.tilt_deg});
  }

  std::vector<RideObservation> rides;
  int stairs = 0;
  for (const baro::Transition& t : out.track.transitions) {
    const bool known = ground_z.count(t.from_floor) && ground_z.count(t.to_floor);
    const double dz = known ? ground_z.at(t.to_floor) - ground_z.at(t.from_floor) : t.dz_m;
    f.transitions.push_back({t.t_start, t.t_end, t.from_floor, t.to_floor, dz, to_string(t.kind)});
    if (t.kind == transit::TransitionKind::kElevator)
      rides.push_back(observe_ride(t, scans_, scan_poses));
    else
      f.stairs.push_back(stairs_object(t, scan_stamps, scan_poses, stairs++));
  }
  f.elevators = group_elevators(rides, ground_z, config_.same_shaft_m);
  for (io::MapElevator& e : f.elevators) find_floors_served(e, ground_z, f.map);
  for (const io::MapElevator& e : f.elevators) {
    std::vector<Eigen::Vector2d> doors;
    for (const RideObservation& r : rides)
      if ((r.centre - Eigen::Vector2d(e.x, e.y)).norm() <= config_.same_shaft_m)
        doors.insert(doors.end(), r.doors.begin(), r.doors.end());
    for (const io::MapPoint& p :
         shaft_column(e, doors, ground_z, config_.map_voxel_m, config_.shaft_column_height_m))
      f.map.push_back(p);
  }

  sum.map_points = f.map.size();
  sum.ground_points = f.ground.size();
  sum.floors = f.floors.size();
  sum.transitions = f.transitions.size();
  sum.elevators = f.elevators.size();
  sum.stairs = f.stairs.size();
  sum.finish_s = seconds_since(t0);
  return out;
}

}  // namespace munes::mapping
