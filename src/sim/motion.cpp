#include "munes/sim/motion.hpp"

#include <algorithm>
#include <cmath>

namespace munes::sim {

namespace {

double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a < -M_PI) a += 2 * M_PI;
  return a;
}

/// Distance covered after time tau of a trapezoidal move of length d.
double trapezoid_position(double d, double v, double a, double tau) {
  const double ta = v / a;
  if (d <= v * ta) {  // triangular profile
    const double th = std::sqrt(d / a);
    if (tau <= th) return 0.5 * a * tau * tau;
    const double tr = std::max(0.0, 2 * th - tau);
    return d - 0.5 * a * tr * tr;
  }
  const double tc = (d - v * ta) / v;
  if (tau <= ta) return 0.5 * a * tau * tau;
  if (tau <= ta + tc) return 0.5 * v * ta + v * (tau - ta);
  const double tr = std::max(0.0, 2 * ta + tc - tau);
  return d - 0.5 * a * tr * tr;
}

}  // namespace

// ------------------------------------------------------------ elevator timeline

double ElevatorTimeline::travel_time(double d) const {
  const double ta = speed_ / accel_;
  if (d <= speed_ * ta) return 2 * std::sqrt(d / accel_);
  return 2 * ta + (d - speed_ * ta) / speed_;
}

double ElevatorTimeline::move(double t0, double z) {
  const double d = std::abs(z - idle_z_);
  if (d < 1e-9) return t0;
  const double t1 = t0 + travel_time(d);
  moves_.push_back({t0, t1, idle_z_, z});
  idle_z_ = z;
  return t1;
}

void ElevatorTimeline::doors(double t0, double duration, bool open) {
  doors_.push_back({t0, t0 + duration, open});
}

double ElevatorTimeline::car_z(double t) const {
  double z = moves_.empty() ? idle_z_ : moves_.front().z0;
  for (const Move& m : moves_) {
    if (t < m.t0) break;
    if (t >= m.t1) {
      z = m.z1;
      continue;
    }
    const double d = std::abs(m.z1 - m.z0);
    const double s = trapezoid_position(d, speed_, accel_, t - m.t0);
    return m.z0 + (m.z1 > m.z0 ? s : -s);
  }
  return z;
}

double ElevatorTimeline::door_open(double t) const {
  double open = 0;
  for (const Door& d : doors_) {
    if (t < d.t0) break;
    const double f = std::clamp((t - d.t0) / (d.t1 - d.t0), 0.0, 1.0);
    open = d.open ? f : 1 - f;
  }
  return open;
}

void elevator_boxes_at(const BuildingSpec& spec, const BuildingGeometry& geo,
                       const std::vector<ElevatorTimeline>& timelines, double t,
                       DynamicBoxes& out) {
  for (size_t i = 0; i < geo.elevators.size() && i < timelines.size(); ++i) {
    const ElevatorLayout& e = geo.elevators[i];
    const double z = timelines[i].car_z(t);
    const double open = timelines[i].door_open(t);
    e.car_boxes(z, open, out.boxes);
    for (int f : e.floors) {
      const double fz = spec.floor_z(f);
      out.boxes.push_back(e.landing_door(fz, std::abs(z - fz) < 1e-3 ? open : 0.0));
    }
  }
}

// ------------------------------------------------------------ motion builder

MotionBuilder::MotionBuilder(const BuildingSpec& spec, const BuildingGeometry& geometry,
                             MotionConfig config, int start_floor, const Eigen::Vector2d& start_xy,
                             double start_yaw)
    : spec_(spec),
      geo_(geometry),
      cfg_(config),
      floor_(start_floor),
      xy_(start_xy),
      z_(spec.floor_z(start_floor)),
      yaw_(start_yaw) {
  for (const ElevatorLayout& e : geo_.elevators)
    elevators_.emplace_back(spec_.floor_z(e.spec->initial_floor), e.spec->speed,
                            e.spec->acceleration);
  emit(0.0, {xy_.x(), xy_.y(), z_}, yaw_);
  begin_segment({"floor", floor_, 0, 0, "", 0.0, 0.0});
}

const FloorGrid& MotionBuilder::grid(int floor) {
  auto& g = grids_[floor];
  if (!g) g = std::make_unique<FloorGrid>(spec_, geo_, floor, 0.1, cfg_.robot_radius);
  return *g;
}

void MotionBuilder::emit(double t, const Eigen::Vector3d& p, double yaw, double pitch,
                         double roll) {
  StampedPose s;
  s.stamp = t;
  s.position = p;
  s.orientation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  if (!poses_.empty() && t <= poses_.back().stamp) {
    if (t < poses_.back().stamp - 1e-9) return;
    poses_.back() = s;
    return;
  }
  poses_.push_back(s);
}

