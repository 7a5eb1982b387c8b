#include "munes/voxel/building_raster.hpp"

#include <algorithm>
#include <cmath>

#include "munes/core/error.hpp"
#include "munes/sim/geometry.hpp"

namespace munes::voxel {
namespace {

// Cells of one floor: which are supported by a surface at floor level, which
// are blocked by a solid (with and without the clearance), which must stay open.
struct FloorCells {
  int i0 = 0, j0 = 0, nx = 0, ny = 0;
  std::vector<char> support, blocked, blocked_exact, carved;
  std::size_t at(int i, int j) const { return static_cast<std::size_t>(j - j0) * nx + (i - i0); }
  bool inside(int i, int j) const { return i >= i0 && j >= j0 && i < i0 + nx && j < j0 + ny; }
};

}  // namespace

NavigationMap rasterize_building(const sim::BuildingSpec& spec, const RasterOptions& options) {
  sim::validate(spec);
  if (!(options.voxel_size > 0) || options.robot_radius < 0 || !(options.standing_height > 0))
    throw InputError("rasteriser needs a positive voxel size and standing height");
  const double s = options.voxel_size, r = options.robot_radius, h = spec.floor_height;
  const int per_floor = std::max(1, static_cast<int>(std::lround(h / s)));
  const VoxelSize size{s, s, h / per_floor};
  const sim::BuildingGeometry geometry = sim::build_geometry(spec);

  FloorCells grid;
  grid.i0 = static_cast<int>(std::ceil(spec.footprint.x0 / s));
  grid.j0 = static_cast<int>(std::ceil(spec.footprint.y0 / s));
  grid.nx = static_cast<int>(std::floor(spec.footprint.x1 / s)) - grid.i0 + 1;
  grid.ny = static_cast<int>(std::floor(spec.footprint.y1 / s)) - grid.j0 + 1;
  // Visits the cells whose centres lie in [x0, x1] x [y0, y1].
  auto for_cells = [&](double x0, double y0, double x1, double y1, auto&& visit) {
    for (int j = std::max(grid.j0, static_cast<int>(std::ceil(y0 / s)));
         j <= std::min(grid.j0 + grid.ny - 1, static_cast<int>(std::floor(y1 / s))); ++j)
      for (int i = std::max(grid.i0, static_cast<int>(std::ceil(x0 / s)));
           i <= std::min(grid.i0 + grid.nx - 1, static_cast<int>(std::floor(x1 / s))); ++i)
        visit(i, j);
  };
  // Keeps a rectangle across a door open: centre c, unit vector a along the wall.
  auto carve = [&](const Eigen::Vector2d& c, const Eigen::Vector2d& a, double half_along,
                   double half_across) {
    const Eigen::Vector2d n(-a.y(), a.x());
    for (double u = -half_along; u <= half_along + 1e-9; u += s / 2)
      for (double w = -half_across; w <= half_across + 1e-9; w += s / 2) {
        const Eigen::Vector2d p = c + u * a + w * n;
        const int i = static_cast<int>(std::lround(p.x() / s)),
                  j = static_cast<int>(std::lround(p.y() / s));
        if (grid.inside(i, j)) grid.carved[grid.at(i, j)] = 1;
      }
  };

  std::vector<std::pair<VoxelIndex, VoxelKind>> voxels;
  std::vector<char> taken;  // per floor cell: elevator stack (no floor voxel)
  for (int f = spec.lowest_floor; f <= spec.highest_floor(); ++f) {
    const double fz = spec.floor_z(f);
    const std::size_t cells = static_cast<std::size_t>(grid.nx) * grid.ny;
    grid.support.assign(cells, 0);
    grid.blocked.assign(cells, 0);
    grid.blocked_exact.assign(cells, 0);
    grid.carved.assign(cells, 0);
    for (const sim::Box& b : geometry.solids) {
      if (std::abs(b.hi.z() - fz) < 0.05 &&
          (b.kind == sim::SolidKind::Slab || b.kind == sim::SolidKind::StairLanding))
        for_cells(b.lo.x(), b.lo.y(), b.hi.x(), b.hi.y(),
                  [&](int i, int j) { grid.support[grid.at(i, j)] = 1; });
      if (b.hi.z() <= fz + 0.05 || b.lo.z() >= fz + options.standing_height) continue;
      for_cells(b.lo.x() - r, b.lo.y() - r, b.hi.x() + r, b.hi.y() + r,
                [&](int i, int j) { grid.blocked[grid.at(i, j)] = 1; });
      for_cells(b.lo.x(), b.lo.y(), b.hi.x(), b.hi.y(),
                [&](int i, int j) { grid.blocked_exact[grid.at(i, j)] = 1; });
    }
    // Doors stay open: rooms, walls, stairwells and lifts.
    const double across = r + s;
    for (const auto& space : spec.spaces) {
      if (space.kind != "room") continue;
      const auto& q = space.rect;
      for (const auto& d : space.doors) {
        Eigen::Vector2d a0{q.x0, q.y0}, dir{1, 0};
        if (d.side == "north") a0 = {q.x0, q.y1};
        if (d.side == "east") a0 = {q.x1, q.y0}, dir = {0, 1};
        if (d.side == "west") dir = {0, 1};
        carve(a0 + (d.at + d.width / 2) * dir, dir, d.width / 2 - 0.1, across);
      }
    }
    for (const auto& w : spec.walls) {
      const Eigen::Vector2d dir = (w.to - w.from).normalized();
      for (const auto& d : w.doors)
        carve(w.from + (d.at + d.width / 2) * dir, dir, d.width / 2 - 0.1, across);
    }
    for (const auto& st : geometry.stairwells)
      if (std::find(st.floors.begin(), st.floors.end(), f) != st.floors.end()) {
        const Eigen::Vector2d inside = st.world(0.3, st.width / 2), out = st.outside_door(0.6);
        carve((inside + out) / 2, st.v, st.spec->door_width / 2 - 0.1, (out - inside).norm() / 2);
      }
    for (const auto& e : geometry.elevators)
      if (std::find(e.floors.begin(), e.floors.end(), f) != e.floors.end()) {
        const Eigen::Vector2d c = e.car.center(), out = e.outside_door(0.5);
        const Eigen::Vector2d along(-e.door_normal.y(), e.door_normal.x());
        carve((c + out) / 2, along, std::min(e.spec->door_width / 2 - 0.1, s / 2),
              (out - c).norm() / 2);
        // The car floor carries the robot at every stop, shaft slab or not.
        for_cells(e.car.x0, e.car.y0, e.car.x1, e.car.y1,
                  [&](int i, int j) { grid.support[grid.at(i, j)] = 1; });
      }

    const int fz_index = f * per_floor;
    for (int j = grid.j0; j < grid.j0 + grid.ny; ++j)
      for (int i = grid.i0; i < grid.i0 + grid.nx; ++i) {
        const std::size_t k = grid.at(i, j);
        const bool open = grid.carved[k] ? !grid.blocked_exact[k] : !grid.blocked[k];
        if (!grid.support[k] || !open) continue;
        bool shaft = false;
        for (const auto& e : geometry.elevators)
          shaft |= e.shaft.contains({i * s, j * s}) &&
                   !(grid.carved[k] && e.car.contains({i * s, j * s}));
        for (const auto& e : geometry.elevators)
          shaft |=
              i == std::lround(e.car.center().x() / s) && j == std::lround(e.car.center().y() / s);
        if (!shaft) voxels.push_back({{i, j, fz_index}, VoxelKind::kFloor});
      }
  }

  // Stairs: the walking surface of each flight and mid landing, sampled per cell.
  VoxelHashMap floor_cells;
  for (std::size_t v = 0; v < voxels.size(); ++v) floor_cells.insert(voxels[v].first, 1);
  VoxelHashMap stairs_cells;
  for (const auto& st : geometry.stairwells)
    for (std::size_t k = 0; k + 1 < st.floors.size(); ++k) {
      const double zs = spec.floor_z(st.floors[k]);
      const double fl = st.floor_landing, top = fl + st.run;
      const double band = std::max(st.flight_width / 2 - r, s / 2);
      const double wa = st.flight_width / 2, wb = st.width - st.flight_width / 2;
      // Surface height at (s, w) along the route up: flight A, mid landing, flight B.
      auto surface = [&](double ss, double w, double& z) {
        if (ss >= top) {
          if (w < r - 1e-9 || w > st.width - r + 1e-9 || ss > st.length - r + 1e-9) return false;
          z = zs + h / 2;
          return true;
        }
        const double t = std::clamp((ss - fl) / st.run, 0.0, 1.0);
        if (std::abs(w - wa) <= band)
          z = zs + t * h / 2;
        else if (std::abs(w - wb) <= band)
          z = zs + h - t * h / 2;
        else
          return false;
        return true;
      };
      for (double ss = 0; ss <= st.length; ss += s / 4)
        for (double w = 0; w <= st.width; w += s / 4) {
          double z = 0;
          if (!surface(ss, w, z)) continue;
          const Eigen::Vector2d p = st.world(ss, w);
          const VoxelIndex index{static_cast<int>(std::lround(p.x() / s)),
                                 static_cast<int>(std::lround(p.y() / s)),
                                 static_cast<int>(std::lround(z / size.z))};
          if (floor_cells.contains(index)) continue;
          if (stairs_cells.insert(index, 1)) voxels.push_back({index, VoxelKind::kStairs});
        }
    }

  for (const auto& e : geometry.elevators) {
    const int i = static_cast<int>(std::lround(e.car.center().x() / s)),
              j = static_cast<int>(std::lround(e.car.center().y() / s));
    for (int z = e.floors.front() * per_floor; z <= e.floors.back() * per_floor; ++z)
      voxels.push_back({{i, j, z}, VoxelKind::kElevator});
  }

  NavigationMap map = NavigationMap::from_voxels(voxels, size);
  map.set_lowest_floor(spec.lowest_floor);
  for (std::size_t e = 0; e < map.elevators().size(); ++e)
    for (const auto& layout : geometry.elevators) {
      const Eigen::Vector2d c = layout.car.center();
      if (std::lround(c.x() / s) != map.elevators()[e].x ||
          std::lround(c.y() / s) != map.elevators()[e].y)
        continue;
      map.set_elevator_id(static_cast<int>(e), layout.spec->name);
      std::vector<int> stops;  // an express car passes the floors it does not serve
      for (int f : layout.floors) stops.push_back(f - spec.lowest_floor);
      map.set_floors_served(static_cast<int>(e), stops);
      const int initial = layout.spec->initial_floor - spec.lowest_floor;
      const auto& served = map.elevators()[e].floors_served;
      if (std::find(served.begin(), served.end(), initial) != served.end())
        map.set_current_floor(static_cast<int>(e), initial);
    }
  return map;
}

}  // namespace munes::voxel
