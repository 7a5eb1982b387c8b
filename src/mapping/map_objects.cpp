#include "munes/mapping/map_objects.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "munes/core/statistics.hpp"

namespace munes::mapping {
namespace {

// A rectangle's yaw folded into [0, pi/2): its sides are the same either way.
double folded(double yaw) {
  const double q = M_PI / 2;
  return yaw - q * std::floor(yaw / q);
}

// The car's door side: the side of the footprint (yaw_deg and its right
// angles) most of the directions the robot left or entered by are nearest
// to (a robot may turn before it is 4 s out); sides with as many votes,
// for a car with doors on two sides [deg].
std::vector<double> door_sides(const std::vector<const RideObservation*>& rides, double yaw_deg) {
  int votes[4] = {0, 0, 0, 0};
  for (const RideObservation* r : rides)
    for (const Eigen::Vector2d& d : r->doors) {
      const double turn = std::atan2(d.y(), d.x()) * 180 / M_PI - yaw_deg;
      ++votes[((static_cast<int>(std::lround(turn / 90)) % 4) + 4) % 4];
    }
  std::vector<double> out;
  const int most = *std::max_element(votes, votes + 4);
  for (int q = 0; q < 4; ++q)
    if (most > 0 && votes[q] == most) out.push_back(std::remainder(yaw_deg + 90.0 * q, 360.0));
  return out;
}

}  // namespace

RideObservation observe_ride(const baro::Transition& ride, const std::vector<ScanRecord>& scans,
                             const std::vector<Eigen::Isometry3d>& poses) {
  RideObservation o;
  o.ride = {ride.t_start, ride.t_end, ride.from_floor, ride.to_floor};
  std::vector<double> cx, cy, w, d, yaw;
  double yaw_ref = 0;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    if (scans[s].stamp < ride.t_start || scans[s].stamp > ride.t_end) continue;
    if (!scans[s].has_footprint) continue;
    const CarFootprint& f = scans[s].footprint;
    const Eigen::Vector3d c = poses[s] * Eigen::Vector3d(f.centre.x(), f.centre.y(), 0);
    double y = folded(f.yaw + yaw_of(poses[s]));
    // Keep the yaws near the first so that the median does not straddle the fold.
    if (cx.empty()) yaw_ref = y;
    double wi = f.width_m, di = f.depth_m;
    if (y - yaw_ref > M_PI / 4) y -= M_PI / 2, std::swap(wi, di);
    if (yaw_ref - y > M_PI / 4) y += M_PI / 2, std::swap(wi, di);
    cx.push_back(c.x()), cy.push_back(c.y()), w.push_back(wi), d.push_back(di), yaw.push_back(y);
  }
  if (!cx.empty()) {
    o.centre = {median(cx), median(cy)};
    o.width_m = median(w), o.depth_m = median(d), o.yaw = median(yaw);
  } else {
    // No scan saw the walls: the robot's own position in the middle of the ride.
    const double mid = 0.5 * (ride.t_motion_start + ride.t_motion_end);
    std::size_t best = 0;
    for (std::size_t s = 0; s < scans.size(); ++s)
      if (std::abs(scans[s].stamp - mid) < std::abs(scans[best].stamp - mid)) best = s;
    if (!poses.empty()) o.centre = poses[best].translation().head<2>();
  }
  // The doors: where the robot crossed out of the car's footprint, the last
  // time before the ride and the first after it (farther on it may turn).
  const double leave = (o.width_m > 0 ? 0.5 * std::hypot(o.width_m, o.depth_m) : 1.0) + 0.3;
  auto outside = [&](std::size_t s) {
    return (poses[s].translation().head<2>() - o.centre).norm() > leave;
  };
  std::optional<std::size_t> before, after;
  for (std::size_t s = 0; s < scans.size() && s < poses.size(); ++s) {
    if (scans[s].stamp < ride.t_start && outside(s)) before = s;
    if (scans[s].stamp > ride.t_end && outside(s) && !after) after = s;
  }
  for (const auto& s : {before, after})
    if (s) o.doors.push_back((poses[*s].translation().head<2>() - o.centre).normalized());
  return o;
}