void MotionBuilder::begin_segment(const MotionSegment& s) {
  if (!segments_.empty()) segments_.back().t_end = t_;
  MotionSegment seg = s;
  seg.t_start = t_;
  seg.t_end = t_;
  segments_.push_back(seg);
}

void MotionBuilder::finish() {
  if (!segments_.empty()) segments_.back().t_end = t_;
}

void MotionBuilder::pause(double seconds) {
  t_ += std::max(0.0, seconds);
  emit(t_, {xy_.x(), xy_.y(), z_}, yaw_);
}

void MotionBuilder::turn_to(double yaw) {
  const double delta = wrap(yaw - yaw_);
  if (std::abs(delta) < 1e-3) return;
  // Smooth (cosine) profile at up to turn_rate.
  const double duration = std::max(0.5, 1.5 * std::abs(delta) / cfg_.turn_rate);
  const int n = std::max(2, static_cast<int>(duration / 0.02));
  const double y0 = yaw_;
  for (int k = 1; k <= n; ++k) {
    const double s = 0.5 - 0.5 * std::cos(M_PI * k / n);
    emit(t_ + duration * k / n, {xy_.x(), xy_.y(), z_}, y0 + delta * s);
  }
  t_ += duration;
  yaw_ = wrap(y0 + delta);
}

