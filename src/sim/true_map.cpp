#include "munes/sim/true_map.hpp"

#include <algorithm>
#include <cmath>

#include "munes/core/voxel_key.hpp"

namespace munes::sim {

TrueMapBuilder::TrueMapBuilder(const BuildingSpec& spec, const SimulationConfig& sim,
                               TrueMapConfig config)
    : spec_(spec), sim_(sim), cfg_(config) {}

int TrueMapBuilder::floor_of(double base_z) const {
  const int f = static_cast<int>(std::lround(base_z / spec_.floor_height));
  return std::clamp(f, spec_.lowest_floor, spec_.highest_floor());
}

void TrueMapBuilder::insert(Cloud& cloud, const io::MapPoint& p) {
  const std::uint64_t k = voxel_key(p.x, p.y, p.z, cfg_.voxel_m);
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
  out.keyframes = keyframes_;
  for (const MotionSegment& s : run.motion.segments) {
    if (s.kind == "floor") continue;
    out.transitions.push_back({run.epoch + s.t_start, run.epoch + s.t_end, s.from_floor, s.to_floor,
                               spec_.floor_z(s.to_floor) - spec_.floor_z(s.from_floor), s.kind});
  }
  // Elevators the robot rode and stairs it walked, as a map of the recording would know them.
  const BuildingGeometry geo = build_geometry(spec_);
  for (const ElevatorLayout& e : geo.elevators) {
    io::MapElevator el;
    for (const MotionSegment& s : run.motion.segments)
      if (s.kind == "elevator" && s.via == e.spec->name)
        el.rides.push_back({run.epoch + s.t_start, run.epoch + s.t_end, s.from_floor, s.to_floor});
    if (el.rides.empty()) continue;
    const Eigen::Vector2d c = e.car.center();
    el.id = e.spec->name;
    el.x = c.x(), el.y = c.y();
    el.z_min = spec_.floor_z(e.floors.front());
    el.z_max = spec_.floor_z(e.floors.back());
    el.floors_served = e.floors;
    for (int f : e.floors) el.floor_z.push_back(spec_.floor_z(f));
    for (int f = spec_.lowest_floor; f <= spec_.highest_floor(); ++f) {
      const bool stops = std::find(e.floors.begin(), e.floors.end(), f) != e.floors.end();
      el.floors.push_back({f, spec_.floor_z(f), stops ? "spec" : "no_doors"});
    }
    el.door_yaw_deg = {std::atan2(e.door_normal.y(), e.door_normal.x()) * 180 / M_PI};
    el.width_m = e.car.width();
    el.depth_m = e.car.depth();
    out.elevators.push_back(std::move(el));
  }
  for (const MotionSegment& s : run.motion.segments) {
    if (s.kind != "stairs") continue;
    io::MapStairs st;
    st.id = s.via.empty() ? "S" + std::to_string(out.stairs.size()) : s.via;
    st.from_floor = s.from_floor, st.to_floor = s.to_floor;
    st.t_start = run.epoch + s.t_start, st.t_end = run.epoch + s.t_end;
    st.x_min = st.y_min = 1e300, st.x_max = st.y_max = -1e300;
    for (const StampedPose& p : run.motion.base.poses())
      if (p.stamp >= s.t_start && p.stamp <= s.t_end) {
        st.x_min = std::min(st.x_min, p.position.x()),
        st.x_max = std::max(st.x_max, p.position.x());
        st.y_min = std::min(st.y_min, p.position.y()),
        st.y_max = std::max(st.y_max, p.position.y());
      }
    if (st.x_min <= st.x_max) out.stairs.push_back(st);
  }
  const int start =
      run.motion.segments.empty() ? spec_.lowest_floor : run.motion.segments.front().floor;
  std::vector<int> visited = run.floors_visited;
  std::sort(visited.begin(), visited.end());
  visited.erase(std::unique(visited.begin(), visited.end()), visited.end());
  for (int f : visited) {
    const std::size_t n = static_cast<std::size_t>(
        std::count_if(keyframes_.begin(), keyframes_.end(), [&](const StampedPose& k) {
          return floor_of(k.position.z() - sim_.mount.translation().z()) == f;
        }));
    out.floors.push_back({f, spec_.floor_z(f) - spec_.floor_z(start), spec_.floor_z(f), n, 0.0});
  }
  return out;
}

}  // namespace munes::sim
