#pragma once
// Exact leg times between a fixed set of stops, for many car states.
//
// A route is walking and stairs (which do not depend on the cars) between
// rides. The overlay searches once, without ride edges, the walk times from
// every stop and every elevator exit to every stop and every board node; a
// leg for given car floors is then a search over stops, boards and exits
// only, with each ride's wait from where its car is (the same states as
// RouteSearch: node and set of cars ridden, each car boarded once per leg).
// Tours ask for hundreds of legs between the same stops, each a full search
// of the map without it.
#include <cstdint>
#include <optional>
#include <vector>

#include "munes/planning/route_search.hpp"

namespace munes::planning {

class RideOverlay {
 public:
  /// stops: graph nodes. Runs one ride-free search per stop and per exit node.
  RideOverlay(const NavGraph& graph, std::vector<int> stops);

  struct LegTime {
    double time_s;  // infinity when unreachable
    CarFloors cars_after;
  };
  /// Fastest leg from stops[from] to every stop given the car floors.
  std::vector<LegTime> legs_from(int from, const CarFloors& cars);
  /// The full route of the leg stops[from] -> stops[to] that legs_from timed; nullopt if none.
  std::optional<RoutePath> path(int from, int to, const CarFloors& cars);

 private:
  struct Layer {
    std::uint64_t mask;
    std::vector<double> g;
    std::vector<std::int32_t> parent;  // overlay node
    std::vector<std::int32_t> parent_layer;
  };
  // Ride-free Dijkstra from graph node source; fills dist_/parent_ for the nodes it settles
  // and stops once every node marked in targets_ is settled.
  void walk_search(int source, int target_count);
  void search_legs(int from, const CarFloors& cars);
  int layer_for(std::uint64_t mask);

  const NavGraph* graph_;
  std::vector<int> stops_;
  std::vector<int> board_nodes_, exit_nodes_;  // per global stop
  std::vector<int> stop_elevator_;             // per global stop
  int sources_ = 0, targets_count_ = 0;        // sources: stops, exits; targets: stops, boards
  std::vector<double> walk_;                   // [source * targets_count_ + target]
  // Ride-free search scratch.
  std::vector<double> dist_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint32_t> stamp_;
  std::vector<std::int32_t> target_slot_;  // per graph node: target index or -1
  std::uint32_t generation_ = 0;
  // Overlay search (nodes: stops, then boards, then exits).
  std::vector<Layer> layers_;
  std::vector<double> wait_travel_;
  std::vector<std::pair<int, int>> settled_;  // per stop: (layer, overlay node) or (-1, -1)
};

}  // namespace munes::planning