void MotionBuilder::follow(const std::vector<Eigen::Vector3d>& raw, double speed, bool stairs,
                           bool keep_heading) {
  if (raw.size() < 2) return;
  // Split at sharp turns (> 120 deg): the robot stops and turns in place.
  std::vector<std::vector<Eigen::Vector3d>> pieces{{raw.front()}};
  for (size_t i = 1; i < raw.size(); ++i) {
    if ((raw[i] - pieces.back().back()).head<2>().norm() < 1e-6 &&
        std::abs(raw[i].z() - pieces.back().back().z()) < 1e-6)
      continue;
    pieces.back().push_back(raw[i]);
    if (i + 1 < raw.size()) {
      const Eigen::Vector2d a = (raw[i] - raw[i - 1]).head<2>().normalized();
      const Eigen::Vector2d b = (raw[i + 1] - raw[i]).head<2>().normalized();
      if (a.dot(b) < std::cos(120.0 * M_PI / 180)) pieces.push_back({raw[i]});
    }
  }
  for (const auto& path : pieces) {
    if (path.size() < 2) continue;
    // 1. Rounded corners, sampled every ds along the curve.
    const double ds = 0.02;
    std::vector<Eigen::Vector3d> pts{path.front()};
    auto line_to = [&](const Eigen::Vector3d& q) {
      const Eigen::Vector3d p = pts.back();
      const double len = (q - p).head<2>().norm();
      const int n = std::max(1, static_cast<int>(std::ceil(len / ds)));
      for (int k = 1; k <= n; ++k) pts.push_back(p + (q - p) * (static_cast<double>(k) / n));
    };
    for (size_t i = 1; i + 1 < path.size(); ++i) {
      const Eigen::Vector3d& p = path[i];
      const Eigen::Vector2d a = (p - path[i - 1]).head<2>();
      const Eigen::Vector2d b = (path[i + 1] - p).head<2>();
      const double la = a.norm(), lb = b.norm();
      const double cos_t = std::clamp(a.dot(b) / (la * lb), -1.0, 1.0);
      const double theta = std::acos(cos_t);
      if (theta < 1e-3) {
        line_to(p);
        continue;
      }
      const double tl = std::min({cfg_.corner_radius * std::tan(theta / 2), 0.45 * la, 0.45 * lb});
      const Eigen::Vector2d ua = a / la, ub = b / lb;
      const Eigen::Vector2d p_in = p.head<2>() - ua * tl, p_out = p.head<2>() + ub * tl;
      line_to({p_in.x(), p_in.y(), p.z()});
      // Quadratic Bezier through the corner: tangent continuous.
      const double arc = 2 * tl;
      const int n = std::max(2, static_cast<int>(std::ceil(arc / ds)));
      for (int k = 1; k <= n; ++k) {
        const double s = static_cast<double>(k) / n;
        const Eigen::Vector2d q =
            (1 - s) * (1 - s) * p_in + 2 * s * (1 - s) * p.head<2>() + s * s * p_out;
        pts.push_back({q.x(), q.y(), p.z()});
      }
    }
    line_to(path.back());
    // z along flights follows the original polyline's grade (corners are on
    // flat landings, so z is only interpolated on straight parts).
    const size_t n = pts.size();
    std::vector<double> s(n, 0), heading(n, 0), vmax(n, speed);
    for (size_t i = 1; i < n; ++i) s[i] = s[i - 1] + (pts[i] - pts[i - 1]).head<2>().norm();
    for (size_t i = 0; i < n; ++i) {
      const size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : n - 1;
      const Eigen::Vector2d d = (pts[b] - pts[a]).head<2>();
      heading[i] = d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : (i ? heading[i - 1] : yaw_);
    }
    for (size_t i = 1; i + 1 < n; ++i) {
      const double dk =
          std::abs(wrap(heading[i + 1] - heading[i - 1])) / std::max(1e-6, s[i + 1] - s[i - 1]);
      if (dk > 1e-6) vmax[i] = std::min(vmax[i], std::sqrt(cfg_.lateral_accel / dk));
    }
    // 2. Speed profile: accelerate from rest, brake to rest.
    std::vector<double> v(n, 0);
    for (size_t i = 1; i < n; ++i)
      v[i] = std::min(vmax[i],
                      std::sqrt(v[i - 1] * v[i - 1] + 2 * cfg_.walk_accel * (s[i] - s[i - 1])));
    v[n - 1] = 0;
    for (size_t i = n - 1; i-- > 0;)
      v[i] =
          std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2 * cfg_.walk_accel * (s[i + 1] - s[i])));
    // 3. Face the way to go first.
    if (!keep_heading) turn_to(heading[0]);
    const double yaw_offset = keep_heading ? wrap(yaw_ - heading[0]) : 0.0;
    // 4. Stairs: pitch with the slope, bounce per step.
    std::vector<double> pitch(n, 0), bounce(n, 0);
    if (stairs) {
      for (size_t i = 0; i < n; ++i) {
        const size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : n - 1;
        const double dh = std::max(1e-6, s[b] - s[a]);
        pitch[i] = -std::atan((pts[b].z() - pts[a].z()) / dh) * cfg_.stair_pitch_factor;
      }
      // Smooth pitch over +-0.3 m of path so the body eases into the flight;
      // beyond the piece's ends lies the flat landing (pitch 0).
      std::vector<double> sm(n, 0);
      const int w = static_cast<int>(0.3 / ds);
      for (size_t i = 0; i < n; ++i) {
        double acc = 0;
        for (int k = -w; k <= w; ++k) {
          const long j = static_cast<long>(i) + k;
          if (j >= 0 && j < static_cast<long>(n)) acc += pitch[j];
        }
        sm[i] = acc / (2 * w + 1);
      }
      pitch = sm;
      double rise = 0;
      for (const StairwellLayout& sw : geo_.stairwells)
        rise = sw.rise;  // all stairs share rises closely
      if (rise > 0) {
        for (size_t i = 0; i < n; ++i) {
          const double phase =
              (pts[i].z() - std::floor(pts[i].z() / spec_.floor_height) * spec_.floor_height) /
              rise;
          bounce[i] = cfg_.step_bounce * (0.5 - 0.5 * std::cos(2 * M_PI * phase));
          pitch[i] += cfg_.step_pitch_deg * M_PI / 180 * std::sin(2 * M_PI * phase);
        }
      }
      // The robot starts and stops at rest on a landing, level: pitch and
      // bounce fade out over the last 0.3 m of path (setting only the end
      // samples to 0 snapped the body 17 deg upright in one sample, which
      // moved a sensor 0.7 m above the feet 0.2 m while the robot stood).
      for (size_t i = 0; i < n; ++i) {
        const double fade = std::clamp(std::min(s[i], s[n - 1] - s[i]) / 0.3, 0.0, 1.0);
        pitch[i] *= fade;
        bounce[i] *= fade;
      }
    }
    // 5. Time stamps.
    double t = t_;
    for (size_t i = 1; i < n; ++i) {
      const double dsi = s[i] - s[i - 1];
      const double vm = std::max(0.5 * (v[i] + v[i - 1]), 0.02);
      t += dsi / vm;
      emit(t, {pts[i].x(), pts[i].y(), pts[i].z() + bounce[i]}, wrap(heading[i] + yaw_offset),
           pitch[i]);
    }
    t_ = t;
    xy_ = path.back().head<2>();
    z_ = path.back().z();
    yaw_ = wrap(heading[n - 1] + yaw_offset);
  }
}

bool MotionBuilder::walk_to(const Eigen::Vector2d& goal) {
  const FloorGrid& g = grid(floor_);
  auto route = g.plan(xy_, goal);
  if (!route) return false;
  std::vector<Eigen::Vector3d> path;
  for (const auto& p : *route) path.push_back({p.x(), p.y(), z_});
  follow(path, cfg_.walk_speed, false);
  return true;
}

