#include "munes/sim/building.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "munes/core/error.hpp"
#include "munes/sim/geometry.hpp"

namespace munes::sim {

std::vector<int> BuildingSpec::expand(const FloorSet& set) const {
  std::vector<int> out;
  if (set.empty()) {
    for (int f = lowest_floor; f <= highest_floor(); ++f) out.push_back(f);
  } else {
    out = set;
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  return out;
}

namespace {

/// Whether `s` is well-formed UTF-8 (no overlong forms, surrogates or code
/// points past U+10FFFF): a spec's text goes into JSON outputs, which must be.
bool is_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return false;
    }
    if (s.size() - i <= n) return false;  // cut short
    for (std::size_t k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return false;
    }
    i += n + 1;
  }
  return true;
}

/// `key` under `path` ("" at the top).
std::string field_of(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// Reads fields with errors that name the full path of the field.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw InputError("building spec " + source_ + ": field '" + field + "' " + why);
  }

  double number(const YAML::Node& n, const std::string& field) const {
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(field, "must be a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail(field, "must be a number");
    }
  }
  double number(const YAML::Node& parent, const std::string& key, const std::string& path,
                double fallback) const {
    if (!parent[key]) return fallback;
    return number(parent[key], field_of(path, key));
  }
  double positive(const YAML::Node& parent, const std::string& key, const std::string& path,
                  double fallback) const {
    const double v = number(parent, key, path, fallback);
    if (!(v > 0)) fail(field_of(path, key), "must be positive");
    return v;
  }
  /// A size or a rate a building can have: within [lo, hi] (`unit` for the
  /// message). Bounds keep the simulation's and the raster's work finite.
  double within(const YAML::Node& parent, const std::string& key, const std::string& path,
                double fallback, double lo, double hi, const char* unit) const {
    const double v = number(parent, key, path, fallback);
    if (!(v >= lo && v <= hi)) {
      char range[96];
      std::snprintf(range, sizeof range, "must be between %g and %g %s", lo, hi, unit);
      fail(field_of(path, key), range);
    }
    return v;
  }
  int integer(const YAML::Node& n, const std::string& field) const {
    try {
      return n.as<int>();
    } catch (const YAML::Exception&) {
      fail(field, "must be an integer");
    }
  }
  std::string text(const YAML::Node& parent, const std::string& key, const std::string& path,
                   const std::string& fallback) const {
    if (!parent[key]) return fallback;
    std::string s;
    try {
      s = parent[key].as<std::string>();
    } catch (const YAML::Exception&) {
      fail(field_of(path, key), "must be text");
    }
    if (!is_utf8(s)) fail(field_of(path, key), "must be UTF-8 text");
    return s;
  }
  Rect rect(const YAML::Node& n, const std::string& field) const {
    if (!n || !n.IsSequence() || n.size() != 4) fail(field, "must be [x0, y0, x1, y1]");
    Rect r{number(n[0], field + "[0]"), number(n[1], field + "[1]"), number(n[2], field + "[2]"),
           number(n[3], field + "[3]")};
    if (!(r.x1 > r.x0) || !(r.y1 > r.y0)) fail(field, "must have x1 > x0 and y1 > y0");
    return r;
  }
  Eigen::Vector2d point(const YAML::Node& n, const std::string& field) const {
    if (!n || !n.IsSequence() || n.size() != 2) fail(field, "must be [x, y]");
    return {number(n[0], field + "[0]"), number(n[1], field + "[1]")};
  }
  FloorSet floors(const YAML::Node& parent, const std::string& path) const {
    FloorSet out;
    const YAML::Node n = parent["floors"];
    if (!n) return out;
    if (n.IsScalar() && n.as<std::string>() == "all") return out;
    if (!n.IsSequence()) fail(path + ".floors", "must be a list of floor indices or 'all'");
    for (size_t i = 0; i < n.size(); ++i)
      out.push_back(integer(n[i], path + ".floors[" + std::to_string(i) + "]"));
    return out;
  }
  const YAML::Node list(const YAML::Node& root, const std::string& key) const {
    const YAML::Node n = root[key];
    if (n && !n.IsSequence()) fail(key, "must be a list");
    return n;
  }

 private:
  std::string source_;
};

