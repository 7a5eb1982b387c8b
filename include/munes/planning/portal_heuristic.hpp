#pragma once
// An A* heuristic that knows a floor can only be left through its portals.
//
// Portals are the nodes that are not floor voxels: stairs voxels, elevator
// board and exit nodes. For one goal, H(p) is the shortest time from portal p
// to the goal in a relaxed graph: the real edges between portals (stairs
// steps, rides with the wait at boarding, or no wait when calling ahead),
// and "walk across floor f" edges from every portal that leads onto floor f
// to every portal entered from floor f, weighted by the straight-line lower
// bound. A floor voxel n on floor f gets
//   h(n) = min( lb(n, goal) if the goal is on f,  min over portals q entered from f of lb(n, q) +
//   H(q) ).
// Every relaxed edge is at most the real time, so h is admissible; the walk
// edges obey the triangle inequality of lb, so h is consistent. Unlike the
// straight-line bound it charges the detour to a lift and its waiting time.
#include <cstdint>
#include <span>
#include <vector>

#include "munes/planning/nav_graph.hpp"
#include "munes/planning/zeroed_array.hpp"

namespace munes::planning {

class PortalHeuristic {
 public:
  explicit PortalHeuristic(const NavGraph& graph);

  /// Lower bounds towards goal; wait_per_stop[global stop] is the wait at
  /// boarding (ignored, taken as 0, when the config calls ahead).
  void prepare(int goal, std::span<const double> wait_per_stop);
  /// Lower bound on the time from node to the goal of the last prepare();
  /// infinity when the goal cannot be reached even in the relaxed graph.
  double operator()(int node);

  /// Number of portals (nodes that are not floor voxels and have edges).
  int portal_count() const { return static_cast<int>(portal_nodes_.size()); }

 private:
  struct PortalEdge {
    std::int32_t from;  // portal index (reverse adjacency)
    float cost;
    std::int32_t stop;  // global stop of a ride's board node, else -1
  };
  struct FloorPortal {
    float x, y, z;
    double h;
  };
  double lower_bound(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const;

  const NavGraph* graph_;
  std::vector<std::int32_t> portal_of_;  // per node: portal index or -1 (floor voxel)
  std::vector<std::int32_t> portal_nodes_;
  std::vector<std::int64_t> reverse_offsets_;
  std::vector<PortalEdge> reverse_edges_;
  // Per floor: portals entered from it (in) and portals leading onto it (out).
  std::vector<std::vector<std::int32_t>> floor_in_, floor_out_;
  // Per portal: the floors it is entered from.
  std::vector<std::vector<std::int32_t>> entered_from_;
  std::vector<std::int32_t> stop_of_board_;  // per node: global stop of a board node, else -1

  // Per query.
  std::vector<double> portal_h_;
  std::vector<std::vector<FloorPortal>> floor_targets_;  // per floor: in-portals by rising h
  int goal_ = -1;
  int goal_floor_ = -1;  // floor of the goal if it is a floor voxel, else -1
  struct Cached {
    double h;
    std::uint32_t stamp;  // valid where stamp == generation_
  };
  ZeroedArray<Cached> cache_;
  std::uint32_t generation_ = 0;
  double inv_horizontal_speed_ = 1, inv_vertical_speed_ = 1, inv_max_speed_ = 1;
};

}  // namespace munes::planning