bool MotionBuilder::take_stairs(size_t index, int to_floor) {
  const StairwellLayout& s = geo_.stairwells.at(index);
  const auto has = [&](int f) {
    return std::find(s.floors.begin(), s.floors.end(), f) != s.floors.end();
  };
  if (std::abs(to_floor - floor_) != 1 || !has(floor_) || !has(to_floor)) return false;
  const Eigen::Vector2d outside = s.outside_door(0.9);
  if (!walk_to(outside)) return false;
  door_events_.push_back(t_);
  const int from = floor_;
  begin_segment({"stairs", 0, from, to_floor, s.spec->name, 0, 0});
  std::vector<Eigen::Vector3d> path{{outside.x(), outside.y(), spec_.floor_z(from)}};
  for (const auto& p : s.walking_path(from, to_floor, spec_.floor_height)) path.push_back(p);
  path.push_back({outside.x(), outside.y(), spec_.floor_z(to_floor)});
  // Flat parts at walking pace, flights slower: follow in pieces.
  std::vector<Eigen::Vector3d> piece{path.front()};
  bool piece_sloped = false;
  for (size_t i = 1; i < path.size(); ++i) {
    const bool sloped = std::abs(path[i].z() - path[i - 1].z()) > 1e-6;
    if (sloped != piece_sloped && piece.size() > 1) {
      follow(piece, piece_sloped ? cfg_.stairs_speed : 0.6, true);
      piece = {piece.back()};
    }
    piece_sloped = sloped;
    piece.push_back(path[i]);
  }
  follow(piece, piece_sloped ? cfg_.stairs_speed : 0.6, true);
  floor_ = to_floor;
  z_ = spec_.floor_z(to_floor);
  door_events_.push_back(t_);
  begin_segment({"floor", floor_, 0, 0, "", 0, 0});
  return true;
}

bool MotionBuilder::ride_elevator(size_t index, int to_floor) {
  const ElevatorLayout& e = geo_.elevators.at(index);
  ElevatorTimeline& tl = elevators_.at(index);
  const auto has = [&](int f) {
    return std::find(e.floors.begin(), e.floors.end(), f) != e.floors.end();
  };
  if (to_floor == floor_ || !has(floor_) || !has(to_floor)) return false;
  const Eigen::Vector2d outside = e.outside_door(1.2);
  if (!walk_to(outside)) return false;
  const double facing_door = std::atan2(-e.door_normal.y(), -e.door_normal.x());
  turn_to(facing_door);
  const double door_time = e.spec->door_time;
  // Call the car; it comes (if elsewhere) and opens.
  const double arrive = tl.move(t_ + 1.0, spec_.floor_z(floor_));
  tl.doors(arrive, door_time, true);
  door_events_.push_back(arrive);
  pause(arrive + door_time + 0.5 - t_);
  // Walk in, turn round to face the doors.
  begin_segment({"elevator", 0, floor_, to_floor, e.spec->name, 0, 0});
  const Eigen::Vector2d c = e.car.center();
  follow({{outside.x(), outside.y(), z_}, {c.x(), c.y(), z_}}, cfg_.car_walk_speed, false);
  turn_to(std::atan2(e.door_normal.y(), e.door_normal.x()));
  pause(1.0);
  tl.doors(t_, door_time, false);
  door_events_.push_back(t_);
  pause(door_time + 0.5);
  // Ride: the robot moves with the car.
  const double z_from = z_, z_to = spec_.floor_z(to_floor);
  const double t_depart = t_;
  const double t_arrive = tl.move(t_depart, z_to);
  for (double t = t_depart; t < t_arrive; t += 0.02) emit(t, {xy_.x(), xy_.y(), tl.car_z(t)}, yaw_);
  t_ = t_arrive;
  z_ = z_to;
  emit(t_, {xy_.x(), xy_.y(), z_}, yaw_);
  (void)z_from;
  pause(0.8);
  tl.doors(t_, door_time, true);
  door_events_.push_back(t_);
  pause(door_time + 0.3);
  floor_ = to_floor;
  const Eigen::Vector2d out = e.outside_door(1.2);
  follow({{xy_.x(), xy_.y(), z_}, {out.x(), out.y(), z_}}, cfg_.car_walk_speed, false);
  begin_segment({"floor", floor_, 0, 0, "", 0, 0});
  tl.doors(t_ + 1.0, door_time, false);
  door_events_.push_back(t_ + 1.0);
  return true;
}

}  // namespace munes::sim
