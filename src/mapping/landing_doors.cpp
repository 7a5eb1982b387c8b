#include "munes/mapping/landing_doors.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace munes::mapping {
namespace {

// The car's half extent along the unit direction `n` (its footprint is a
// rectangle of width along the yaw, depth across).
double half_extent(const io::MapElevator& e, const Eigen::Vector2d& n) {
  const double yaw = e.yaw_deg * M_PI / 180;
  const Eigen::Vector2d u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x());
  return std::abs(n.dot(u)) * e.width_m / 2 + std::abs(n.dot(v)) * e.depth_m / 2;
}

// The middle of the densest run of sorted values within `width` of each other.
double densest(const std::vector<float>& sorted, double width) {
  std::size_t best_begin = 0, best_end = 1;
  for (std::size_t begin = 0, end = 0; begin < sorted.size(); ++begin) {
    while (end < sorted.size() && sorted[end] - sorted[begin] <= width) ++end;
    if (end - begin > best_end - best_begin) best_begin = begin, best_end = end;
  }
  return sorted[(best_begin + best_end - 1) / 2];
}

// One column of the wall: where its surface lies.
enum class Column { kUnseen, kWall, kBehind, kInFront };

}  // namespace

std::string landing_evidence(const io::MapElevator& e, const Eigen::Vector2d& door, double ground_z,
                             const std::vector<io::MapPoint>& points, const LandingDoorRule& r) {
  if (!(e.width_m > 0) || !(e.depth_m > 0)) return "not_seen";  // no footprint to look at
  const Eigen::Vector2d n = door.normalized(), t(-n.y(), n.x()), c(e.x, e.y);
  // From just beyond the car's own wall (the car may have passed this floor
  // while the map's scans were taken inside it) out to the landing.
  constexpr double kCarWallM = 0.1;
  const double near = half_extent(e, n) + kCarWallM, far = half_extent(e, n) + r.depth_m;
  const double half_span = half_extent(e, t) + r.margin_m;
  const int bins = std::max(1, static_cast<int>(std::ceil(2 * half_span / r.bin_m)));
  std::vector<std::vector<float>> depths(static_cast<std::size_t>(bins));
  for (const io::MapPoint& p : points) {
    if (p.z < ground_z + r.band_low_m || p.z > ground_z + r.band_high_m) continue;
    const Eigen::Vector2d q = Eigen::Vector2d(p.x, p.y) - c;
    const double d = q.dot(n), a = q.dot(t) + half_span;
    if (d < near || d > far || a < 0 || a >= 2 * half_span) continue;
    depths[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>(a / r.bin_m)))].push_back(
        static_cast<float>(d));
  }
  // Each column's surface: its densest depth (the face seen from the
  // landing outnumbers what the scans inside the shaft saw of its back).
  std::vector<double> surface(static_cast<std::size_t>(bins), NAN);
  std::vector<double> seen;
  for (int b = 0; b < bins; ++b) {
    auto& ds = depths[static_cast<std::size_t>(b)];
    if (static_cast<int>(ds.size()) < r.min_points_per_bin) continue;
    std::sort(ds.begin(), ds.end());
    surface[static_cast<std::size_t>(b)] = densest(ds, r.recess_m);
    seen.push_back(surface[static_cast<std::size_t>(b)]);
  }
  if (seen.size() < r.min_seen_share * bins) return "not_seen";
  // The wall's face: the median column (a door is narrower than the car plus margins).
  std::nth_element(seen.begin(), seen.begin() + seen.size() / 2, seen.end());
  const double face = seen[seen.size() / 2];
  std::vector<Column> columns(static_cast<std::size_t>(bins), Column::kUnseen);
  for (int b = 0; b < bins; ++b) {
    const double d = surface[static_cast<std::size_t>(b)];
    if (std::isnan(d)) continue;
    // Depths grow away from the car: behind the face is toward the shaft.
    columns[static_cast<std::size_t>(b)] = d < face - r.recess_m   ? Column::kBehind
                                           : d > face + r.recess_m ? Column::kInFront
                                                                   : Column::kWall;
  }
  // A door: a run of columns set back or unseen, at least a door wide, with
  // the wall's face on both sides of it. Seen askew, the reveal hides part
  // or all of a recess, and through an open door the rays go on into the
  // car; the face of a wall without doors shows across its whole width.
  const int min_run = static_cast<int>(std::ceil(r.min_door_width_m / r.bin_m - 1e-9));
  for (int b = 0; b < bins;) {
    if (columns[b] != Column::kBehind && columns[b] != Column::kUnseen) {
      ++b;
      continue;
    }
    int end = b;
    while (end < bins && (columns[end] == Column::kBehind || columns[end] == Column::kUnseen))
      ++end;
    const bool walled =
        b > 0 && end < bins && columns[b - 1] == Column::kWall && columns[end] == Column::kWall;
    if (walled && end - b >= min_run) return "doors";
    b = end;
  }
  return "no_doors";
}

void find_floors_served(io::MapElevator& e, const std::map<int, double>& ground_z,
                        const std::vector<io::MapPoint>& points, const LandingDoorRule& rule) {
  std::set<int> ridden;
  for (const io::MapRide& ride : e.rides)
    ridden.insert(ride.from_floor), ridden.insert(ride.to_floor);
  e.floors.clear();
  for (const auto& [floor, z] : ground_z) {
    std::string evidence = ridden.count(floor) ? "ride" : "not_seen";
    for (std::size_t k = 0; k < e.door_yaw_deg.size() && evidence != "ride"; ++k) {
      const double yaw = e.door_yaw_deg[k] * M_PI / 180;
      const std::string seen = landing_evidence(e, {std::cos(yaw), std::sin(yaw)}, z, points, rule);
      if (seen == "doors" || evidence == "not_seen") evidence = seen;
      if (evidence == "doors") break;
    }
    e.floors.push_back({floor, z, evidence});
  }
  e.floors_served.clear(), e.floor_z.clear();
  for (const io::MapElevatorFloor& f : e.floors)
    if (f.served()) e.floors_served.push_back(f.floor), e.floor_z.push_back(f.ground_z);
  if (e.floor_z.empty()) return;
  e.z_min = *std::min_element(e.floor_z.begin(), e.floor_z.end());
  e.z_max = *std::max_element(e.floor_z.begin(), e.floor_z.end());
}

}  // namespace munes::mapping