std::string side_name(const std::string& s, const Reader& r, const std::string& field) {
  static const std::set<std::string> ok{"north", "south", "east", "west"};
  if (!ok.count(s)) r.fail(field, "must be north, south, east or west (got '" + s + "')");
  return s;
}

}  // namespace

namespace {
BuildingSpec building_from_node(const YAML::Node& root, const Reader& r);
}  // namespace

BuildingSpec parse_building_yaml(const std::string& text, const std::string& source) {
  Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError("building spec " + source + ": not valid YAML (line " +
                     std::to_string(e.mark.line + 1) + ": " + e.msg + ")");
  }
  if (!root || !root.IsMap()) throw InputError("building spec " + source + ": not a YAML mapping");
  // yaml-cpp throws on a node of an unexpected shape deep in the tree (a
  // key looked up in a list): that is the spec's fault, said as such.
  try {
    return building_from_node(root, r);
  } catch (const YAML::Exception& e) {
    throw InputError("building spec " + source + ": a field has the wrong shape (" + e.msg + ")");
  }
}

namespace {

BuildingSpec building_from_node(const YAML::Node& root, const Reader& r) {
  BuildingSpec b;
  b.name = r.text(root, "name", "", b.name);
  const YAML::Node floors = root["floors"];
  if (!floors || !floors.IsMap())
    r.fail("floors", "is required: {count, height, lowest, slab_thickness}");
  if (!floors["count"]) r.fail("floors.count", "is required");
  b.floor_count = r.integer(floors["count"], "floors.count");
  if (b.floor_count < 1 || b.floor_count > 200) r.fail("floors.count", "must be between 1 and 200");
  if (floors["lowest"]) b.lowest_floor = r.integer(floors["lowest"], "floors.lowest");
  b.floor_height = r.within(floors, "height", "floors", b.floor_height, 2.5, 20, "m");
  b.slab_thickness = r.within(floors, "slab_thickness", "floors", b.slab_thickness, 0.05, 2, "m");
  b.wall_thickness = r.within(root, "wall_thickness", "", b.wall_thickness, 0.05, 2, "m");
  if (!root["footprint"]) r.fail("footprint", "is required: [x0, y0, x1, y1]");
  b.footprint = r.rect(root["footprint"], "footprint");
  // A building's plan, bounded so that its raster (0.5 m voxels on every
  // floor) and its simulation stay within memory: 500 m a side, 4 km^2 of
  // floor area in all.
  const double width = b.footprint.x1 - b.footprint.x0, depth = b.footprint.y1 - b.footprint.y0;
  if (!(width >= 1 && width <= 500 && depth >= 1 && depth <= 500))
    r.fail("footprint", "must be between 1 and 500 m each way");
  if (width * depth * b.floor_count > 4e6)
    r.fail("footprint", "times floors.count must be at most 4 km^2 of floor area");

  if (const YAML::Node n = r.list(root, "spaces")) {
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string p = "spaces[" + std::to_string(i) + "]";
      SpaceSpec s;
      s.name = r.text(n[i], "name", p, "space" + std::to_string(i));
      s.kind = r.text(n[i], "kind", p, "corridor");
      if (s.kind != "corridor" && s.kind != "room") r.fail(p + ".kind", "must be corridor or room");
      s.rect = r.rect(n[i]["rect"], p + ".rect");
      s.floors = r.floors(n[i], p);
      if (const YAML::Node d = n[i]["doors"]) {
        for (size_t k = 0; k < d.size(); ++k) {
          const std::string q = p + ".doors[" + std::to_string(k) + "]";
          SpaceSpec::RoomDoor door;
          door.side = side_name(r.text(d[k], "side", q, "south"), r, q + ".side");
          door.at = r.number(d[k], "at", q, door.at);
          door.width = r.within(d[k], "width", q, door.width, 0.5, 10, "m");
          s.doors.push_back(door);
        }
      }
      b.spaces.push_back(s);
    }
  }
  if (const YAML::Node n = r.list(root, "walls")) {
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string p = "walls[" + std::to_string(i) + "]";
      WallSpec w;
      w.from = r.point(n[i]["from"], p + ".from");
      w.to = r.point(n[i]["to"], p + ".to");
      w.thickness = r.within(n[i], "thickness", p, w.thickness, 0.05, 2, "m");
      w.floors = r.floors(n[i], p);
      if (const YAML::Node d = n[i]["doors"]) {
        for (size_t k = 0; k < d.size(); ++k) {
          const std::string q = p + ".doors[" + std::to_string(k) + "]";
          DoorSpec door;
          door.at = r.number(d[k], "at", q, 0.0);
          door.width = r.within(d[k], "width", q, door.width, 0.5, 10, "m");
          door.height = r.within(d[k], "height", q, door.height, 1.8, 20, "m");
          w.doors.push_back(door);
        }
      }
      b.walls.push_back(w);
    }
  }
  if (const YAML::Node n = r.list(root, "clutter")) {
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string p = "clutter[" + std::to_string(i) + "]";
      BoxSpec c;
      c.name = r.text(n[i], "name", p, "box" + std::to_string(i));
      c.rect = r.rect(n[i]["rect"], p + ".rect");
      c.height = r.number(n[i], "height", p, c.height);
      c.floors = r.floors(n[i], p);
      b.clutter.push_back(c);
    }
  }
  if (const YAML::Node n = r.list(root, "stairwells")) {
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string p = "stairwells[" + std::to_string(i) + "]";
      StairwellSpec s;
      s.name = r.text(n[i], "name", p, "S" + std::to_string(i));
      s.rect = r.rect(n[i]["rect"], p + ".rect");
      s.up = r.text(n[i], "up", p, s.up);
      if (s.up != "+x" && s.up != "-x" && s.up != "+y" && s.up != "-y")
        r.fail(p + ".up", "must be +x, -x, +y or -y");
      s.rise = r.positive(n[i], "rise", p, s.rise);
      s.tread = r.positive(n[i], "tread", p, s.tread);
      s.floor_landing = r.within(n[i], "floor_landing", p, s.floor_landing, 0.5, 20, "m");
      s.door_width = r.within(n[i], "door_width", p, s.door_width, 0.5, 10, "m");
      s.floors = r.floors(n[i], p);
      b.stairwells.push_back(s);
    }
  }
  if (const YAML::Node n = r.list(root, "elevators")) {
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string p = "elevators[" + std::to_string(i) + "]";
      ElevatorSpec e;
      e.name = r.text(n[i], "name", p, "E" + std::to_string(i));
      e.center = r.point(n[i]["center"], p + ".center");
      if (const YAML::Node car = n[i]["car"]) {
        const Eigen::Vector2d c = r.point(car, p + ".car");
        e.car_width = c.x();
        e.car_depth = c.y();
        if (!(e.car_width > 0.5) || !(e.car_depth > 0.5) || !(e.car_width <= 10) ||
            !(e.car_depth <= 10))
          r.fail(p + ".car", "must be between 0.5 and 10 m each way");
      }
      e.door = side_name(r.text(n[i], "door", p, e.door), r, p + ".door");
      e.door_width = r.within(n[i], "door_width", p, e.door_width, 0.5, 10, "m");
      e.speed = r.within(n[i], "speed", p, e.speed, 0.1, 20, "m/s");  // the fastest lifts: 20 m/s
      e.acceleration = r.within(n[i], "acceleration", p, e.acceleration, 0.1, 5, "m/s^2");
      e.door_time = r.within(n[i], "door_time", p, e.door_time, 0.5, 60, "s");
      e.floors = r.floors(n[i], p);
      e.initial_floor = n[i]["initial_floor"]
                            ? r.integer(n[i]["initial_floor"], p + ".initial_floor")
                            : std::numeric_limits<int>::min();
      b.elevators.push_back(e);
    }
  }
  for (auto& e : b.elevators)
    if (e.initial_floor == std::numeric_limits<int>::min())
      e.initial_floor = b.expand(e.floors).front();
  validate(b);
  return b;
}

}  // namespace

