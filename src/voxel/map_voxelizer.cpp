#include "munes/voxel/map_voxelizer.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "munes/core/error.hpp"
#include "munes/core/statistics.hpp"

namespace munes::voxel {
namespace {

struct Level {
  int label = 0;
  double z = 0;  // map frame [m]
  int zi = 0;    // voxel z index
};

// Point counts per voxel index.
class IndexCounter {
 public:
  void add(VoxelIndex v, int n = 1) {
    const int id = ids_.find(v);
    if (id >= 0) {
      counts_[id] += n;
      return;
    }
    ids_.insert(v, static_cast<std::int32_t>(keys_.size()));
    keys_.push_back(v);
    counts_.push_back(n);
  }
  int count(VoxelIndex v) const {
    const int id = ids_.find(v);
    return id < 0 ? 0 : counts_[id];
  }
  const std::vector<VoxelIndex>& keys() const { return keys_; }

 private:
  VoxelHashMap ids_;
  std::vector<VoxelIndex> keys_;
  std::vector<int> counts_;
};

// The height of the largest horizontal surface among zs: the densest 2 cm bin,
// refined by the mean within 5 cm of it. A floor outnumbers tables and seats.
// Floor levels from the ground points of each floor label; floors.json
// altitudes place labelled floors with no ground points.
std::vector<Level> floor_levels(const io::MapFolder& folder,
                                const std::vector<io::MapPoint>& ground, int max_ring) {
  std::map<int, std::vector<float>> heights;
  for (const io::MapPoint& p : ground)
    if (p.ring <= max_ring) heights[p.floor].push_back(p.z);
  std::map<int, double> level;
  for (auto& [label, zs] : heights) level[label] = densest_level(zs, 0.02, 0.05);
  // floors.json altitudes are relative to the start floor: offset them by a measured floor.
  for (const io::MapFloor& f : folder.floors) {
    if (level.count(f.index) || level.empty()) continue;
    for (const io::MapFloor& g : folder.floors)
      if (level.count(g.index)) {
        level[f.index] = level[g.index] + f.altitude_m - g.altitude_m;
        break;
      }
  }
  if (level.empty())
    throw InputError("map folder: ground.pcd has no ground points to find a floor in");
  std::vector<Level> out;
  for (const auto& [label, z] : level) {
    if (!out.empty() && label != out.back().label + 1)
      throw InputError("map folder: floors " + std::to_string(out.back().label) + " and " +
                       std::to_string(label) + " are not consecutive (floor " +
                       std::to_string(out.back().label + 1) + " was not mapped)");
    if (!out.empty() && z <= out.back().z + 1.0)
      throw InputError("map folder: floor " + std::to_string(label) + " is not above floor " +
                       std::to_string(out.back().label) + " (check the points' floor labels)");
    out.push_back({label, z, 0});
  }
  return out;
}

// Index of the level within tolerance of z, or -1.
int level_near(const std::vector<Level>& levels, double z, double tolerance) {
  for (std::size_t k = 0; k < levels.size(); ++k)
    if (std::abs(z - levels[k].z) <= tolerance) return static_cast<int>(k);
  return -1;
}

// Highest level below z, or -1.
int level_below(const std::vector<Level>& levels, double z) {
  int below = -1;
  for (std::size_t k = 0; k < levels.size(); ++k)
    if (levels[k].z < z) below = static_cast<int>(k);
  return below;
}

const io::MapTransition* transition_at(const io::MapFolder& folder, double t) {
  for (const io::MapTransition& tr : folder.transitions)
    if (t >= tr.t_start && t <= tr.t_end) return &tr;
  return nullptr;
}

// Height of the sensor above the floor it stands on: the median over
// keyframes on a floor (the trajectory holds sensor poses, the stairs need the feet).
double sensor_height(const io::MapFolder& folder, const std::vector<Level>& levels) {
  std::vector<double> h;
  for (const StampedPose& k : folder.trajectory) {
    if (transition_at(folder, k.stamp)) continue;
    const int below = level_below(levels, k.position.z() - 0.1);
    if (below >= 0) h.push_back(k.position.z() - levels[below].z);
  }
  if (h.empty()) return 0.75;
  std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
  return h[h.size() / 2];
}

// The feet positions along keyframes first..last, every step metres.
std::vector<Eigen::Vector3d> sample_path(const std::vector<StampedPose>& keyframes,
                                         std::size_t first, std::size_t last, double lift,
                                         double step) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t k = first; k <= last; ++k) {
    const Eigen::Vector3d b = keyframes[k].position - Eigen::Vector3d(0, 0, lift);
    if (k == first) {
      out.push_back(b);
      continue;
    }
    const Eigen::Vector3d a = keyframes[k - 1].position - Eigen::Vector3d(0, 0, lift);
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).head<2>().norm() / step)));
    for (int i = 1; i <= n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  }
  return out;
}

