#pragma once
// Time-optimal search over the navigation graph: A* with an admissible,
// consistent heuristic in seconds (PortalHeuristic), or Dijkstra (one goal or many).
//
// The search state is (node, set of elevators already ridden in this leg).
// Wait times come from the car floors at the start of the leg, so a car may
// be boarded at most once per leg: riding one car twice is never faster than
// riding it once straight through (the car would have to come back), and
// without the set the search could pretend the car is still where it was.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "munes/planning/nav_graph.hpp"
#include "munes/planning/portal_heuristic.hpp"
#include "munes/planning/zeroed_array.hpp"

namespace munes::planning {

/// Floor index of each elevator's car, in the order of NavigationMap::elevators().
using CarFloors = std::vector<int>;

/// Per global stop (elevators in map order, then their stops): the time the car
/// needs to come there from its floor, the wait at boarding. Throws InputError
/// on a wrong number of cars or a floor a car does not serve.
std::vector<double> boarding_waits(const NavGraph& graph, const CarFloors& cars);

struct RoutePath {
  std::vector<int> nodes;     // start ... goal
  std::vector<double> times;  // arrival time at each node since the leg start [s]
  double time_s() const { return times.empty() ? 0.0 : times.back(); }
};

class RouteSearch {
 public:
  /// Throws InputError if the map has more than 64 elevators.
  explicit RouteSearch(const NavGraph& graph);

  /// Fastest route start -> goal given the car floors; nullopt when unreachable.
  /// use_heuristic = false runs plain Dijkstra (same answer, more work).
  std::optional<RoutePath> shortest(int start, int goal, const CarFloors& cars,
                                    bool use_heuristic = true);
  /// Dijkstra from start until every goal is settled; one entry per goal.
  std::vector<std::optional<RoutePath>> shortest_to_each(int start, std::span<const int> goals,
                                                         const CarFloors& cars);
  /// Floors with a node reachable from start (ignoring time), for error messages.
  std::vector<bool> reachable_floors(int start) const;

  /// Search states expanded by the last call.
  std::size_t expanded() const { return expanded_; }

 private:
  // One node's search state, valid where seen == generation; together so a
  // relaxation touches one cache line.
  struct NodeState {
    double g;
    std::int32_t parent;
    std::uint32_t seen;
    std::uint8_t parent_layer;
  };
  // Search states for one set of ridden elevators.
  struct Layer {
    std::uint64_t mask = 0;
    ZeroedArray<NodeState> states;
  };
  void begin(const CarFloors& cars);
  int layer_for(std::uint64_t mask);
  void run(int start, std::span<const int> goals, int heuristic_goal);
  RoutePath path_to(int node, int layer) const;

  const NavGraph* graph_;
  std::vector<std::unique_ptr<Layer>> layers_;
  int active_layers_ = 0;
  std::uint32_t generation_ = 0;
  std::vector<double> wait_travel_;  // per board node's global stop: car travel to it [s]
  std::vector<int> stop_offset_;
  std::vector<std::pair<int, int>> found_;  // per goal: (node, layer) or (-1, -1)
  std::size_t expanded_ = 0;
  PortalHeuristic portal_heuristic_;
};

}  // namespace munes::planning
