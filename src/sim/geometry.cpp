#include "munes/sim/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace munes::sim {

namespace {

constexpr double kDoorHeight = 2.1;
constexpr double kStairWallThickness = 0.2;
constexpr double kShaftWallThickness = 0.2;
constexpr double kShaftClearance = 0.15;
constexpr double kCarWall = 0.05;

/// outer minus the union of holes, as a few disjoint rectangles (cells of the
/// grid made by all edges, merged along x within each row).
std::vector<Rect> subtract(const Rect& outer, const std::vector<Rect>& holes) {
  std::vector<double> xs{outer.x0, outer.x1}, ys{outer.y0, outer.y1};
  for (const Rect& h : holes) {
    for (double x : {h.x0, h.x1})
      if (x > outer.x0 && x < outer.x1) xs.push_back(x);
    for (double y : {h.y0, h.y1})
      if (y > outer.y0 && y < outer.y1) ys.push_back(y);
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  std::vector<Rect> out;
  for (size_t j = 0; j + 1 < ys.size(); ++j) {
    std::optional<Rect> run;
    for (size_t i = 0; i + 1 < xs.size(); ++i) {
      const Eigen::Vector2d c{(xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2};
      const bool in_hole =
          std::any_of(holes.begin(), holes.end(), [&](const Rect& h) { return h.contains(c); });
      if (!in_hole) {
        if (run)
          run->x1 = xs[i + 1];
        else
          run = Rect{xs[i], ys[j], xs[i + 1], ys[j + 1]};
      } else if (run) {
        out.push_back(*run);
        run.reset();
      }
    }
    if (run) out.push_back(*run);
  }
  return out;
}

Box make_box(double x0, double y0, double z0, double x1, double y1, double z1, SolidKind kind,
             float refl) {
  Box b;
  b.lo = {std::min(x0, x1), std::min(y0, y1), std::min(z0, z1)};
  b.hi = {std::max(x0, x1), std::max(y0, y1), std::max(z0, z1)};
  b.kind = kind;
  b.reflectivity = refl;
  return b;
}

/// An opening in a wall, in the wall's (along, z) coordinates.
struct Opening {
  double along0, along1, z0, z1;
};

/// An axis-aligned wall from `from` to `to` (centred on that line), z range
/// [z0, z1], minus openings.
void add_wall(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double thickness, double z0,
              double z1, const std::vector<Opening>& openings, SolidKind kind, float refl,
              std::vector<Box>& out) {
  const Eigen::Vector2d d = to - from;
  const double length = d.norm();
  if (length <= 1e-9) return;
  const Eigen::Vector2d dir = d / length;
  const Eigen::Vector2d nrm{-dir.y(), dir.x()};
  std::vector<Rect> holes;
  for (const Opening& o : openings) holes.push_back({o.along0, o.z0, o.along1, o.z1});
  for (const Rect& r : subtract({0, z0, length, z1}, holes)) {
    const Eigen::Vector2d a = from + r.x0 * dir + thickness / 2 * nrm;
    const Eigen::Vector2d b = from + r.x1 * dir - thickness / 2 * nrm;
    out.push_back(make_box(a.x(), a.y(), r.y0, b.x(), b.y(), r.y1, kind, refl));
  }
}

Eigen::Vector2d direction(const std::string& name) {
  if (name == "+x" || name == "east") return {1, 0};
  if (name == "-x" || name == "west") return {-1, 0};
  if (name == "+y" || name == "north") return {0, 1};
  return {0, -1};  // -y, south
}

StairwellLayout layout_stairwell(const BuildingSpec& spec, const StairwellSpec& s) {
  StairwellLayout L;
  L.spec = &s;
  L.u = direction(s.up);
  L.v = Eigen::Vector2d{-L.u.y(), L.u.x()};
  const Rect& r = s.rect;
  // Origin: the corner at the landing end with the smallest w.
  const double sx = L.u.x() > 0 ? r.x0 : (L.u.x() < 0 ? r.x1 : 0);
  const double sy = L.u.y() > 0 ? r.y0 : (L.u.y() < 0 ? r.y1 : 0);
  const double wx = L.v.x() > 0 ? r.x0 : (L.v.x() < 0 ? r.x1 : 0);
  const double wy = L.v.y() > 0 ? r.y0 : (L.v.y() < 0 ? r.y1 : 0);
  L.origin = {std::abs(L.u.x()) > 0 ? sx : wx, std::abs(L.u.y()) > 0 ? sy : wy};
  L.length = std::abs(L.u.x()) > 0 ? r.width() : r.depth();
  L.width = std::abs(L.u.x()) > 0 ? r.depth() : r.width();
  L.flight_width = (L.width - L.gap) / 2;
  L.risers_per_flight =
      std::max(2, static_cast<int>(std::lround(spec.floor_height / (2 * s.rise))));
  L.rise = spec.floor_height / (2 * L.risers_per_flight);
  L.tread = s.tread;
  L.run = (L.risers_per_flight - 1) * s.tread;
  L.floor_landing = s.floor_landing;
  L.floors = spec.expand(s.floors);
  return L;
}

}  // namespace

double intersect_ray_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir_inv,
                         const Box& box, double t_min, double t_max, Eigen::Vector3d* normal) {
  int axis = -1;
  double sign = 0;
  for (int k = 0; k < 3; ++k) {
    double t0 = (box.lo[k] - origin[k]) * dir_inv[k];
    double t1 = (box.hi[k] - origin[k]) * dir_inv[k];
    double s = -1;
    if (t0 > t1) {
      std::swap(t0, t1);
      s = 1;
    }
    if (std::isnan(t0)) continue;  // ray parallel and on the slab boundary
    if (t0 > t_min) {
      t_min = t0;
      axis = k;
      sign = s;
    }
    t_max = std::min(t_max, t1);
    if (t_max < t_min) return -1;
  }
  if (axis < 0) return -1;  // origin inside the box: no entry face
  if (normal) {
    normal->setZero();
    (*normal)[axis] = sign;
  }
  return t_min;
}

Eigen::Vector2d StairwellLayout::outside_door(double distance) const {
  return world(-kStairWallThickness - distance, width / 2);
}

std::vector<Eigen::Vector3d> StairwellLayout::walking_path(int from_floor, int to_floor,
                                                           double floor_height) const {
  const int lower = std::min(from_floor, to_floor);
  const double z0 = lower * floor_height;
  const double zm = z0 + floor_height / 2;
  const double z1 = z0 + floor_height;
  const double wa = flight_width / 2;          // flight A centreline
  const double wb = width - flight_width / 2;  // flight B centreline
  const double s_top = floor_landing + run;    // where the mid landing starts
  const double s_mid = (s_top + length) / 2;   // middle of the mid landing
  auto p = [&](double s, double w, double z) {
    const Eigen::Vector2d xy = world(s, w);
    return Eigen::Vector3d{xy.x(), xy.y(), z};
  };
  // Upward route; reversed for going down.
  std::vector<Eigen::Vector3d> path{
      p(0.3, width / 2, z0), p(floor_landing - 0.35, wa, z0), p(floor_landing, wa, z0),
      p(s_top, wa, zm),      p(s_mid, wa + 0.15, zm),         p(s_mid, wb - 0.15, zm),
      p(s_top, wb, zm),      p(floor_landing, wb, z1),        p(floor_landing - 0.35, wb, z1),
      p(0.3, width / 2, z1)};
  if (from_floor > to_floor) std::reverse(path.begin(), path.end());
  return path;
}

Eigen::Vector2d ElevatorLayout::outside_door(double distance) const {
  const Eigen::Vector2d c = car.center();
  const double half = std::abs(door_normal.x()) > 0 ? shaft.width() / 2 : shaft.depth() / 2;
  return c + door_normal * (half + kShaftWallThickness + distance);
}

void ElevatorLayout::car_boxes(double z, double door_open, std::vector<Box>& out) const {
  const float metal = 0.9f;
  const double t = kCarWall;
  const Rect& c = car;
  out.push_back(make_box(c.x0 - t, c.y0 - t, z - 0.1, c.x1 + t, c.y1 + t, z, SolidKind::Car, 0.4f));
  out.push_back(make_box(c.x0 - t, c.y0 - t, z + car_height, c.x1 + t, c.y1 + t,
                         z + car_height + 0.1, SolidKind::Car, metal));
  const double zt = z + car_height;
  // Walls: the side with the doors has an opening of door_width.
  struct Side {
    Eigen::Vector2d a, b, n;
  };
  const Side sides[4] = {{{c.x0, c.y0}, {c.x1, c.y0}, {0, -1}},
                         {{c.x1, c.y0}, {c.x1, c.y1}, {1, 0}},
                         {{c.x1, c.y1}, {c.x0, c.y1}, {0, 1}},
                         {{c.x0, c.y1}, {c.x0, c.y0}, {-1, 0}}};
  const double dw = spec->door_width;
  for (const Side& s : sides) {
    const Eigen::Vector2d a = s.a + s.n * (t / 2), b = s.b + s.n * (t / 2);
    const bool door_side = s.n.dot(door_normal) > 0.5;
    std::vector<Opening> openings;
    const double len = (b - a).norm();
    if (door_side) openings.push_back({(len - dw) / 2, (len + dw) / 2, z, z + kDoorHeight});
    add_wall(a, b, t, z, zt, openings, SolidKind::Car, metal, out);
    if (door_side && door_open < 1.0) {
      // Door panel slides along the wall by door_open * width.
      const Eigen::Vector2d dir = (b - a) / len;
      const double shift = door_open * dw;
      const Eigen::Vector2d p0 = a + dir * ((len - dw) / 2 + shift) - s.n * 0.04;
      const Eigen::Vector2d p1 = a + dir * ((len + dw) / 2 + shift) - s.n * 0.04;
      add_wall(p0, p1, 0.03, z, z + kDoorHeight, {}, SolidKind::Door, 0.8f, out);
    }
  }
}

Box ElevatorLayout::landing_door(double fz, double door_open) const {
  const Eigen::Vector2d c = car.center();
  const bool along_x = std::abs(door_normal.x()) < 0.5;  // door wall runs along x
  const double half = along_x ? shaft.depth() / 2 : shaft.width() / 2;
  const Eigen::Vector2d plane = c + door_normal * (half + 0.03);
  const Eigen::Vector2d dir = along_x ? Eigen::Vector2d{1, 0} : Eigen::Vector2d{0, 1};
  const double dw = spec->door_width;
  const Eigen::Vector2d p0 = plane + dir * (-dw / 2 + door_open * dw) - door_normal * 0.015;
  const Eigen::Vector2d p1 = plane + dir * (dw / 2 + door_open * dw) + door_normal * 0.015;
  return make_box(p0.x(), p0.y(), fz, p1.x(), p1.y(), fz + kDoorHeight, SolidKind::Door, 0.8f);
}

Box ElevatorLayout::moving_bounds(double lowest_z, double highest_z) const {
  Box b = make_box(shaft.x0 - 0.3, shaft.y0 - 0.3, lowest_z - 0.2, shaft.x1 + 0.3, shaft.y1 + 0.3,
                   highest_z + car_height + 0.2, SolidKind::Car, 0);
  // Landing doors slide out by one door width along the wall.
  const double ext = spec->door_width + 0.1;
  b.lo.head<2>() -= Eigen::Vector2d(ext, ext);
  b.hi.head<2>() += Eigen::Vector2d(ext, ext);
  return b;
}

namespace {
template <typename Layouts>
std::vector<std::size_t> linking(const Layouts& items, int a, int b) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& f = items[i].floors;
    if (std::count(f.begin(), f.end(), a) && std::count(f.begin(), f.end(), b)) out.push_back(i);
  }
  return out;
}
}  // namespace

