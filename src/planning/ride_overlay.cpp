#include "munes/planning/ride_overlay.hpp"

#include <algorithm>
#include <limits>
#include <queue>

namespace munes::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

RideOverlay::RideOverlay(const NavGraph& graph, std::vector<int> stops)
    : graph_(&graph), stops_(std::move(stops)) {
  const auto& elevators = graph.map().elevators();
  for (std::size_t e = 0; e < elevators.size(); ++e)
    for (std::size_t k = 0; k < elevators[e].stop_z.size(); ++k) {
      board_nodes_.push_back(graph.board_node(static_cast<int>(e), static_cast<int>(k)));
      exit_nodes_.push_back(graph.exit_node(static_cast<int>(e), static_cast<int>(k)));
      stop_elevator_.push_back(static_cast<int>(e));
    }
  const int s = static_cast<int>(stops_.size()), g = static_cast<int>(board_nodes_.size());
  sources_ = s + g;
  targets_count_ = s + g;
  const std::size_t n = static_cast<std::size_t>(graph.node_count());
  dist_.resize(n);
  parent_.resize(n);
  stamp_.assign(n, 0);
  target_slot_.assign(n, -1);
  int distinct = 0;
  for (int t = 0; t < targets_count_; ++t) {
    const int node = t < s ? stops_[t] : board_nodes_[t - s];
    if (target_slot_[node] < 0) ++distinct;
    target_slot_[node] = t;
  }
  walk_.assign(static_cast<std::size_t>(sources_) * targets_count_, kInf);
  for (int src = 0; src < sources_; ++src) {
    walk_search(src < s ? stops_[src] : exit_nodes_[src - s], distinct);
    for (int t = 0; t < targets_count_; ++t) {
      const int node = t < s ? stops_[t] : board_nodes_[t - s];
      if (stamp_[node] == generation_) walk_[src * targets_count_ + t] = dist_[node];
    }
  }
}

