#include "munes/planning/route_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "munes/core/error.hpp"

namespace munes::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct QueueEntry {
  double f;
  double g;
  std::int32_t node;
  std::int32_t layer;
};

// Smallest f first; among equal f the deeper state, which reaches the goal sooner.
struct Later {
  bool operator()(const QueueEntry& a, const QueueEntry& b) const {
    return a.f != b.f ? a.f > b.f : a.g < b.g;
  }
};

}  // namespace

RouteSearch::RouteSearch(const NavGraph& graph) : graph_(&graph), portal_heuristic_(graph) {
  const auto& elevators = graph.map().elevators();
  if (elevators.size() > 64) throw InputError("at most 64 elevators are supported");
  int stops = 0;
  for (const auto& e : elevators) {
    stop_offset_.push_back(stops);
    stops += static_cast<int>(e.stop_z.size());
  }
  wait_travel_.assign(stops, 0.0);
}

std::vector<double> boarding_waits(const NavGraph& graph, const CarFloors& cars) {
  const auto& elevators = graph.map().elevators();
  if (cars.size() != elevators.size())
    throw InputError("expected the car floor of " + std::to_string(elevators.size()) +
                     " elevators, got " + std::to_string(cars.size()));
  const double dz_size = graph.map().voxel_size().z;
  std::vector<double> waits;
  for (std::size_t e = 0; e < elevators.size(); ++e) {
    const auto& served = elevators[e].floors_served;
    if (std::find(served.begin(), served.end(), cars[e]) == served.end())
      throw InputError("elevator " + elevators[e].id + " does not serve floor " +
                       std::to_string(cars[e]));
    const int car_z = graph.map().floor_z(cars[e]);
    for (int stop_z : elevators[e].stop_z)
      waits.push_back(elevator_travel_time(graph.config(), (stop_z - car_z) * dz_size));
  }
  return waits;
}

void RouteSearch::begin(const CarFloors& cars) {
  wait_travel_ = boarding_waits(*graph_, cars);
  if (++generation_ == 0) {  // stamps wrapped: clear them once
    for (auto& layer : layers_) {
      for (NodeState& state : layer->states) state.seen = 0;
    }
    generation_ = 1;
  }
  active_layers_ = 0;
  expanded_ = 0;
  layer_for(0);
}

int RouteSearch::layer_for(std::uint64_t mask) {
  for (int i = 0; i < active_layers_; ++i)
    if (layers_[i]->mask == mask) return i;
  if (active_layers_ == static_cast<int>(layers_.size())) {
    if (layers_.size() >= 255) throw InputError("too many elevator combinations in one leg");
    auto layer = std::make_unique<Layer>();
    const std::size_t n = static_cast<std::size_t>(graph_->node_count());
    layer->states = ZeroedArray<NodeState>(n);
    layers_.push_back(std::move(layer));
  }
  layers_[active_layers_]->mask = mask;
  return active_layers_++;
}

void RouteSearch::run(int start, std::span<const int> goals, int heuristic_goal) {
  const NavGraph& graph = *graph_;
  const bool call_ahead = graph.config().call_ahead;
  const bool informed = heuristic_goal >= 0;
  if (informed) portal_heuristic_.prepare(heuristic_goal, wait_travel_);

  found_.assign(goals.size(), {-1, -1});
  std::size_t remaining = goals.size();
  std::priority_queue<QueueEntry, std::vector<QueueEntry>, Later> queue;
  auto relax = [&](int node, int layer, double g, int parent, int parent_layer) {
    Layer& l = *layers_[layer];
    NodeState& state = l.states[node];
    if (state.seen == generation_ && state.g <= g) return;
    if (layer != 0) {  // (node, no elevator ridden) at least as early dominates
      const NodeState& base = layers_[0]->states[node];
      if (base.seen == generation_ && base.g <= g) return;
    }
    const double h = informed ? portal_heuristic_(node) : 0.0;
    if (h == kInf) return;  // even the relaxed graph cannot reach the goal from here
    state = {g, parent, generation_, static_cast<std::uint8_t>(parent_layer)};
    queue.push({g + h, g, node, layer});
  };
  relax(start, 0, 0.0, -1, 0);

  while (!queue.empty() && remaining > 0) {
    const QueueEntry top = queue.top();
    queue.pop();
    Layer* l = layers_[top.layer].get();
    if (top.g != l->states[top.node].g) continue;  // superseded by a shorter g
    ++expanded_;
    for (std::size_t i = 0; i < goals.size(); ++i)
      if (goals[i] == top.node && found_[i].first < 0) {
        found_[i] = {top.node, top.layer};
        --remaining;
      }
    if (remaining == 0) break;

    const int elevator = graph.is_board(top.node) ? graph.elevator_of(top.node) : -1;
    const std::uint64_t mask = l->mask;
    for (const Edge& edge : graph.edges(top.node)) {
      if (edge.mode != MoveMode::kRide) {
        relax(edge.to, top.layer, top.g + edge.cost, top.node, top.layer);
        continue;
      }
      const std::uint64_t bit = std::uint64_t{1} << elevator;
      if (mask & bit) continue;  // this car was already ridden in this leg
      const double travel = wait_travel_[stop_offset_[elevator] + graph.stop_of(top.node)];
      const double wait = call_ahead ? std::max(0.0, travel - top.g) : travel;
      const int next_layer = layer_for(mask | bit);
      l = layers_[top.layer].get();
      relax(edge.to, next_layer, top.g + wait + edge.cost, top.node, top.layer);
    }
  }
}

RoutePath RouteSearch::path_to(int node, int layer) const {
  RoutePath path;
  while (node >= 0) {
    const Layer& l = *layers_[layer];
    path.nodes.push_back(node);
    const NodeState& state = l.states[node];
    path.times.push_back(state.g);
    const int parent = state.parent;
    layer = state.parent_layer;
    node = parent;
  }
  std::reverse(path.nodes.begin(), path.nodes.end());
  std::reverse(path.times.begin(), path.times.end());
  return path;
}

std::optional<RoutePath> RouteSearch::shortest(int start, int goal, const CarFloors& cars,
                                               bool use_heuristic) {
  begin(cars);
  const int goals[] = {goal};
  run(start, goals, use_heuristic ? goal : -1);
  if (found_[0].first < 0) return std::nullopt;
  return path_to(found_[0].first, found_[0].second);
}

std::vector<std::optional<RoutePath>> RouteSearch::shortest_to_each(int start,
                                                                    std::span<const int> goals,
                                                                    const CarFloors& cars) {
  begin(cars);
  run(start, goals, -1);
  std::vector<std::optional<RoutePath>> paths(goals.size());
  for (std::size_t i = 0; i < goals.size(); ++i)
    if (found_[i].first >= 0) paths[i] = path_to(found_[i].first, found_[i].second);
  return paths;
}

std::vector<bool> RouteSearch::reachable_floors(int start) const {
  std::vector<bool> floors(graph_->map().floor_count(), false), seen(graph_->node_count(), false);
  std::vector<int> stack{start};
  seen[start] = true;
  while (!stack.empty()) {
    const int node = stack.back();
    stack.pop_back();
    if (!graph_->is_exit(node) && graph_->map().voxel(node).kind == voxel::VoxelKind::kFloor)
      floors[graph_->floor(node)] = true;
    for (const Edge& edge : graph_->edges(node))
      if (!seen[edge.to]) {
        seen[edge.to] = true;
        stack.push_back(edge.to);
      }
  }
  return floors;
}

}  // namespace munes::planning
