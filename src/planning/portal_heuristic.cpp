#include "munes/planning/portal_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace munes::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Edge costs are stored as float; shrinking the straight-line bound by far more
// than float rounding keeps it below every real edge.
constexpr double kShrink = 1.0 - 1e-6;

bool is_floor_voxel(const NavGraph& graph, int node) {
  return !graph.is_exit(node) && graph.map().voxel(node).kind == voxel::VoxelKind::kFloor;
}

void sort_unique(std::vector<std::int32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

PortalHeuristic::PortalHeuristic(const NavGraph& graph) : graph_(&graph) {
  const int n = graph.node_count();
  const int floors = graph.map().floor_count();
  portal_of_.assign(n, -1);
  std::vector<char> floor_voxel(n);
  auto add_portal = [&](int node) {
    portal_of_[node] = static_cast<std::int32_t>(portal_nodes_.size());
    portal_nodes_.push_back(node);
  };
  for (int node = 0; node < n; ++node) {
    floor_voxel[node] = is_floor_voxel(graph, node);
    if (!floor_voxel[node] && !graph.edges(node).empty()) add_portal(node);
  }
  // One pass over the floor voxels' edges: the portals each floor enters (a
  // board without rides has no edges but is still entered).
  floor_in_.assign(floors, {});
  floor_out_.assign(floors, {});
  for (int node = 0; node < n; ++node) {
    if (!floor_voxel[node]) continue;
    for (const Edge& e : graph.edges(node)) {
      if (floor_voxel[e.to]) continue;
      if (portal_of_[e.to] < 0) add_portal(e.to);
      floor_in_[graph.floor(node)].push_back(portal_of_[e.to]);
    }
  }
  const int portals = portal_count();

  std::vector<int> stop_offset;
  int stops = 0;
  for (const auto& e : graph.map().elevators()) {
    stop_offset.push_back(stops);
    stops += static_cast<int>(e.stop_z.size());
  }
  entered_from_.assign(portals, {});
  std::vector<std::pair<std::int32_t, PortalEdge>> reverse;  // (to, edge with from)
  for (int p = 0; p < portals; ++p) {
    const int node = portal_nodes_[p];
    for (const Edge& e : graph.edges(node)) {
      const int q = portal_of_[e.to];
      if (q < 0) {
        floor_out_[graph.floor(e.to)].push_back(p);
        continue;
      }
      const int stop = e.mode == MoveMode::kRide
                           ? stop_offset[graph.elevator_of(node)] + graph.stop_of(node)
                           : -1;
      reverse.push_back({q, {p, e.cost, stop}});
    }
  }
  for (int f = 0; f < floors; ++f) {
    sort_unique(floor_in_[f]);
    sort_unique(floor_out_[f]);
    for (int q : floor_in_[f]) entered_from_[q].push_back(f);
  }
  std::stable_sort(reverse.begin(), reverse.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  reverse_offsets_.assign(portals + 1, 0);
  for (const auto& r : reverse) ++reverse_offsets_[r.first + 1];
  for (int p = 0; p < portals; ++p) reverse_offsets_[p + 1] += reverse_offsets_[p];
  for (const auto& r : reverse) reverse_edges_.push_back(r.second);

  const PlannerConfig& c = graph.config();
  const double stairs = c.allow_stairs ? c.effective_stairs_speed() : 0.0;
  inv_horizontal_speed_ = 1.0 / std::max(c.robot_speed, stairs);
  inv_vertical_speed_ = 1.0 / std::max(c.elevator_speed, stairs);
  inv_max_speed_ = 1.0 / std::max({c.robot_speed, stairs, c.elevator_speed});
  portal_h_.assign(portals, kInf);
  floor_targets_.assign(floors, {});
  cache_ = ZeroedArray<Cached>(static_cast<std::size_t>(n));
}

double PortalHeuristic::lower_bound(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const {
  const Eigen::Vector3f d = a - b;
  const double dx = d.x(), dy = d.y(), dz = d.z();
  const double horizontal2 = dx * dx + dy * dy;
  return kShrink * std::max({std::sqrt(horizontal2) * inv_horizontal_speed_,
                             std::abs(dz) * inv_vertical_speed_,
                             std::sqrt(horizontal2 + dz * dz) * inv_max_speed_});
}

void PortalHeuristic::prepare(int goal, std::span<const double> wait_per_stop) {
  const NavGraph& graph = *graph_;
  const bool call_ahead = graph.config().call_ahead;
  goal_ = goal;
  goal_floor_ = is_floor_voxel(graph, goal) ? graph.floor(goal) : -1;
  if (++generation_ == 0) {
    for (Cached& c : cache_) c.stamp = 0;
    generation_ = 1;
  }
  std::fill(portal_h_.begin(), portal_h_.end(), kInf);

  // Reverse Dijkstra over the relaxed portal graph from the goal.
  using Entry = std::pair<double, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  auto relax = [&](int p, double h) {
    if (h < portal_h_[p]) {
      portal_h_[p] = h;
      queue.push({h, p});
    }
  };
  if (goal_floor_ >= 0) {
    const Eigen::Vector3f& target = graph.position(goal);
    for (int p : floor_out_[goal_floor_])
      relax(p, lower_bound(graph.position(portal_nodes_[p]), target));
  } else if (portal_of_[goal] >= 0) {
    relax(portal_of_[goal], 0.0);
  }
  while (!queue.empty()) {
    const auto [h, q] = queue.top();
    queue.pop();
    if (h != portal_h_[q]) continue;
    for (std::int64_t i = reverse_offsets_[q]; i < reverse_offsets_[q + 1]; ++i) {
      const PortalEdge& e = reverse_edges_[i];
      const double wait = e.stop >= 0 && !call_ahead ? wait_per_stop[e.stop] : 0.0;
      relax(e.from, h + wait + e.cost);
    }
    const Eigen::Vector3f& at = graph.position(portal_nodes_[q]);
    for (int f : entered_from_[q])
      for (int p : floor_out_[f]) relax(p, h + lower_bound(graph.position(portal_nodes_[p]), at));
  }

  for (std::size_t f = 0; f < floor_targets_.size(); ++f) {
    auto& targets = floor_targets_[f];
    targets.clear();
    for (int q : floor_in_[f]) {
      if (portal_h_[q] == kInf) continue;
      const Eigen::Vector3f& p = graph.position(portal_nodes_[q]);
      targets.push_back({p.x(), p.y(), p.z(), portal_h_[q]});
    }
    std::sort(targets.begin(), targets.end(),
              [](const FloorPortal& a, const FloorPortal& b) { return a.h < b.h; });
  }
}

double PortalHeuristic::operator()(int node) {
  Cached& cached = cache_[node];
  if (cached.stamp == generation_) return cached.h;
  const NavGraph& graph = *graph_;
  double h = kInf;
  if (portal_of_[node] >= 0) {
    h = portal_h_[portal_of_[node]];
  } else if (node == goal_) {
    h = 0.0;
  } else if (is_floor_voxel(graph, node)) {
    const int f = graph.floor(node);
    const Eigen::Vector3f& at = graph.position(node);
    if (f == goal_floor_) h = lower_bound(at, graph.position(goal_));
    for (const FloorPortal& t : floor_targets_[f]) {
      if (t.h >= h) break;  // sorted by h, and the bound is never negative
      h = std::min(h, t.h + lower_bound(at, {t.x, t.y, t.z}));
    }
  }
  cached = {h, generation_};
  return h;
}

}  // namespace munes::planning