void RideOverlay::walk_search(int source, int target_count) {
  const NavGraph& graph = *graph_;
  if (++generation_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  using Entry = std::pair<double, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  stamp_[source] = generation_;
  dist_[source] = 0;
  parent_[source] = -1;
  queue.push({0.0, source});
  // Unreached targets keep a stale stamp; the caller reads only stamped nodes, so
  // a target is read only once settled: stop when all of them are.
  int remaining = target_count;
  while (!queue.empty() && remaining > 0) {
    const auto [d, node] = queue.top();
    queue.pop();
    if (d != dist_[node]) continue;
    if (target_slot_[node] >= 0) --remaining;
    for (const Edge& e : graph.edges(node)) {
      if (e.mode == MoveMode::kRide) continue;
      const double nd = d + e.cost;
      if (stamp_[e.to] == generation_ && dist_[e.to] <= nd) continue;
      stamp_[e.to] = generation_;
      dist_[e.to] = nd;
      parent_[e.to] = node;
      queue.push({nd, e.to});
    }
  }
  // Nodes pushed but never settled must not be read as distances.
  while (!queue.empty()) {
    const auto [d, node] = queue.top();
    queue.pop();
    if (d == dist_[node] && target_slot_[node] >= 0) stamp_[node] = 0;
  }
}

int RideOverlay::layer_for(std::uint64_t mask) {
  for (std::size_t i = 0; i < layers_.size(); ++i)
    if (layers_[i].mask == mask) return static_cast<int>(i);
  const std::size_t n = stops_.size() + 2 * board_nodes_.size();
  layers_.push_back({mask, std::vector<double>(n, kInf), std::vector<std::int32_t>(n, -1),
                     std::vector<std::int32_t>(n, -1)});
  return static_cast<int>(layers_.size()) - 1;
}

void RideOverlay::search_legs(int from, const CarFloors& cars) {
  const NavGraph& graph = *graph_;
  wait_travel_ = boarding_waits(graph, cars);
  const bool call_ahead = graph.config().call_ahead;
  const int s = static_cast<int>(stops_.size()), g = static_cast<int>(board_nodes_.size());
  layers_.clear();
  layer_for(0);
  settled_.assign(s, {-1, -1});
  int remaining = s;

  struct Entry {
    double g;
    std::int32_t node, layer;
    bool operator>(const Entry& o) const { return g > o.g; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  auto relax = [&](int node, int layer, double time, int parent, int parent_layer) {
    Layer& l = layers_[layer];
    if (l.g[node] <= time) return;
    if (layer != 0 && layers_[0].g[node] <= time) return;  // no car ridden and as early
    l.g[node] = time;
    l.parent[node] = parent;
    l.parent_layer[node] = parent_layer;
    queue.push({time, node, layer});
  };
  relax(from, 0, 0.0, -1, -1);
  while (!queue.empty() && remaining > 0) {
    const Entry top = queue.top();
    queue.pop();
    if (top.g != layers_[top.layer].g[top.node]) continue;
    if (top.node < s) {
      // Every stop at the same graph node is settled at once.
      for (int i = 0; i < s; ++i)
        if (stops_[i] == stops_[top.node] && settled_[i].first < 0) {
          settled_[i] = {top.layer, top.node};
          --remaining;
        }
    }
    if (top.node >= s && top.node < s + g) {  // board: ride to every other stop of the car
      const int k = top.node - s, e = stop_elevator_[k];
      const std::uint64_t mask = layers_[top.layer].mask, bit = std::uint64_t{1} << e;
      if (mask & bit) continue;
      const double travel = wait_travel_[k];
      const double wait = call_ahead ? std::max(0.0, travel - top.g) : travel;
      const int next = layer_for(mask | bit);
      for (const Edge& edge : graph.edges(board_nodes_[k])) {
        if (edge.mode != MoveMode::kRide) continue;
        const int exit = static_cast<int>(
            std::find(exit_nodes_.begin(), exit_nodes_.end(), edge.to) - exit_nodes_.begin());
        relax(s + g + exit, next, top.g + wait + edge.cost, top.node, top.layer);
      }
      continue;
    }
    const int src = top.node < s ? top.node : top.node - g;
    const double* row = walk_.data() + static_cast<std::size_t>(src) * targets_count_;
    for (int t = 0; t < targets_count_; ++t)
      if (row[t] < kInf && t != top.node) relax(t, top.layer, top.g + row[t], top.node, top.layer);
  }
}

std::vector<RideOverlay::LegTime> RideOverlay::legs_from(int from, const CarFloors& cars) {
  search_legs(from, cars);
  const int s = static_cast<int>(stops_.size()), g = static_cast<int>(board_nodes_.size());
  std::vector<LegTime> legs;
  for (int i = 0; i < s; ++i) {
    auto [layer, node] = settled_[i];
    if (layer < 0) {
      legs.push_back({kInf, cars});
      continue;
    }
    LegTime leg{layers_[layer].g[node], cars};
    while (node >= 0) {
      const Layer& l = layers_[layer];
      const int parent = l.parent[node];
      if (node >= s + g) {  // reached by a ride: the car stays where the robot got out
        const int exit = exit_nodes_[node - s - g];
        leg.cars_after[graph_->elevator_of(exit)] = graph_->floor(exit);
      }
      layer = l.parent_layer[node];
      node = parent;
    }
    legs.push_back(std::move(leg));
  }
  return legs;
}

std::optional<RoutePath> RideOverlay::path(int from, int to, const CarFloors& cars) {
  search_legs(from, cars);
  if (settled_[to].first < 0) return std::nullopt;
  const int s = static_cast<int>(stops_.size()), g = static_cast<int>(board_nodes_.size());
  std::vector<std::pair<int, double>> hops;  // overlay node, arrival time; goal first
  for (auto [layer, node] = settled_[to]; node >= 0;) {
    const Layer& l = layers_[layer];
    hops.push_back({node, l.g[node]});
    layer = l.parent_layer[node];
    node = l.parent[node];
  }
  std::reverse(hops.begin(), hops.end());
  auto graph_node = [&](int node) {
    return node < s       ? stops_[node]
           : node < s + g ? board_nodes_[node - s]
                          : exit_nodes_[node - s - g];
  };
  RoutePath route;
  route.nodes.push_back(graph_node(hops[0].first));
  route.times.push_back(0.0);
  int distinct = 0;
  for (int slot : target_slot_) distinct += slot >= 0;
  for (std::size_t i = 1; i < hops.size(); ++i) {
    const int u = hops[i - 1].first, v = hops[i].first;
    if (u >= s && u < s + g) {  // a ride
      route.nodes.push_back(graph_node(v));
      route.times.push_back(hops[i].second);
      continue;
    }
    // Replay the ride-free search the walk time came from; it is deterministic.
    walk_search(graph_node(u), distinct);
    std::vector<int> walk;
    for (int node = graph_node(v); node != graph_node(u); node = parent_[node])
      walk.push_back(node);
    for (auto it = walk.rbegin(); it != walk.rend(); ++it) {
      route.nodes.push_back(*it);
      route.times.push_back(hops[i - 1].second + dist_[*it]);
    }
  }
  return route;
}

}  // namespace munes::planning
