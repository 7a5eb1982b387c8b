#pragma once
// The navigation map: the sparse set S of voxels where the robot can stand,
// each with its kind and floor, plus the elevators as objects.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "munes/voxel/voxel_hash_map.hpp"

namespace munes::voxel {

enum class VoxelKind : std::uint8_t { kFloor, kStairs, kElevator };

/// "floor", "stairs", "elevator".
const char* to_string(VoxelKind kind);

struct Voxel {
  VoxelIndex index;
  VoxelKind kind = VoxelKind::kFloor;
  /// Floor index: for floor voxels their own level, for stairs and elevator
  /// voxels the highest floor level at or below them.
  int floor = 0;
};

/// Edge lengths of one voxel [m]; the paper's map uses 0.5 m.
struct VoxelSize {
  double x = 0.5;
  double y = 0.5;
  double z = 0.5;
};

/// One elevator: a vertical run of elevator voxels at shaft index (x, y) whose
/// car stops at every floor level the run spans (from_voxels), or at those
/// set_floors_served names.
struct Elevator {
  std::string id;  // E0, E1, ... in ascending (x, y)
  int x = 0;
  int y = 0;
  int z_min = 0;  // lowest and highest voxel index of the run
  int z_max = 0;
  std::vector<int> floors_served;  // ascending
  std::vector<int> stop_z;         // voxel z index of each stop, same order
  int current_floor = 0;           // where the car waits; default the lowest floor served
};

class NavigationMap {
 public:
  NavigationMap() = default;

  /// Builds the map from voxels: floors are the distinct z of floor voxels,
  /// numbered 0, 1, ... upward; elevators are the vertical runs of elevator
  /// voxels. Throws munes::InputError on duplicates or an empty list.
  static NavigationMap from_voxels(const std::vector<std::pair<VoxelIndex, VoxelKind>>& voxels,
                                   VoxelSize size);

  const std::vector<Voxel>& voxels() const { return voxels_; }
  const Voxel& voxel(int id) const { return voxels_[static_cast<std::size_t>(id)]; }
  /// Id of the voxel at index, or -1 when it is not in S.
  int find(VoxelIndex index) const { return lookup_.find(index); }
  bool contains(VoxelIndex index) const { return lookup_.contains(index); }

  VoxelSize voxel_size() const { return size_; }
  int floor_count() const { return static_cast<int>(floor_z_.size()); }
  /// Floors are indexed 0, 1, ... upward; users see index + lowest_floor()
  /// (a building spec may start at floor 1 or at a basement -1).
  int lowest_floor() const { return lowest_floor_; }
  void set_lowest_floor(int number) { lowest_floor_ = number; }
  /// Voxel z index of floor f.
  int floor_z(int f) const { return floor_z_[static_cast<std::size_t>(f)]; }

  const std::vector<Elevator>& elevators() const { return elevators_; }
  /// Index into elevators() of the elevator with this id, or -1.
  int elevator_index(const std::string& id) const;
  /// Sets where the car of elevator e waits; throws InputError when it does not serve floor.
  void set_current_floor(int e, int floor);
  void set_elevator_id(int e, std::string id) { elevators_.at(e).id = std::move(id); }
  /// The floors (indices) elevator e stops at, of those its run spans: an
  /// express car passes the others. Throws InputError on a floor outside the
  /// run or fewer than two; the car waits at the lowest stop when its floor is not one.
  void set_floors_served(int e, const std::vector<int>& floors);

  Eigen::Vector3d position(VoxelIndex index) const {
    return {index.x * size_.x, index.y * size_.y, index.z * size_.z};
  }
  /// The index on floor f nearest to metric (x, y) (rounding), whether or not in S.
  VoxelIndex index_on_floor(int f, double x, double y) const;
  /// The floor voxel of floor f nearest to metric (x, y), or -1 if the floor has none.
  int nearest_floor_voxel(int f, double x, double y) const;

 private:
  std::vector<Voxel> voxels_;
  VoxelHashMap lookup_;
  VoxelSize size_;
  std::vector<int> floor_z_;
  int lowest_floor_ = 0;
  std::vector<Elevator> elevators_;
};

}  // namespace munes::voxel
