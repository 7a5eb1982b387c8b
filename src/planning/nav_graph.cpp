#include "munes/planning/nav_graph.hpp"

#include <algorithm>
#include <cmath>

namespace munes::planning {

using voxel::VoxelIndex;
using voxel::VoxelKind;

const char* to_string(MoveMode mode) {
  switch (mode) {
    case MoveMode::kWalk:
      return "walk";
    case MoveMode::kStairs:
      return "stairs";
    case MoveMode::kRide:
      return "elevator";
  }
  return "?";
}

namespace {

struct PendingEdge {
  std::int32_t from;
  Edge edge;
};

}  // namespace

NavGraph::NavGraph(const voxel::NavigationMap& map, const PlannerConfig& config)
    : map_(&map), config_(config) {
  config_.validate();
  const auto& voxels = map.voxels();
  voxel_count_ = static_cast<int>(voxels.size());
  const auto& elevators = map.elevators();

  // Stops: global numbering, board node = the elevator voxel at the stop.
  int stop_count = 0;
  for (const auto& e : elevators) {
    stop_offset_.push_back(stop_count);
    stop_count += static_cast<int>(e.stop_z.size());
  }
  const int n = voxel_count_ + stop_count;
  stop_elevator_.assign(n, -1);
  stop_index_.assign(n, -1);
  positions_.resize(n);
  floors_.resize(n);
  for (int i = 0; i < voxel_count_; ++i) {
    positions_[i] = map.position(voxels[i].index).cast<float>();
    floors_[i] = static_cast<std::int16_t>(voxels[i].floor);
  }
  for (std::size_t e = 0; e < elevators.size(); ++e)
    for (std::size_t k = 0; k < elevators[e].stop_z.size(); ++k) {
      const int board = map.find({elevators[e].x, elevators[e].y, elevators[e].stop_z[k]});
      const int exit = voxel_count_ + stop_offset_[e] + static_cast<int>(k);
      board_nodes_.push_back(board);
      for (int node : {board, exit}) {
        stop_elevator_[node] = static_cast<std::int16_t>(e);
        stop_index_[node] = static_cast<std::int16_t>(k);
        floors_[node] = static_cast<std::int16_t>(elevators[e].floors_served[k]);
      }
      positions_[exit] = positions_[board];
    }

  const voxel::VoxelSize size = map.voxel_size();
  const double walk_speed = config_.robot_speed, stairs_speed = config_.effective_stairs_speed();
  auto length = [&](int dx, int dy, int dz) {
    return std::sqrt(dx * dx * size.x * size.x + dy * dy * size.y * size.y +
                     dz * dz * size.z * size.z);
  };
  // Wall rule: a horizontal diagonal needs both side voxels in S (at either end's height).
  auto sides_free = [&](VoxelIndex a, int dx, int dy, int dz) {
    if (dx == 0 || dy == 0) return true;
    auto in_s = [&](int x, int y) {
      return map.contains({x, y, a.z}) || (dz != 0 && map.contains({x, y, a.z + dz}));
    };
    return in_s(a.x + dx, a.y) && in_s(a.x, a.y + dy);
  };

  // Edges into floor voxels from stairs, and out of exit nodes, are found
  // while visiting the other end; they are appended when their source comes up.
  std::vector<PendingEdge> pending;
  offsets_.reserve(n + 1);
  offsets_.push_back(0);
  edges_.reserve(static_cast<std::size_t>(voxel_count_) * 8);
  std::size_t next_pending = 0;
  auto flush_pending = [&](int node) {
    while (next_pending < pending.size() && pending[next_pending].from == node)
      edges_.push_back(pending[next_pending++].edge);
  };
  for (int i = 0; i < voxel_count_; ++i) {
    const voxel::Voxel& v = voxels[i];
    if (v.kind != VoxelKind::kStairs || !config_.allow_stairs) continue;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;  // no climbing straight up
          const int j = map.find({v.index.x + dx, v.index.y + dy, v.index.z + dz});
          if (j < 0 || voxels[j].kind != VoxelKind::kFloor) continue;
          if (!sides_free(v.index, dx, dy, dz)) continue;
          const float cost = static_cast<float>(length(dx, dy, dz) / stairs_speed);
          pending.push_back({j, {i, cost, MoveMode::kStairs}});
        }
  }
  // Walks out of each exit node: to the floor voxels next to its board voxel
  // (found from the few boards rather than from every floor voxel).
  for (std::size_t e = 0; e < elevators.size(); ++e)
    for (std::size_t k = 0; k < elevators[e].stop_z.size(); ++k) {
      const VoxelIndex b{elevators[e].x, elevators[e].y, elevators[e].stop_z[k]};
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const VoxelIndex from{b.x - dx, b.y - dy, b.z};  // the floor voxel stepping (dx, dy) in
          const int i = map.find(from);
          if (i < 0 || voxels[i].kind != VoxelKind::kFloor || !sides_free(from, dx, dy, 0))
            continue;
          const float cost = static_cast<float>(length(dx, dy, 0) / walk_speed);
          pending.push_back(
              {exit_node(static_cast<int>(e), static_cast<int>(k)), {i, cost, MoveMode::kWalk}});
        }
    }
  // Per source in ascending target order: the order the edges had when found voxel by voxel.
  std::sort(pending.begin(), pending.end(), [](const PendingEdge& a, const PendingEdge& b) {
    return a.from != b.from ? a.from < b.from : a.edge.to < b.edge.to;
  });

  for (int i = 0; i < voxel_count_; ++i) {
    const voxel::Voxel& v = voxels[i];
    if (v.kind == VoxelKind::kFloor) {
      // The 3 x 3 neighbourhood at this height, looked up once: the wall rule
      // for a diagonal asks for the two axis neighbours.
      int around[3][3];
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          around[dy + 1][dx + 1] =
              dx == 0 && dy == 0 ? i : map.find({v.index.x + dx, v.index.y + dy, v.index.z});
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int j = around[dy + 1][dx + 1];
          if (j < 0) continue;
          if (dx != 0 && dy != 0 && (around[1][dx + 1] < 0 || around[dy + 1][1] < 0)) continue;
          const bool floor = voxels[j].kind == VoxelKind::kFloor;
          const bool board = voxels[j].kind == VoxelKind::kElevator && stop_elevator_[j] >= 0;
          if (!floor && !board) continue;  // stairs edges come from the stairs side
          edges_.push_back(
              {j, static_cast<float>(length(dx, dy, 0) / walk_speed), MoveMode::kWalk});
        }
    } else if (v.kind == VoxelKind::kStairs && config_.allow_stairs) {
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            const int j = map.find({v.index.x + dx, v.index.y + dy, v.index.z + dz});
            if (j < 0 || voxels[j].kind == VoxelKind::kElevator) continue;
            if (!sides_free(v.index, dx, dy, dz)) continue;
            edges_.push_back(
                {j, static_cast<float>(length(dx, dy, dz) / stairs_speed), MoveMode::kStairs});
          }
    } else if (is_board(i)) {
      const int e = stop_elevator_[i];
      const auto& stops = elevators[e].stop_z;
      const double door = 2.0 * config_.elevator_door_time;
      for (std::size_t k = 0; k < stops.size(); ++k) {
        if (static_cast<int>(k) == stop_index_[i]) continue;
        const double dz = (stops[k] - stops[stop_index_[i]]) * size.z;
        edges_.push_back({exit_node(e, static_cast<int>(k)),
                          static_cast<float>(elevator_travel_time(config_, dz) + door),
                          MoveMode::kRide});
      }
    }
    flush_pending(i);
    offsets_.push_back(static_cast<std::int64_t>(edges_.size()));
  }
  for (int i = voxel_count_; i < n; ++i) {
    flush_pending(i);
    offsets_.push_back(static_cast<std::int64_t>(edges_.size()));
  }
}

int NavGraph::board_node(int elevator, int stop) const {
  return board_nodes_[stop_offset_[elevator] + stop];
}

int NavGraph::exit_node(int elevator, int stop) const {
  return voxel_count_ + stop_offset_[elevator] + stop;
}

}  // namespace munes::planning
