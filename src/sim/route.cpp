// Routes given step by step (`munes simulate --route FILE`).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>

#include "munes/core/error.hpp"
#include "munes/io/input_file.hpp"
#include "munes/sim/scenario.hpp"

namespace munes::sim {

RouteSpec parse_route_yaml(const std::string& text, const std::string& source) {
  auto fail = [&](const std::string& field, const std::string& why) {
    throw InputError("route " + source + ": field '" + field + "' " + why);
  };
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError("route " + source + ": not valid YAML (line " +
                     std::to_string(e.mark.line + 1) + ": " + e.msg + ")");
  }
  RouteSpec r;
  try {
    const YAML::Node start = root["start"];
    if (!start || !start.IsMap()) fail("start", "is required: {floor, x, y, yaw_deg}");
    if (!start["floor"] || !start["x"] || !start["y"]) fail("start", "needs floor, x and y");
    r.start_floor = start["floor"].as<int>();
    r.start = {start["x"].as<double>(), start["y"].as<double>()};
    r.start_yaw = (start["yaw_deg"] ? start["yaw_deg"].as<double>() : 0.0) * M_PI / 180;
    const YAML::Node steps = root["steps"];
    if (!steps || !steps.IsSequence() || steps.size() == 0)
      fail("steps", "must be a non-empty list");
    for (size_t i = 0; i < steps.size(); ++i) {
      const std::string f = "steps[" + std::to_string(i) + "]";
      const YAML::Node st = steps[i];
      RouteStep step;
      if (st["walk"]) {
        if (!st["walk"].IsSequence() || st["walk"].size() != 2) fail(f + ".walk", "must be [x, y]");
        step.kind = RouteStep::Kind::Walk;
        step.goal = {st["walk"][0].as<double>(), st["walk"][1].as<double>()};
      } else if (st["pause"]) {
        step.kind = RouteStep::Kind::Pause;
        step.seconds = st["pause"].as<double>();
        if (!(step.seconds >= 0)) fail(f + ".pause", "must be zero or positive seconds");
      } else if (st["stairs"] || st["elevator"]) {
        const bool stairs = static_cast<bool>(st["stairs"]);
        const YAML::Node n = stairs ? st["stairs"] : st["elevator"];
        const std::string g = f + (stairs ? ".stairs" : ".elevator");
        if (!n.IsMap() || !n["to"]) fail(g, "needs {to: FLOOR}");
        step.kind = stairs ? RouteStep::Kind::Stairs : RouteStep::Kind::Elevator;
        step.to_floor = n["to"].as<int>();
        if (n["via"]) step.via = n["via"].as<std::string>();
      } else {
        fail(f, "must be one of walk, pause, stairs, elevator");
      }
      r.steps.push_back(step);
    }
  } catch (const YAML::Exception& e) {
    throw InputError("route " + source + ": a field has the wrong type (" + e.msg + ")");
  }
  return r;
}

RouteSpec load_route(const std::string& path) {
  std::ifstream in = io::open_input(path, "route '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_route_yaml(ss.str(), "'" + path + "'");
}

namespace {

/// The stairwell or elevator a step uses: the one named, or the first that
/// links the two floors.
/// The stairwell or elevator a step uses: the one named, or the first of
/// those that link the two floors.
template <typename Layouts>
std::optional<size_t> connector(const Layouts& items, const std::vector<size_t>& linking,
                                const RouteStep& st, const std::string& where, const char* what) {
  if (st.via.empty())
    return linking.empty() ? std::nullopt : std::optional<size_t>(linking.front());
  for (size_t k = 0; k < items.size(); ++k)
    if (items[k].spec->name == st.via) return k;
  throw InputError(where + "no " + what + " named '" + st.via + "'");
}

}  // namespace

Motion plan_route(const BuildingSpec& spec, const BuildingGeometry& geo, const RouteSpec& route,
                  const MotionConfig& config) {
  if (!spec.has_floor(route.start_floor))
    throw InputError("route: start floor " + std::to_string(route.start_floor) +
                     " is not a floor of building '" + spec.name + "'");
  MotionBuilder mb(spec, geo, config, route.start_floor, route.start, route.start_yaw);
  if (!mb.grid(route.start_floor).free(route.start))
    throw InputError("route: the start lies in a wall, an obstacle or outside the building");
  mb.pause(2.0);  // stand still first, as a real recording does
  for (size_t i = 0; i < route.steps.size(); ++i) {
    const RouteStep& st = route.steps[i];
    const std::string where = "route step " + std::to_string(i) + ": ";
    const std::string floors = std::to_string(mb.floor()) + " and " + std::to_string(st.to_floor);
    switch (st.kind) {
      case RouteStep::Kind::Walk:
        if (!mb.walk_to(st.goal))
          throw InputError(where + "cannot walk to (" + std::to_string(st.goal.x()) + ", " +
                           std::to_string(st.goal.y()) + ") on floor " +
                           std::to_string(mb.floor()) +
                           ": it is in a wall or an obstacle, or cannot be reached");
        break;
      case RouteStep::Kind::Pause:
        mb.pause(st.seconds);
        break;
      case RouteStep::Kind::Stairs: {
        const auto k = connector(geo.stairwells, stairwells_linking(geo, mb.floor(), st.to_floor),
                                 st, where, "stairwell");
        if (!k || !mb.take_stairs(*k, st.to_floor))
          throw InputError(where + "no stairs between floors " + floors +
                           " (stairs go one storey at a time)");
        break;
      }
      case RouteStep::Kind::Elevator: {
        const auto k = connector(geo.elevators, elevators_linking(geo, mb.floor(), st.to_floor), st,
                                 where, "elevator");
        if (!k || !mb.ride_elevator(*k, st.to_floor))
          throw InputError(where + "no elevator serves floors " + floors);
        break;
      }
    }
  }
  mb.pause(10.0);  // and stand still at the end
  mb.finish();
  return to_motion(mb);
}

}  // namespace munes::sim
