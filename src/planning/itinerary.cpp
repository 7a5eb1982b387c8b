#include "munes/planning/itinerary.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace munes::planning {
namespace {

MoveMode move_mode(const NavGraph& graph, int from, int to) {
  if (graph.is_board(from) && graph.is_exit(to)) return MoveMode::kRide;
  for (int node : {from, to})
    if (!graph.is_exit(node) && graph.map().voxel(node).kind == voxel::VoxelKind::kStairs)
      return MoveMode::kStairs;
  return MoveMode::kWalk;
}

Eigen::Vector3d point(const NavGraph& graph, int node) {
  return graph.position(node).cast<double>();
}

}  // namespace

CarFloors cars_after(const NavGraph& graph, const RoutePath& path, CarFloors cars) {
  for (std::size_t i = 0; i + 1 < path.nodes.size(); ++i)
    if (move_mode(graph, path.nodes[i], path.nodes[i + 1]) == MoveMode::kRide)
      cars[graph.elevator_of(path.nodes[i + 1])] = graph.floor(path.nodes[i + 1]);
  return cars;
}

Leg make_leg(const NavGraph& graph, const RoutePath& path, const CarFloors& cars_before,
             std::string from, std::string to) {
  Leg leg;
  leg.from = std::move(from);
  leg.to = std::move(to);
  leg.time_s = path.time_s();
  leg.cars_before = cars_before;
  leg.cars_after = cars_after(graph, path, cars_before);
  const PlannerConfig& config = graph.config();
  const double dz_size = graph.map().voxel_size().z;
  const int base = graph.map().lowest_floor();  // segments report floor numbers

  for (std::size_t i = 0; i + 1 < path.nodes.size(); ++i) {
    const int a = path.nodes[i], b = path.nodes[i + 1];
    const MoveMode mode = move_mode(graph, a, b);
    if (leg.segments.empty() || leg.segments.back().mode != mode || mode == MoveMode::kRide) {
      Segment s;
      s.mode = mode;
      s.t_start_s = path.times[i];
      s.floor_start = graph.floor(a) + base;
      s.points.push_back(point(graph, a));
      leg.segments.push_back(std::move(s));
    }
    Segment& s = leg.segments.back();
    s.t_end_s = path.times[i + 1];
    s.floor_end = graph.floor(b) + base;
    s.length_m += (point(graph, b) - point(graph, a)).norm();
    s.points.push_back(point(graph, b));
    if (mode == MoveMode::kRide) {
      const int e = graph.elevator_of(b);
      const auto& elevator = graph.map().elevators()[e];
      s.elevator = elevator.id;
      s.call_floor = cars_before[e] + base;
      s.board_floor = graph.floor(a) + base;
      s.exit_floor = graph.floor(b) + base;
      const double car_dz =
          (graph.map().floor_z(graph.floor(a)) - graph.map().floor_z(cars_before[e])) * dz_size;
      const double travel = elevator_travel_time(config, car_dz);
      s.wait_s = config.call_ahead ? std::max(0.0, travel - s.t_start_s) : travel;
      s.door_s = 2.0 * config.elevator_door_time;
      // The ride is what remains, so the three parts add up to the segment exactly.
      s.ride_s = (s.t_end_s - s.t_start_s) - s.wait_s - s.door_s;
    }
  }
  return leg;
}

nlohmann::json itinerary_json(const std::vector<Leg>& legs, const std::vector<int>& order) {
  nlohmann::json out{{"format", "munes.itinerary/1"}, {"frame", "map"}};
  double total = 0;
  out["legs"] = nlohmann::json::array();
  for (const Leg& leg : legs) {
    nlohmann::json l{{"from", leg.from}, {"to", leg.to}, {"time_s", leg.time_s}};
    l["segments"] = nlohmann::json::array();
    for (const Segment& s : leg.segments) {
      nlohmann::json j{{"mode", to_string(s.mode)},    {"t_start_s", total + s.t_start_s},
                       {"t_end_s", total + s.t_end_s}, {"length_m", s.length_m},
                       {"floor_start", s.floor_start}, {"floor_end", s.floor_end}};
      nlohmann::json points = nlohmann::json::array();
      for (const auto& p : s.points) points.push_back({p.x(), p.y(), p.z()});
      j["points"] = std::move(points);
      if (s.mode == MoveMode::kRide) {
        j["elevator"] = s.elevator;
        j["call_floor"] = s.call_floor;
        j["board_floor"] = s.board_floor;
        j["exit_floor"] = s.exit_floor;
        j["wait_s"] = s.wait_s;
        j["door_s"] = s.door_s;
        j["ride_s"] = s.ride_s;
      }
      l["segments"].push_back(std::move(j));
    }
    total += leg.time_s;
    out["legs"].push_back(std::move(l));
  }
  out["total_time_s"] = total;
  out["order"] = order;
  return out;
}

}  // namespace munes::planning