void validate(const BuildingSpec& b) {
  Reader r("'" + b.name + "'");
  auto check_floors = [&](const FloorSet& fs, const std::string& path) {
    for (size_t i = 0; i < fs.size(); ++i)
      if (!b.has_floor(fs[i]))
        r.fail(path + ".floors[" + std::to_string(i) + "]",
               "names floor " + std::to_string(fs[i]) + ", but the building has floors " +
                   std::to_string(b.lowest_floor) + " to " + std::to_string(b.highest_floor()));
  };
  auto inside = [&](const Rect& x, const std::string& path) {
    const Rect& f = b.footprint;
    if (x.x0 < f.x0 - 1e-9 || x.y0 < f.y0 - 1e-9 || x.x1 > f.x1 + 1e-9 || x.y1 > f.y1 + 1e-9)
      r.fail(path, "lies outside the footprint");
  };
  if (b.slab_thickness >= b.floor_height / 2)
    r.fail("floors.slab_thickness", "must be less than half the floor height");
  if (b.floor_height < 2.5)
    r.fail("floors.height", "must be at least 2.5 m (doors are 2.1 m high)");
  for (size_t i = 0; i < b.spaces.size(); ++i) {
    const std::string p = "spaces[" + std::to_string(i) + "]";
    inside(b.spaces[i].rect, p + ".rect");
    check_floors(b.spaces[i].floors, p);
  }
  for (size_t i = 0; i < b.walls.size(); ++i) {
    const std::string p = "walls[" + std::to_string(i) + "]";
    const WallSpec& w = b.walls[i];
    const Eigen::Vector2d d = w.to - w.from;
    if (std::abs(d.x()) > 1e-9 && std::abs(d.y()) > 1e-9) r.fail(p, "must be axis aligned");
    if (d.norm() < 1e-6) r.fail(p, "has zero length");
    for (size_t k = 0; k < w.doors.size(); ++k)
      if (w.doors[k].at < 0 || w.doors[k].at + w.doors[k].width > d.norm() + 1e-9)
        r.fail(p + ".doors[" + std::to_string(k) + "]", "does not fit in the wall");
    check_floors(w.floors, p);
  }
  for (size_t i = 0; i < b.clutter.size(); ++i) {
    const std::string p = "clutter[" + std::to_string(i) + "]";
    inside(b.clutter[i].rect, p + ".rect");
    check_floors(b.clutter[i].floors, p);
  }
  for (size_t i = 0; i < b.stairwells.size(); ++i) {
    const std::string p = "stairwells[" + std::to_string(i) + "]";
    const StairwellSpec& s = b.stairwells[i];
    inside(s.rect, p + ".rect");
    check_floors(s.floors, p);
    const std::vector<int> fl = b.expand(s.floors);
    if (fl.size() < 2) r.fail(p + ".floors", "must connect at least two floors");
    for (size_t k = 1; k < fl.size(); ++k)
      if (fl[k] != fl[k - 1] + 1) r.fail(p + ".floors", "must be consecutive");
    if (s.rise < 0.1 || s.rise > 0.25) r.fail(p + ".rise", "must be between 0.10 and 0.25 m");
    if (s.tread < 0.2 || s.tread > 0.4) r.fail(p + ".tread", "must be between 0.20 and 0.40 m");
    const bool along_x = s.up == "+x" || s.up == "-x";
    const double length = along_x ? s.rect.width() : s.rect.depth();
    const double width = along_x ? s.rect.depth() : s.rect.width();
    const int risers = std::max(2, static_cast<int>(std::lround(b.floor_height / (2 * s.rise))));
    const double need = s.floor_landing + (risers - 1) * s.tread + 1.0;
    if (length < need)
      r.fail(p + ".rect", "is too short for its flights: needs " + std::to_string(need) +
                              " m along " + s.up.substr(1));
    if (width < 1.9) r.fail(p + ".rect", "is too narrow for two flights: needs 1.9 m");
  }
  for (size_t i = 0; i < b.elevators.size(); ++i) {
    const std::string p = "elevators[" + std::to_string(i) + "]";
    const ElevatorSpec& e = b.elevators[i];
    check_floors(e.floors, p);
    if (b.expand(e.floors).size() < 2) r.fail(p + ".floors", "must serve at least two floors");
    if (!b.footprint.contains(e.center)) r.fail(p + ".center", "lies outside the footprint");
    const auto served = b.expand(e.floors);
    if (std::find(served.begin(), served.end(), e.initial_floor) == served.end())
      r.fail(p + ".initial_floor", "is not a served floor");
    if (e.door_width >= e.car_width) r.fail(p + ".door_width", "must be narrower than the car");
  }
  std::set<std::string> names;
  for (const auto& e : b.elevators)
    if (!names.insert(e.name).second) r.fail("elevators", "has two elevators named " + e.name);
}

