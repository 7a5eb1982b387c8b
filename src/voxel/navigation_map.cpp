#include "munes/voxel/navigation_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "munes/core/error.hpp"

namespace munes::voxel {

const char* to_string(VoxelKind kind) {
  switch (kind) {
    case VoxelKind::kFloor:
      return "floor";
    case VoxelKind::kStairs:
      return "stairs";
    case VoxelKind::kElevator:
      return "elevator";
  }
  return "?";
}

namespace {

std::string index_text(VoxelIndex v) {
  return std::to_string(v.x) + "," + std::to_string(v.y) + "," + std::to_string(v.z);
}

// Floor of a voxel at height z: the highest floor level at or below it (0 below all).
int floor_below(const std::vector<int>& floor_z, int z) {
  auto it = std::upper_bound(floor_z.begin(), floor_z.end(), z);
  return it == floor_z.begin() ? 0 : static_cast<int>(it - floor_z.begin()) - 1;
}

}  // namespace

NavigationMap NavigationMap::from_voxels(
    const std::vector<std::pair<VoxelIndex, VoxelKind>>& voxels, VoxelSize size) {
  if (voxels.empty()) throw InputError("the navigation map has no voxels");
  if (!(size.x > 0 && size.y > 0 && size.z > 0))
    throw InputError("voxel size must be positive on every axis");
  NavigationMap map;
  map.size_ = size;
  map.lookup_.reserve(voxels.size());
  map.voxels_.reserve(voxels.size());
  for (const auto& [index, kind] : voxels) {
    if (!map.lookup_.insert(index, static_cast<std::int32_t>(map.voxels_.size())))
      throw InputError("voxel " + index_text(index) + " is listed twice");
    map.voxels_.push_back({index, kind, 0});
    if (kind == VoxelKind::kFloor) map.floor_z_.push_back(index.z);
  }
  std::sort(map.floor_z_.begin(), map.floor_z_.end());
  map.floor_z_.erase(std::unique(map.floor_z_.begin(), map.floor_z_.end()), map.floor_z_.end());
  if (map.floor_z_.empty()) throw InputError("the navigation map has no floor voxels");
  for (Voxel& v : map.voxels_) v.floor = floor_below(map.floor_z_, v.index.z);

  // Elevators: contiguous vertical runs of elevator voxels per shaft (x, y).
  std::map<std::pair<int, int>, std::vector<int>> shafts;
  for (const Voxel& v : map.voxels_)
    if (v.kind == VoxelKind::kElevator) shafts[{v.index.x, v.index.y}].push_back(v.index.z);
  for (auto& [xy, zs] : shafts) {
    std::sort(zs.begin(), zs.end());
    for (std::size_t begin = 0; begin < zs.size();) {
      std::size_t end = begin + 1;
      while (end < zs.size() && zs[end] == zs[end - 1] + 1) ++end;
      Elevator e;
      e.id = "E" + std::to_string(map.elevators_.size());
      e.x = xy.first;
      e.y = xy.second;
      e.z_min = zs[begin];
      e.z_max = zs[end - 1];
      for (int f = 0; f < map.floor_count(); ++f)
        if (map.floor_z_[f] >= e.z_min && map.floor_z_[f] <= e.z_max) {
          e.floors_served.push_back(f);
          e.stop_z.push_back(map.floor_z_[f]);
        }
      e.current_floor = e.floors_served.empty() ? 0 : e.floors_served.front();
      map.elevators_.push_back(std::move(e));
      begin = end;
    }
  }
  return map;
}

int NavigationMap::elevator_index(const std::string& id) const {
  for (std::size_t e = 0; e < elevators_.size(); ++e)
    if (elevators_[e].id == id) return static_cast<int>(e);
  return -1;
}

void NavigationMap::set_current_floor(int e, int floor) {
  Elevator& elevator = elevators_.at(static_cast<std::size_t>(e));
  const auto& served = elevator.floors_served;
  if (std::find(served.begin(), served.end(), floor) == served.end())
    throw InputError("elevator " + elevator.id + " does not serve floor " + std::to_string(floor));
  elevator.current_floor = floor;
}

void NavigationMap::set_floors_served(int e, const std::vector<int>& floors) {
  Elevator& elevator = elevators_.at(static_cast<std::size_t>(e));
  std::vector<int> served = floors;
  std::sort(served.begin(), served.end());
  served.erase(std::unique(served.begin(), served.end()), served.end());
  if (served.size() < 2)
    throw InputError("elevator " + elevator.id + " must serve at least two floors");
  std::vector<int> stops;
  for (int f : served) {
    if (f < 0 || f >= floor_count() || floor_z(f) < elevator.z_min || floor_z(f) > elevator.z_max)
      throw InputError("elevator " + elevator.id + " does not reach floor index " +
                       std::to_string(f));
    stops.push_back(floor_z(f));
  }
  elevator.floors_served = std::move(served);
  elevator.stop_z = std::move(stops);
  const auto& s = elevator.floors_served;
  if (std::find(s.begin(), s.end(), elevator.current_floor) == s.end())
    elevator.current_floor = s.front();
}

VoxelIndex NavigationMap::index_on_floor(int f, double x, double y) const {
  return {static_cast<int>(std::lround(x / size_.x)), static_cast<int>(std::lround(y / size_.y)),
          floor_z(f)};
}

int NavigationMap::nearest_floor_voxel(int f, double x, double y) const {
  // Only used on the error path, so a scan is fine here.
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < voxels_.size(); ++i) {
    const Voxel& v = voxels_[i];
    if (v.kind != VoxelKind::kFloor || v.floor != f) continue;
    const double dx = v.index.x * size_.x - x, dy = v.index.y * size_.y - y;
    if (dx * dx + dy * dy < best_d2) {
      best_d2 = dx * dx + dy * dy;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace munes::voxel
