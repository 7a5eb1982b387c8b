#pragma once
// One verb: plan a leg from "F:x,y" to "F:x,y" given where the cars wait.
#include <stdexcept>
#include <string>
#include <vector>

#include "munes/planning/itinerary.hpp"
#include "munes/planning/nav_graph.hpp"
#include "munes/planning/route_search.hpp"

namespace munes::planning {

/// A floor number (as the user sees it: index + map lowest_floor) and a metric position on it.
struct Location {
  int floor = 0;
  double x = 0;
  double y = 0;
};

/// Parses "F:x,y"; throws munes::InputError.
Location parse_location(const std::string& text);
/// "F:x,y" with the shortest exact decimal form.
std::string to_string(const Location& location);

/// The goal cannot be reached from the start (the CLI exits with kNoRoute).
class NoRouteError : public std::runtime_error {
 public:
  explicit NoRouteError(const std::string& what) : std::runtime_error(what) {}
};

class Planner {
 public:
  /// Throws InputError on an invalid config.
  Planner(const voxel::NavigationMap& map, const PlannerConfig& config);

  const NavGraph& graph() const { return graph_; }
  RouteSearch& search() { return search_; }

  /// The car floors stored in the map (Elevator::current_floor).
  CarFloors map_cars() const;
  /// Applies "ID=FLOOR" assignments (the CLI's --elevator) to cars; throws InputError.
  CarFloors with_assignments(CarFloors cars, const std::vector<std::string>& assignments) const;

  /// The floor voxel at a location; throws InputError naming the nearest free voxel.
  int node_at(const Location& location, const std::string& role) const;

  /// Fastest leg; throws NoRouteError when the goal is not reachable.
  Leg plan(const Location& from, const Location& to, const CarFloors& cars);
  Leg plan_nodes(int from, int to, const CarFloors& cars, std::string from_label,
                 std::string to_label);

  /// "no route: ..." explaining why goal cannot be reached from start.
  std::string no_route_message(int start, int goal) const;

 private:
  NavGraph graph_;
  RouteSearch search_;
};

}  // namespace munes::planning