// The voxel of horizontal side `s` whose centre is nearest (x, y), at level `zi`.
VoxelIndex cell_at(double x, double y, int zi, double s) {
  return {static_cast<int>(std::lround(x / s)), static_cast<int>(std::lround(y / s)), zi};
}

// A stairs voxel of one transition: where along the walk it lies (the
// walked path's point nearest its centre, within a level of it) and how far
// from that point.
struct StairsCell {
  VoxelIndex v;
  bool walked = false;  ///< on the walked path itself
  double arc_m = 0, off_m = 0;
};

// Stairs: the walked path of transition `tr` at the feet's height, made
// 4-connected (the wall rule forbids lone diagonals), plus the N_z voxels
// per z level with the most points within the stairs' half width at the
// path's height there (the paper's rule, held to the walked surface).
std::vector<StairsCell> stairs_cells(const io::MapFolder& folder, const io::MapTransition& tr,
                                     const std::vector<Level>& levels, double lift, double s,
                                     double sz, const MapVoxelizerOptions& o) {
  const std::vector<StampedPose>& kf = folder.trajectory;
  auto cell = [&](double x, double y, int zi) { return cell_at(x, y, zi, s); };
  std::size_t first = kf.size(), last = 0;
  for (std::size_t k = 0; k < kf.size(); ++k)
    if (kf[k].stamp >= tr.t_start && kf[k].stamp <= tr.t_end) first = std::min(first, k), last = k;
  if (first >= kf.size()) return {};
  first = first > 0 ? first - 1 : first;
  last = std::min(last + 1, kf.size() - 1);
  const std::vector<Eigen::Vector3d> path = sample_path(kf, first, last, lift, s / 4);
  std::vector<double> arc(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i)
    arc[i] = arc[i - 1] + (path[i] - path[i - 1]).norm();

  std::vector<StairsCell> out;
  VoxelIndex previous{0, 0, 0};
  bool has_previous = false;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector3d& p = path[i];
    if (level_near(levels, p.z(), o.ground_tolerance) >= 0) {
      has_previous = false;
      continue;  // flat floor parts are floor voxels already
    }
    const VoxelIndex v = cell(p.x(), p.y(), static_cast<int>(std::lround(p.z() / sz)));
    if (has_previous && v.x != previous.x && v.y != previous.y)
      out.push_back({{v.x, previous.y, previous.z}, true});
    out.push_back({v, true});
    previous = v;
    has_previous = true;
  }

  IndexCounter near_path;
  const double band = o.stairs_half_width, reach2 = band * band;
  Eigen::Vector2d lo = path.front().head<2>(), hi = lo;
  for (const Eigen::Vector3d& q : path)
    lo = lo.cwiseMin(q.head<2>()), hi = hi.cwiseMax(q.head<2>());
  for (const io::MapPoint& p : folder.map) {
    if (p.x < lo.x() - band || p.x > hi.x() + band || p.y < lo.y() - band || p.y > hi.y() + band)
      continue;
    if (level_near(levels, p.z, o.ground_tolerance) >= 0) continue;  // non-ground voxels only
    double best = reach2;
    const Eigen::Vector3d* nearest = nullptr;
    for (const Eigen::Vector3d& q : path) {
      const double d2 = (q.x() - p.x) * (q.x() - p.x) + (q.y() - p.y) * (q.y() - p.y);
      if (d2 <= best) best = d2, nearest = &q;
    }
    // Points on the walked surface, in voxels whose centre is within the band (not walls).
    if (!nearest || std::abs(p.z - nearest->z()) > o.ground_tolerance) continue;
    const VoxelIndex v = cell(p.x, p.y, static_cast<int>(std::lround(nearest->z() / sz)));
    if (std::hypot(v.x * s - nearest->x(), v.y * s - nearest->y()) <= band) near_path.add(v);
  }
  std::map<int, std::vector<std::pair<int, VoxelIndex>>> per_level;
  for (const VoxelIndex& v : near_path.keys()) per_level[v.z].push_back({near_path.count(v), v});
  for (auto& [zi, list] : per_level) {
    std::sort(list.begin(), list.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t i = 0; i < list.size() && i < static_cast<std::size_t>(o.stairs_per_level);
         ++i)
      out.push_back({list[i].second, false});
  }

  // Where along the walk each voxel lies.
  for (StairsCell& c : out) {
    double best = 1e300;
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (std::abs(path[i].z() - c.v.z * sz) > sz) continue;
      const double d = std::hypot(path[i].x() - c.v.x * s, path[i].y() - c.v.y * s);
      if (d < best) best = d, c.arc_m = arc[i], c.off_m = d;
    }
  }
  return out;
}

