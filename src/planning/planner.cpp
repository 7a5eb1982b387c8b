#include "munes/planning/planner.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "munes/core/error.hpp"

namespace munes::planning {
namespace {

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

bool parse_double(const std::string& s, double& out) {
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(out);
}

}  // namespace

Location parse_location(const std::string& text) {
  const auto colon = text.find(':'), comma = text.find(',');
  Location loc;
  if (colon == std::string::npos || comma == std::string::npos || comma < colon)
    throw InputError("location '" + text + "' is not of the form F:x,y");
  const std::string f = text.substr(0, colon), x = text.substr(colon + 1, comma - colon - 1),
                    y = text.substr(comma + 1);
  auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), loc.floor);
  if (ec != std::errc() || end != f.data() + f.size() || !parse_double(x, loc.x) ||
      !parse_double(y, loc.y))
    throw InputError("location '" + text + "' is not of the form F:x,y (integer floor, metres)");
  return loc;
}

std::string to_string(const Location& l) {
  return std::to_string(l.floor) + ":" + number(l.x) + "," + number(l.y);
}

Planner::Planner(const voxel::NavigationMap& map, const PlannerConfig& config)
    : graph_(map, config), search_(graph_) {}

CarFloors Planner::map_cars() const {
  CarFloors cars;
  for (const auto& e : graph_.map().elevators()) cars.push_back(e.current_floor);
  return cars;
}

CarFloors Planner::with_assignments(CarFloors cars,
                                    const std::vector<std::string>& assignments) const {
  const auto& map = graph_.map();
  if (cars.size() != map.elevators().size())
    throw InputError("expected the car floor of " + std::to_string(map.elevators().size()) +
                     " elevators, got " + std::to_string(cars.size()));
  for (const std::string& a : assignments) {
    const auto eq = a.find('=');
    int floor = 0;
    const char* begin = a.data() + (eq == std::string::npos ? 0 : eq + 1);
    auto [end, ec] = std::from_chars(begin, a.data() + a.size(), floor);
    if (eq == std::string::npos || ec != std::errc() || end != a.data() + a.size())
      throw InputError("elevator assignment '" + a + "' is not of the form ID=FLOOR");
    const int e = map.elevator_index(a.substr(0, eq));
    if (e < 0)
      throw InputError("no elevator " + a.substr(0, eq) + " in the map (it has " +
                       std::to_string(map.elevators().size()) + ")");
    const auto& served = map.elevators()[e].floors_served;
    if (std::find(served.begin(), served.end(), floor - map.lowest_floor()) == served.end())
      throw InputError("elevator " + map.elevators()[e].id + " does not serve floor " +
                       std::to_string(floor));
    cars[e] = floor - map.lowest_floor();
  }
  return cars;
}

int Planner::node_at(const Location& l, const std::string& role) const {
  const auto& map = graph_.map();
  const int f = l.floor - map.lowest_floor();
  if (f < 0 || f >= map.floor_count())
    throw InputError(role + " " + to_string(l) + " is on floor " + std::to_string(l.floor) +
                     ", but the map has floors " + std::to_string(map.lowest_floor()) + ".." +
                     std::to_string(map.lowest_floor() + map.floor_count() - 1));
  const int id = map.find(map.index_on_floor(f, l.x, l.y));
  if (id >= 0 && map.voxel(id).kind == voxel::VoxelKind::kFloor) return id;
  const int nearest = map.nearest_floor_voxel(f, l.x, l.y);
  const Eigen::Vector3d p = map.position(map.voxel(nearest).index);
  throw InputError(role + " " + to_string(l) + " is not on a free floor voxel; the nearest is " +
                   to_string({l.floor, p.x(), p.y()}));
}

std::string Planner::no_route_message(int start, int goal) const {
  const int base = graph_.map().lowest_floor();
  const int sf = graph_.floor(start) + base, gf = graph_.floor(goal) + base;
  if (sf == gf && search_.reachable_floors(start)[gf - base])
    return "no route: floor " + std::to_string(gf) +
           " has separate parts and the goal is not in the start's part";
  std::string why = graph_.config().allow_stairs
                        ? "no stairs or elevator links them"
                        : "stairs are forbidden and no elevator links them";
  return "no route: floor " + std::to_string(gf) + " is not connected to floor " +
         std::to_string(sf) + " (" + why + ")";
}

Leg Planner::plan_nodes(int from, int to, const CarFloors& cars, std::string from_label,
                        std::string to_label) {
  auto path = search_.shortest(from, to, cars);
  if (!path) throw NoRouteError(no_route_message(from, to));
  return make_leg(graph_, *path, cars, std::move(from_label), std::move(to_label));
}

Leg Planner::plan(const Location& from, const Location& to, const CarFloors& cars) {
  return plan_nodes(node_at(from, "start"), node_at(to, "goal"), cars, to_string(from),
                    to_string(to));
}

}  // namespace munes::planning