std::vector<io::MapElevator> group_elevators(const std::vector<RideObservation>& rides,
                                             const std::map<int, double>& ground_z,
                                             double same_shaft_m) {
  std::vector<std::vector<const RideObservation*>> groups;
  for (const RideObservation& r : rides) {
    auto near = std::find_if(groups.begin(), groups.end(), [&](const auto& g) {
      return (g.front()->centre - r.centre).norm() <= same_shaft_m;
    });
    if (near == groups.end())
      groups.push_back({&r});
    else
      near->push_back(&r);
  }
  std::vector<io::MapElevator> out;
  for (const auto& g : groups) {
    io::MapElevator e;
    e.id = "E" + std::to_string(out.size());
    std::vector<double> x, y, w, d, yaw;
    std::set<int> floors;
    for (const RideObservation* r : g) {
      x.push_back(r->centre.x()), y.push_back(r->centre.y());
      if (r->width_m > 0) w.push_back(r->width_m), d.push_back(r->depth_m), yaw.push_back(r->yaw);
      floors.insert(r->ride.from_floor), floors.insert(r->ride.to_floor);
      e.rides.push_back(r->ride);
    }
    e.x = median(x), e.y = median(y);
    if (!w.empty())
      e.width_m = median(w), e.depth_m = median(d), e.yaw_deg = median(yaw) * 180 / M_PI;
    e.door_yaw_deg = door_sides(g, e.yaw_deg);
    for (int f : floors) {
      const auto z = ground_z.find(f);
      if (z == ground_z.end()) continue;
      e.floors_served.push_back(f);
      e.floor_z.push_back(z->second);
    }
    if (e.floor_z.empty()) continue;
    e.z_min = *std::min_element(e.floor_z.begin(), e.floor_z.end());
    e.z_max = *std::max_element(e.floor_z.begin(), e.floor_z.end());
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<io::MapPoint> shaft_column(const io::MapElevator& e,
                                       const std::vector<Eigen::Vector2d>& doors,
                                       const std::map<int, double>& ground_z, double spacing_m,
                                       double height_m) {
  std::vector<io::MapPoint> out;
  if (!(e.width_m > 0) || !(e.depth_m > 0) || e.floor_z.empty()) return out;
  const double yaw = e.yaw_deg * M_PI / 180;
  const Eigen::Vector2d u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x());
  const Eigen::Vector2d c(e.x, e.y);
  // Faces: +u, -u, +v, -v at half width / depth; a door face is open.
  struct Face {
    Eigen::Vector2d normal, along;
    double offset, half_length;
  };
  const Face faces[4] = {{u, v, e.width_m / 2, e.depth_m / 2},
                         {-u, v, e.width_m / 2, e.depth_m / 2},
                         {v, u, e.depth_m / 2, e.width_m / 2},
                         {-v, u, e.depth_m / 2, e.width_m / 2}};
  const double z0 = e.z_min, z1 = e.z_max + height_m;
  for (const Face& f : faces) {
    const bool door = std::any_of(doors.begin(), doors.end(), [&](const Eigen::Vector2d& d) {
      return d.dot(f.normal) > std::cos(M_PI / 4);
    });
    if (door) continue;
    for (double a = -f.half_length; a <= f.half_length + 1e-9; a += spacing_m)
      for (double z = z0; z <= z1 + 1e-9; z += spacing_m) {
        const Eigen::Vector2d p = c + f.offset * f.normal + a * f.along;
        // The floor label of the storey the point stands in.
        int label = e.floors_served.front();
        for (const auto& [floor, gz] : ground_z)
          if (gz <= z + 1e-9) label = floor;
        out.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(z),
                       0.f, 0xFFFF, label});
      }
  }
  return out;
}

io::MapStairs stairs_object(const baro::Transition& t, const std::vector<double>& stamps,
                            const std::vector<Eigen::Isometry3d>& poses, int number) {
  io::MapStairs s;
  s.id = "S" + std::to_string(number);
  s.from_floor = t.from_floor, s.to_floor = t.to_floor;
  s.t_start = t.t_start, s.t_end = t.t_end;
  s.x_min = s.y_min = 1e300, s.x_max = s.y_max = -1e300;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    if (stamps[i] < t.t_start || stamps[i] > t.t_end) continue;
    const Eigen::Vector3d p = poses[i].translation();
    s.x_min = std::min(s.x_min, p.x()), s.x_max = std::max(s.x_max, p.x());
    s.y_min = std::min(s.y_min, p.y()), s.y_max = std::max(s.y_max, p.y());
  }
  if (s.x_min > s.x_max) s.x_min = s.x_max = s.y_min = s.y_max = 0;
  return s;
}

}  // namespace munes::mapping