// Two flights side by side (a half-landing stair) lie a voxel apart where
// the walk passed them seconds apart: a voxel straddling what divides them
// would let a route step from one flight to the other, a level up, without
// the landing. Two horizontally adjacent stairs voxels a level or less
// apart whose places along the walk differ by more than this lie on two
// parts of it that it did not join there: along one part, neighbours lie
// within a voxel's diagonal (0.7 m) of each other; two flights lie a
// flight's run and the landing apart [m].
constexpr double kSeparateFlightsM = 2.0;

// The stairs voxels without those that straddle two parts of the walk: of
// two such neighbours the one farther from its part goes (a walked one
// stays).
std::vector<VoxelIndex> separate_flights(const std::vector<StairsCell>& cells) {
  VoxelHashMap at;
  for (std::size_t i = 0; i < cells.size(); ++i)
    at.insert(cells[i].v, static_cast<std::int32_t>(i));
  std::vector<bool> dropped(cells.size(), false);
  constexpr int kSides[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const StairsCell& a = cells[i];
    if (static_cast<std::size_t>(at.find(a.v)) != i) continue;  // a duplicate
    for (const auto& d : kSides)
      for (int dz = -1; dz <= 1; ++dz) {
        const int j = at.find({a.v.x + d[0], a.v.y + d[1], a.v.z + dz});
        if (j < 0) continue;
        const StairsCell& b = cells[static_cast<std::size_t>(j)];
        if (std::abs(a.arc_m - b.arc_m) <= kSeparateFlightsM || a.walked) continue;
        if (b.walked || a.off_m > b.off_m || (a.off_m == b.off_m && a.arc_m > b.arc_m))
          dropped[i] = true;
      }
  }
  std::vector<VoxelIndex> out;
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (static_cast<std::size_t>(at.find(cells[i].v)) == i && !dropped[i])
      out.push_back(cells[i].v);
  return out;
}

}  // namespace