std::vector<std::size_t> stairwells_linking(const BuildingGeometry& g, int a, int b) {
  if (std::abs(a - b) != 1) return {};
  return linking(g.stairwells, a, b);
}

std::vector<std::size_t> elevators_linking(const BuildingGeometry& g, int a, int b) {
  if (a == b) return {};
  return linking(g.elevators, a, b);
}

BuildingGeometry build_geometry(const BuildingSpec& spec) {
  BuildingGeometry g;
  auto& out = g.solids;
  const double h = spec.floor_height;
  const double slab = spec.slab_thickness;
  const int lo = spec.lowest_floor, hi = spec.highest_floor();

  for (const StairwellSpec& s : spec.stairwells) g.stairwells.push_back(layout_stairwell(spec, s));
  for (const ElevatorSpec& e : spec.elevators) {
    ElevatorLayout L;
    L.spec = &e;
    L.door_normal = direction(e.door);
    const bool door_on_y = std::abs(L.door_normal.y()) > 0.5;
    const double wx = door_on_y ? e.car_width : e.car_depth;
    const double wy = door_on_y ? e.car_depth : e.car_width;
    L.car = {e.center.x() - wx / 2, e.center.y() - wy / 2, e.center.x() + wx / 2,
             e.center.y() + wy / 2};
    const double cl = kShaftClearance + kCarWall;
    L.shaft = {L.car.x0 - cl, L.car.y0 - cl, L.car.x1 + cl, L.car.y1 + cl};
    L.floors = spec.expand(e.floors);
    g.elevators.push_back(L);
  }

  // Slabs: one per floor plus the roof, with holes for stairs and shafts.
  for (int f = lo; f <= hi + 1; ++f) {
    std::vector<Rect> holes;
    if (f <= hi) {
      for (const StairwellLayout& s : g.stairwells) {
        if (s.floors.size() < 2 || f <= s.floors.front() || f > s.floors.back()) continue;
        const Eigen::Vector2d a = s.world(s.floor_landing, 0), b = s.world(s.length, s.width);
        holes.push_back({std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()),
                         std::max(a.y(), b.y())});
      }
      for (const ElevatorLayout& e : g.elevators)
        if (f > e.floors.front() && f <= e.floors.back()) holes.push_back(e.shaft);
    }
    for (const Rect& r : subtract(spec.footprint, holes))
      out.push_back(make_box(r.x0, r.y0, f * h - slab, r.x1, r.y1, f * h, SolidKind::Slab, 0.4f));
  }

  // Exterior walls, full height.
  const Rect& fp = spec.footprint;
  const double t = spec.wall_thickness;
  const double zb = lo * h - slab, ztop = (hi + 1) * h;
  out.push_back(make_box(fp.x0, fp.y0, zb, fp.x1, fp.y0 + t, ztop, SolidKind::Wall, 0.6f));
  out.push_back(make_box(fp.x0, fp.y1 - t, zb, fp.x1, fp.y1, ztop, SolidKind::Wall, 0.6f));
  out.push_back(make_box(fp.x0, fp.y0, zb, fp.x0 + t, fp.y1, ztop, SolidKind::Wall, 0.6f));
  out.push_back(make_box(fp.x1 - t, fp.y0, zb, fp.x1, fp.y1, ztop, SolidKind::Wall, 0.6f));

  // Interior walls and room walls, per storey.
  for (int f = lo; f <= hi; ++f) {
    const double z0 = f * h, z1 = (f + 1) * h - slab;
    auto on_floor = [&](const FloorSet& fs) {
      return fs.empty() || std::find(fs.begin(), fs.end(), f) != fs.end();
    };
    for (const WallSpec& w : spec.walls) {
      if (!on_floor(w.floors)) continue;
      std::vector<Opening> openings;
      for (const DoorSpec& d : w.doors)
        openings.push_back({d.at, d.at + d.width, z0, z0 + d.height});
      add_wall(w.from, w.to, w.thickness, z0, z1, openings, SolidKind::Wall, 0.6f, out);
    }
    for (const SpaceSpec& sp : spec.spaces) {
      if (sp.kind != "room" || !on_floor(sp.floors)) continue;
      const Rect& r = sp.rect;
      struct Side {
        const char* name;
        Eigen::Vector2d a, b;
      };
      const Side sides[4] = {{"south", {r.x0, r.y0}, {r.x1, r.y0}},
                             {"east", {r.x1, r.y0}, {r.x1, r.y1}},
                             {"north", {r.x0, r.y1}, {r.x1, r.y1}},
                             {"west", {r.x0, r.y0}, {r.x0, r.y1}}};
      for (const Side& s : sides) {
        std::vector<Opening> openings;
        for (const auto& d : sp.doors)
          if (d.side == s.name) openings.push_back({d.at, d.at + d.width, z0, z0 + kDoorHeight});
        add_wall(s.a, s.b, 0.12, z0, z1, openings, SolidKind::Wall, 0.55f, out);
      }
    }
    for (const BoxSpec& b : spec.clutter) {
      if (!on_floor(b.floors)) continue;
      const double top = b.height > 0 ? z0 + b.height : z1;
      out.push_back(make_box(b.rect.x0, b.rect.y0, z0, b.rect.x1, b.rect.y1, top,
                             SolidKind::Clutter, b.height > 0 ? 0.3f : 0.7f));
    }
  }

  // Stairwells: enclosing walls with a door per floor, steps, mid landings.
  for (const StairwellLayout& s : g.stairwells) {
    if (s.floors.empty()) continue;
    const double z0 = s.floors.front() * h, z1 = (s.floors.back() + 1) * h - slab;
    const double tw = kStairWallThickness;
    auto wpt = [&](double ss, double ww) { return s.world(ss, ww); };
    // Landing-end wall (with doors), far-end wall, and the two long walls.
    std::vector<Opening> doors;
    for (int f : s.floors)
      doors.push_back({s.width / 2 - s.spec->door_width / 2 + tw,
                       s.width / 2 + s.spec->door_width / 2 + tw, f * h, f * h + kDoorHeight});
    add_wall(wpt(-tw / 2, -tw), wpt(-tw / 2, s.width + tw), tw, z0, z1, doors, SolidKind::StairWall,
             0.6f, out);
    add_wall(wpt(s.length + tw / 2, -tw), wpt(s.length + tw / 2, s.width + tw), tw, z0, z1, {},
             SolidKind::StairWall, 0.6f, out);
    add_wall(wpt(0, -tw / 2), wpt(s.length, -tw / 2), tw, z0, z1, {}, SolidKind::StairWall, 0.6f,
             out);
    add_wall(wpt(0, s.width + tw / 2), wpt(s.length, s.width + tw / 2), tw, z0, z1, {},
             SolidKind::StairWall, 0.6f, out);
    for (size_t k = 0; k + 1 < s.floors.size(); ++k) {
      const double zs = s.floors[k] * h;
      const double zm = zs + h / 2;
      auto box_local = [&](double s0, double s1, double w0, double w1, double za, double zb2,
                           SolidKind kind) {
        const Eigen::Vector2d a = wpt(s0, w0), b = wpt(s1, w1);
        out.push_back(make_box(a.x(), a.y(), za, b.x(), b.y(), zb2, kind, 0.5f));
      };
      const double fl = s.floor_landing;
      for (int i = 1; i < s.risers_per_flight; ++i) {
        const double za = zs + i * s.rise;  // flight A, going +s
        box_local(fl + (i - 1) * s.tread, fl + i * s.tread, 0, s.flight_width, za - 0.25, za,
                  SolidKind::StairStep);
        const double zb2 = zm + i * s.rise;  // flight B, coming back
        box_local(fl + s.run - i * s.tread, fl + s.run - (i - 1) * s.tread,
                  s.width - s.flight_width, s.width, zb2 - 0.25, zb2, SolidKind::StairStep);
      }
      box_local(fl + s.run, s.length, 0, s.width, zm - slab, zm, SolidKind::StairLanding);
      box_local(fl, fl + s.run, s.flight_width, s.width - s.flight_width, zs, zs + h - slab,
                SolidKind::StairWall);
    }
  }

  // Elevator shafts: walls with a landing opening per served floor.
  for (const ElevatorLayout& e : g.elevators) {
    if (e.floors.empty()) continue;
    const double z0 = e.floors.front() * h, z1 = (e.floors.back() + 1) * h - slab;
    const double tw = kShaftWallThickness;
    const Rect& r = e.shaft;
    struct Side {
      Eigen::Vector2d a, b, n;
    };
    const Side sides[4] = {{{r.x0 - tw, r.y0 - tw / 2}, {r.x1 + tw, r.y0 - tw / 2}, {0, -1}},
                           {{r.x1 + tw / 2, r.y0}, {r.x1 + tw / 2, r.y1}, {1, 0}},
                           {{r.x0 - tw, r.y1 + tw / 2}, {r.x1 + tw, r.y1 + tw / 2}, {0, 1}},
                           {{r.x0 - tw / 2, r.y0}, {r.x0 - tw / 2, r.y1}, {-1, 0}}};
    for (const Side& s : sides) {
      std::vector<Opening> openings;
      if (s.n.dot(e.door_normal) > 0.5) {
        const double len = (s.b - s.a).norm();
        const double dw = e.spec->door_width;
        for (int f : e.floors)
          openings.push_back({(len - dw) / 2, (len + dw) / 2, f * h, f * h + kDoorHeight});
      }
      add_wall(s.a, s.b, tw, z0, z1, openings, SolidKind::ShaftWall, 0.6f, out);
    }
  }
  return g;
}

}  // namespace munes::sim
