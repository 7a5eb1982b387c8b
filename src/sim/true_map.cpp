#include "munes/sim/true_map.hpp"

#include <algorithm>
#include <cmath>

namespace munes::sim {

TrueMapBuilder::TrueMapBuilder(const BuildingSpec& spec, const SimulationConfig& sim,
                               TrueMapConfig config)
    : spec_(spec), sim_(sim), cfg_(config) {}

int TrueMapBuilder::floor_of(double base_z) const {
  const int f = static_cast<int>(std::lround(base_z / spec_.floor_height));
  return std::clamp(f, spec_.lowest_floor, spec_.highest_floor());
}

void TrueMapBuilder::insert(Cloud& cloud, const io::MapPoint& p) {
  auto key = [&](float v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / cfg_.voxel_m)) +
                                      (1 << 20)) &
           0x1FFFFF;
  };
  const std::uint64_t k = key(p.x) | (key(p.y) << 21) | (key(p.z) << 42);
  cloud.voxels.try_emplace(k, p);
}

void TrueMapBuilder::add(const Scan& scan,
                         const std::function<Eigen::Isometry3d(double)>& sensor_at) {
  const Eigen::Isometry3d T0 = sensor_at(scan.stamp);
  if (!keyframes_.empty()) {
    const Eigen::Isometry3d last = keyframes_.back().isometry();
    const Eigen::Isometry3d d = last.inverse() * T0;
    if (d.translation().norm() < cfg_.keyframe_distance_m &&
        Eigen::AngleAxisd(d.linear()).angle() < cfg_.keyframe_angle_deg * M_PI / 180)
      return;
  }
  keyframes_.push_back(StampedPose::from_isometry(scan.stamp, T0));
  const double base_z = T0.translation().z() - sim_.mount.translation().z();
  const int floor = floor_of(base_z);
  for (const PointXYZIRT& p : scan.points) {
    const Eigen::Vector3d w = sensor_at(scan.stamp + p.time) * Eigen::Vector3d(p.x, p.y, p.z);
    io::MapPoint m{static_cast<float>(w.x()),
                   static_cast<float>(w.y()),
                   static_cast<float>(w.z()),
                   p.intensity,
                   p.ring,
                   floor};
    insert(map_, m);
    if (p.ring <= cfg_.max_ground_ring) insert(ground_, m);
  }
}

io::MapFolder TrueMapBuilder::finish(const SimulationResult& run) const {
  io::MapFolder out;
  for (const auto& [k, p] : map_.voxels) out.map.push_back(p);
  for (const auto& [k, p] : ground_.voxels) out.ground.push_back(p);
  auto by_position = [](const io::MapPoint& a, const io::MapPoint& b) {
    return std::tie(a.z, a.y, a.x) < std::tie(b.z, b.y, b.x);
  };
  std::sort(out.map.begin(), out.map.end(), by_position);  // deterministic files
  std::sort(out.ground.begin(), out.ground.end(), by_position);
  out.trajectory = keyframes_;
  for (const MotionSegment& s : run.motion.segments) {
    if (s.kind == "floor") continue;
    out.transitions.push_back({run.epoch + s.t_start, run.epoch + s.t_end, s.from_floor, s.to_floor,
                               spec_.floor_z(s.to_floor) - spec_.floor_z(s.from_floor), s.kind});
  }
  // Elevators the robot rode, as a map of the recording would know them.
  const BuildingGeometry geo = build_geometry(spec_);
  for (const ElevatorLayout& e : geo.elevators) {
    const bool ridden = std::any_of(run.motion.segments.begin(), run.motion.segments.end(),
                                    [&](const MotionSegment& s) { return s.via == e.spec->name; });
    if (!ridden) continue;
    const Eigen::Vector2d c = e.car.center();
    out.elevators.push_back({e.spec->name, c.x(), c.y(), spec_.floor_z(e.floors.front()),
                             spec_.floor_z(e.floors.back()), e.floors});
  }
  const int start =
      run.motion.segments.empty() ? spec_.lowest_floor : run.motion.segments.front().floor;
  std::vector<int> visited = run.floors_visited;
  std::sort(visited.begin(), visited.end());
  visited.erase(std::unique(visited.begin(), visited.end()), visited.end());
  for (int f : visited) out.floors.push_back({f, spec_.floor_z(f) - spec_.floor_z(start)});
  return out;
}

}  // namespace munes::sim