NavigationMap voxelize_map_folder(const io::MapFolder& folder, const MapVoxelizerOptions& o) {
  if (!(o.voxel_size > 0) || o.robot_radius < 0 || !(o.ground_tolerance > 0) ||
      !(o.obstacle_high > o.obstacle_low) || o.stairs_per_level < 0 || o.stairs_half_width < 0)
    throw InputError(
        "map voxelizer: voxel size, ground tolerance and obstacle band must be positive");
  const double s = o.voxel_size;
  const std::vector<io::MapPoint>& ground = folder.ground.empty() ? folder.map : folder.ground;
  std::vector<Level> levels = floor_levels(folder, ground, o.max_ground_ring);
  double sz = s;
  if (levels.size() >= 2) {
    const double spacing = (levels.back().z - levels.front().z) / (levels.size() - 1);
    sz = spacing / std::max(1L, std::lround(spacing / s));
  }
  for (Level& l : levels) l.zi = static_cast<int>(std::lround(l.z / sz));
  auto cell = [&](double x, double y, int zi) { return cell_at(x, y, zi, s); };

  // Observed floor: ground-ring points at a floor level.
  IndexCounter floor_points;
  for (const io::MapPoint& p : ground) {
    if (p.ring > o.max_ground_ring) continue;
    const int k = level_near(levels, p.z, o.ground_tolerance);
    if (k >= 0) floor_points.add(cell(p.x, p.y, levels[k].zi));
  }

  // Obstacles: 0.1 m columns with points in each floor's standing band,
  // then every voxel whose centre is within the robot radius of one.
  constexpr double kColumn = 0.1;
  IndexCounter columns;
  for (const io::MapPoint& p : folder.map)
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const double above = p.z - levels[k].z;
      if (above >= o.obstacle_low && above <= o.obstacle_high)
        columns.add({static_cast<int>(std::floor(p.x / kColumn)),
                     static_cast<int>(std::floor(p.y / kColumn)), static_cast<int>(k)});
    }
  VoxelHashMap blocked;
  const double reach = o.robot_radius + kColumn / 2;
  for (const VoxelIndex& c : columns.keys()) {
    if (columns.count(c) < o.min_obstacle_points) continue;
    const double cx = (c.x + 0.5) * kColumn, cy = (c.y + 0.5) * kColumn;
    for (int j = static_cast<int>(std::ceil((cy - reach) / s));
         j <= static_cast<int>(std::floor((cy + reach) / s)); ++j)
      for (int i = static_cast<int>(std::ceil((cx - reach) / s));
           i <= static_cast<int>(std::floor((cx + reach) / s)); ++i)
        if (std::hypot(i * s - cx, j * s - cy) <= reach) blocked.insert({i, j, levels[c.z].zi}, 1);
  }

  // Elevator shafts: the voxel column at the car centre, no floor voxels in it.
  // The column spans the floors served; an express car passes those between it does not serve.
  struct Shaft {
    const io::MapElevator* spec;
    int x, y, z_min, z_max;
    std::vector<int> stops;  ///< indices into levels
  };
  std::vector<Shaft> shafts;
  for (const io::MapElevator& e : folder.elevators) {
    std::vector<int> stops, zs;
    for (int label : e.floors_served)
      for (std::size_t k = 0; k < levels.size(); ++k)
        if (levels[k].label == label)
          stops.push_back(static_cast<int>(k)), zs.push_back(levels[k].zi);
    if (zs.size() < 2) continue;  // serves fewer than two mapped floors
    const VoxelIndex c = cell(e.x, e.y, 0);
    shafts.push_back({&e, c.x, c.y, *std::min_element(zs.begin(), zs.end()),
                      *std::max_element(zs.begin(), zs.end()), stops});
  }
  auto in_shaft = [&](VoxelIndex v) {
    return std::any_of(shafts.begin(), shafts.end(), [&](const Shaft& sh) {
      return v.x == sh.x && v.y == sh.y && v.z >= sh.z_min && v.z <= sh.z_max;
    });
  };

  // Where the robot walked is free whatever the clearance says (doors, the
  // car), 4-connected: a step between two diagonal cells crossed one of the
  // two corner cells (the one nearer the step's middle), and a lone diagonal
  // is no move (the wall rule), so a door walked through at a slant would
  // otherwise part the floors on either side on some phases of the grid.
  const double lift = sensor_height(folder, levels);
  std::vector<std::pair<VoxelIndex, VoxelKind>> voxels;
  VoxelHashMap taken;
  auto add = [&](VoxelIndex v, VoxelKind kind) {
    if (!in_shaft(v) && taken.insert(v, 1)) voxels.push_back({v, kind});
  };
  const std::vector<StampedPose>& kf = folder.trajectory;
  if (!kf.empty()) {
    std::optional<std::pair<VoxelIndex, Eigen::Vector3d>> previous;
    for (const Eigen::Vector3d& p : sample_path(kf, 0, kf.size() - 1, lift, s / 4)) {
      const int k = level_near(levels, p.z(), 0.15);
      if (k < 0) {
        previous.reset();
        continue;
      }
      const VoxelIndex v = cell(p.x(), p.y(), levels[k].zi);
      if (previous && previous->first.z == v.z && v.x != previous->first.x &&
          v.y != previous->first.y) {
        const Eigen::Vector2d middle = 0.5 * (p + previous->second).head<2>();
        const VoxelIndex a{v.x, previous->first.y, v.z}, b{previous->first.x, v.y, v.z};
        const double da = (Eigen::Vector2d(a.x * s, a.y * s) - middle).norm();
        const double db = (Eigen::Vector2d(b.x * s, b.y * s) - middle).norm();
        add(da <= db ? a : b, VoxelKind::kFloor);
      }
      add(v, VoxelKind::kFloor);
      previous = {v, p};
    }
  }
  for (const VoxelIndex& v : floor_points.keys())
    if (floor_points.count(v) >= o.min_ground_points && !blocked.contains(v))
      add(v, VoxelKind::kFloor);

  for (const io::MapTransition& tr : folder.transitions) {
    if (tr.kind != "stairs") continue;
    for (const VoxelIndex& v : separate_flights(stairs_cells(folder, tr, levels, lift, s, sz, o)))
      add(v, VoxelKind::kStairs);
  }

  // Elevators: the vertical run; a floor served that the robot never boarded
  // at gets a short bridge from the shaft out through its doors (the side
  // the rides went through, else where other floors touch the shaft).
  for (const Shaft& sh : shafts) {
    for (int z = sh.z_min; z <= sh.z_max; ++z)
      voxels.push_back({{sh.x, sh.y, z}, VoxelKind::kElevator});
    Eigen::Vector2d door = Eigen::Vector2d::Zero();
    std::vector<int> unreached;
    for (int k : sh.stops) {
      const Level& l = levels[static_cast<std::size_t>(k)];
      bool reached = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if ((dx || dy) && taken.contains({sh.x + dx, sh.y + dy, l.zi}))
            door += Eigen::Vector2d(dx, dy), reached = true;
      if (!reached) unreached.push_back(l.zi);
    }
    if (!sh.spec->door_yaw_deg.empty()) {  // the side the rides went through
      const double yaw = sh.spec->door_yaw_deg.front() * M_PI / 180;
      door = {std::cos(yaw), std::sin(yaw)};
    }
    if (door.norm() < 1e-9) continue;  // no floor touches the shaft anywhere
    door.normalize();
    // Out to the first floor voxel the map had (half-voxel steps: a cell
    // the bridge itself laid is passed, not taken for the floor).
    for (int zi : unreached) {
      VoxelHashMap bridge;
      for (double d = s / 2; d <= 3.0; d += s / 2) {
        const VoxelIndex v = cell(sh.x * s + d * door.x(), sh.y * s + d * door.y(), zi);
        if (bridge.contains(v) || in_shaft(v)) continue;
        if (taken.contains(v)) break;
        add(v, VoxelKind::kFloor);
        bridge.insert(v, 1);
      }
    }
  }

  NavigationMap map = NavigationMap::from_voxels(voxels, {s, s, sz});
  if (map.floor_count() != static_cast<int>(levels.size()))
    throw InputError("map folder: " + std::to_string(levels.size()) + " floors labelled but " +
                     std::to_string(map.floor_count()) + " have floor voxels");
  map.set_lowest_floor(levels.front().label);
  for (std::size_t e = 0; e < map.elevators().size(); ++e)
    for (const Shaft& sh : shafts)
      if (sh.x == map.elevators()[e].x && sh.y == map.elevators()[e].y) {
        map.set_elevator_id(static_cast<int>(e), sh.spec->id);
        map.set_floors_served(static_cast<int>(e), sh.stops);
      }
  return map;
}

NavigationMap read_map_navigation(const std::string& dir, const MapVoxelizerOptions& options) {
  return voxelize_map_folder(io::read_map_folder(dir), options);
}

}  // namespace munes::voxel
