#include "munes/io/result_bag.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "munes/core/error.hpp"
#include "munes/io/bag.hpp"

namespace munes::io {
namespace {

std::vector<Marker> object_markers(const MapFolder& map) {
  std::vector<Marker> out;
  int id = 0;
  for (const MapElevator& e : map.elevators) {
    Marker m;
    m.ns = "elevators";
    m.id = id++;
    const bool footprint = e.width_m > 0 && e.depth_m > 0;
    m.cylinder = !footprint;  // a box where the car's footprint was seen
    m.x = e.x;
    m.y = e.y;
    // The shaft from the lowest floor served to a storey's headroom above the highest.
    const double top = e.z_max + 2.4;
    m.z = (e.z_min + top) / 2;
    m.size_x = footprint ? e.width_m : 1.5;
    m.size_y = footprint ? e.depth_m : 1.5;
    m.size_z = top - e.z_min;
    m.yaw_rad = e.yaw_deg * M_PI / 180;
    m.r = 0.95f, m.g = 0.35f, m.b = 0.1f, m.a = 0.6f;
    out.push_back(m);
  }
  auto ground = [&](int floor) {
    for (const MapFloor& f : map.floors)
      if (f.index == floor) return f.ground_z_m;
    return 0.0;
  };
  id = 0;
  for (const MapStairs& s : map.stairs) {
    Marker m;
    m.ns = "stairs";
    m.id = id++;
    const double z0 = ground(s.from_floor), z1 = ground(s.to_floor);
    m.x = (s.x_min + s.x_max) / 2;
    m.y = (s.y_min + s.y_max) / 2;
    m.z = (z0 + z1) / 2;
    m.size_x = std::max(0.1, s.x_max - s.x_min);
    m.size_y = std::max(0.1, s.y_max - s.y_min);
    m.size_z = std::max(0.1, std::abs(z1 - z0));
    m.r = 0.1f, m.g = 0.6f, m.b = 0.95f, m.a = 0.4f;
    out.push_back(m);
  }
  return out;
}

// The floor label at each change and at least once a second.
void write_floor_labels(BagWriter& bag, const std::vector<MapAltitude>& altitude) {
  double last_t = -1e300;
  int last_floor = 0;
  for (const MapAltitude& a : altitude) {
    if (a.floor != last_floor || a.stamp - last_t >= 1.0) {
      bag.write_int("/munes/floor", a.stamp, a.floor);
      last_t = a.stamp;
      last_floor = a.floor;
    }
  }
}

}  // namespace

void write_result_bag(const std::string& path, const MapFolder& map) {
  if (map.trajectory.empty()) throw InputError("result bag: the map has no trajectory");
  const double t0 = map.trajectory.front().stamp;
  // An MCAP result as a recorder would write it: zstd chunks.
  BagWriter bag(path, is_mcap_path(path) ? BagCompression::Zstd : BagCompression::None);
  bag.write_map_cloud("/munes/map", t0, map.map, true);
  bag.write_path("/munes/path", t0, map.trajectory, true);
  bag.write_markers("/munes/objects", t0, object_markers(map), true);
  for (const StampedPose& p : map.trajectory) bag.write_pose("/munes/pose", p);
  write_floor_labels(bag, map.altitude);
  for (const MapTransition& t : map.transitions)
    bag.write_text("/munes/transitions", t.t_start, transition_json(t).dump());
  bag.close();
}

}  // namespace munes::io