BuildingSpec load_building(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError("building spec '" + path + "' does not exist or is not a file");
  std::ifstream in(path);
  if (!in) throw InputError("cannot read building spec '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_building_yaml(ss.str(), "'" + path + "'");
}

namespace {
YAML::Node rect_node(const Rect& r) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double v : {r.x0, r.y0, r.x1, r.y1}) n.push_back(v);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
YAML::Node point_node(const Eigen::Vector2d& p) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.push_back(p.x());
  n.push_back(p.y());
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
void put_floors(YAML::Node& n, const FloorSet& fs) {
  if (fs.empty()) return;
  YAML::Node f(YAML::NodeType::Sequence);
  for (int v : fs) f.push_back(v);
  f.SetStyle(YAML::EmitterStyle::Flow);
  n["floors"] = f;
}
}  // namespace

std::string building_to_yaml(const BuildingSpec& b) {
  YAML::Node root;
  root["name"] = b.name;
  root["floors"]["count"] = b.floor_count;
  root["floors"]["lowest"] = b.lowest_floor;
  root["floors"]["height"] = b.floor_height;
  root["floors"]["slab_thickness"] = b.slab_thickness;
  root["wall_thickness"] = b.wall_thickness;
  root["footprint"] = rect_node(b.footprint);
  for (const auto& s : b.spaces) {
    YAML::Node n;
    n["name"] = s.name;
    n["kind"] = s.kind;
    n["rect"] = rect_node(s.rect);
    for (const auto& d : s.doors) {
      YAML::Node dn;
      dn["side"] = d.side;
      dn["at"] = d.at;
      dn["width"] = d.width;
      dn.SetStyle(YAML::EmitterStyle::Flow);
      n["doors"].push_back(dn);
    }
    put_floors(n, s.floors);
    root["spaces"].push_back(n);
  }
  for (const auto& w : b.walls) {
    YAML::Node n;
    n["from"] = point_node(w.from);
    n["to"] = point_node(w.to);
    n["thickness"] = w.thickness;
    for (const auto& d : w.doors) {
      YAML::Node dn;
      dn["at"] = d.at;
      dn["width"] = d.width;
      dn["height"] = d.height;
      dn.SetStyle(YAML::EmitterStyle::Flow);
      n["doors"].push_back(dn);
    }
    put_floors(n, w.floors);
    root["walls"].push_back(n);
  }
  for (const auto& c : b.clutter) {
    YAML::Node n;
    n["name"] = c.name;
    n["rect"] = rect_node(c.rect);
    n["height"] = c.height;
    put_floors(n, c.floors);
    root["clutter"].push_back(n);
  }
  for (const auto& s : b.stairwells) {
    YAML::Node n;
    n["name"] = s.name;
    n["rect"] = rect_node(s.rect);
    n["up"] = s.up;
    n["rise"] = s.rise;
    n["tread"] = s.tread;
    n["floor_landing"] = s.floor_landing;
    n["door_width"] = s.door_width;
    put_floors(n, s.floors);
    root["stairwells"].push_back(n);
  }
  for (const auto& e : b.elevators) {
    YAML::Node n;
    n["name"] = e.name;
    n["center"] = point_node(e.center);
    n["car"] = point_node({e.car_width, e.car_depth});
    n["door"] = e.door;
    n["door_width"] = e.door_width;
    n["speed"] = e.speed;
    n["acceleration"] = e.acceleration;
    n["door_time"] = e.door_time;
    put_floors(n, e.floors);
    n["initial_floor"] = e.initial_floor;
    root["elevators"].push_back(n);
  }
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << root;
  return std::string(out.c_str()) + "\n";
}

BuildingSpec building_from_name_or_file(const std::string& name_or_path) {
  const auto names = preset_names();
  if (std::find(names.begin(), names.end(), name_or_path) != names.end())
    return building_preset(name_or_path);
  if (name_or_path.find('/') != std::string::npos || name_or_path.find(".y") != std::string::npos ||
      std::filesystem::exists(name_or_path))
    return load_building(name_or_path);
  return building_preset(name_or_path);  // throws, listing the presets
}

}  // namespace munes::sim
