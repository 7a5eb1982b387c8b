#pragma once
// The navigation map as a search graph with static move costs in seconds.
// Nodes [0, V) are the map's voxels (same ids); each elevator stop is two
// nodes: its voxel (the "board" node, reached from a neighbouring floor voxel,
// left only by riding) and an "exit" node (reached only by riding, left only
// to a floor voxel), so no route walks through a car without riding it.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "munes/planning/cost_model.hpp"
#include "munes/voxel/navigation_map.hpp"

namespace munes::planning {

enum class MoveMode : std::uint8_t { kWalk, kStairs, kRide };

/// "walk", "stairs", "elevator".
const char* to_string(MoveMode mode);

struct Edge {
  std::int32_t to = 0;
  /// Seconds. For rides: travel plus doors; the wait depends on the car and is added by the search.
  float cost = 0;
  MoveMode mode = MoveMode::kWalk;
};

class NavGraph {
 public:
  /// Builds edges with the 26-neighbourhood (lengths 1, sqrt 2, sqrt 3 voxels,
  /// scaled per axis); a horizontal diagonal needs both side voxels in S (the
  /// paper's wall rule). Throws InputError on an invalid config.
  NavGraph(const voxel::NavigationMap& map, const PlannerConfig& config);

  const voxel::NavigationMap& map() const { return *map_; }
  const PlannerConfig& config() const { return config_; }

  int node_count() const { return static_cast<int>(offsets_.size()) - 1; }
  std::span<const Edge> edges(int node) const {
    return {edges_.data() + offsets_[node], edges_.data() + offsets_[node + 1]};
  }
  std::size_t edge_count() const { return edges_.size(); }
  const Eigen::Vector3f& position(int node) const { return positions_[node]; }
  int floor(int node) const { return floors_[node]; }

  /// Elevator index of a board or exit node, else -1; stop index within the elevator.
  int elevator_of(int node) const { return stop_elevator_[node]; }
  int stop_of(int node) const { return stop_index_[node]; }
  bool is_exit(int node) const { return node >= voxel_count_; }
  bool is_board(int node) const { return !is_exit(node) && stop_elevator_[node] >= 0; }
  int board_node(int elevator, int stop) const;
  int exit_node(int elevator, int stop) const;

 private:
  const voxel::NavigationMap* map_;
  PlannerConfig config_;
  int voxel_count_ = 0;
  std::vector<std::int64_t> offsets_;
  std::vector<Edge> edges_;
  std::vector<Eigen::Vector3f> positions_;
  std::vector<std::int16_t> floors_;
  std::vector<std::int16_t> stop_elevator_;
  std::vector<std::int16_t> stop_index_;
  std::vector<int> stop_offset_;  // per elevator: first global stop index
  std::vector<int> board_nodes_;  // per global stop
};

}  // namespace munes::planning
