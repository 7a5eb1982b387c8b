// munes eval routes: do routes planned on map folders match the building's?
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "commands.hpp"
#include "munes/core/error.hpp"
#include "munes/eval/route_check.hpp"
#include "munes/io/input_file.hpp"
#include "munes/io/tum.hpp"
#include "munes/sim/building.hpp"
#include "munes/voxel/building_raster.hpp"
#include "munes/voxel/map_voxelizer.hpp"

namespace munes::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double share_percent(int part, std::size_t whole) {
  return whole ? 100.0 * part / static_cast<double>(whole) : 0.0;
}

std::string recording_file(const std::string& dir, const char* name) {
  const std::string path = (fs::path(dir) / name).string();
  io::check_input_file(path, "recording folder: '" + path + "'");
  return path;
}

/// A folder without map.pcd is no map: say so before the voxelizer names the file.
voxel::NavigationMap read_map(const std::string& dir, const config::Parameters& params) {
  std::error_code ec;
  if (fs::is_directory(dir, ec) && !fs::exists(fs::path(dir) / "map.pcd", ec))
    throw InputError("map folder '" + dir +
                     "' has no map.pcd (munes map or munes simulate --map-out writes one)");
  return voxel::read_map_navigation(dir, params.navigation);
}

json route_json(const eval::PlannedRoute& r) {
  if (!r.found) return {{"found", false}, {"time_s", nullptr}, {"means", "none"}};
  return {{"found", true}, {"time_s", r.time_s}, {"means", r.means}};
}

/// Case i of the check on map m: its places (labels and indices into
/// "places"), variant, both routes and their ratio; null when i < 0.
json route_case_json(const eval::RouteCheck& c, const eval::MapRoutes& m, int i) {
  if (i < 0) return nullptr;
  const eval::RouteCase& k = c.cases[i];
  const eval::PlannedRoute &r = m.routes[i], &ref = c.building[i];
  return {{"from", eval::to_string(c.places[k.from])},
          {"to", eval::to_string(c.places[k.to])},
          {"from_place", k.from},
          {"to_place", k.to},
          {"variant", eval::to_string(k.variant)},
          {"building", route_json(ref)},
          {"map", route_json(r)},
          {"ratio", r.found ? json(r.time_s / ref.time_s) : json()}};
}

json check_json(const EvalRoutesOptions& o, const std::string& building, const eval::RouteCheck& c,
                double tolerance) {
  json places = json::array();
  for (const eval::RoutePlace& p : c.places)
    places.push_back({{"floor", p.floor}, {"x_m", p.x_m}, {"y_m", p.y_m}, {"stay_s", p.stay_s}});
  json variants = json::array();
  for (eval::RouteVariant v : eval::kRouteVariants) variants.push_back(eval::to_string(v));
  json maps = json::array();
  for (const eval::MapRoutes& m : c.maps) {
    json means = json::array();
    for (const auto& [key, count] : m.means)
      means.push_back({{"building", key.first}, {"map", key.second}, {"routes", count}});
    json routes = json::array();
    for (std::size_t i = 0; i < c.cases.size(); ++i)
      routes.push_back(route_case_json(c, m, static_cast<int>(i)));
    maps.push_back({{"path", m.name},
                    {"routes_planned", c.cases.size()},
                    {"routes_found", m.found},
                    {"routes_within", m.within},
                    {"within_percent", share_percent(m.within, c.cases.size())},
                    {"worst_ratio", m.worst_case < 0 ? json() : json(m.worst_ratio)},
                    {"worst", route_case_json(c, m, m.worst_case)},
                    {"best_ratio", m.best_case < 0 ? json() : json(m.best_ratio)},
                    {"best", route_case_json(c, m, m.best_case)},
                    {"places_moved", m.places_moved},
                    {"places_off_map", m.places_off_map},
                    {"means", means},
                    {"routes", routes}});
  }
  return {{"format", "munes.route-check/1"},
          {"recording", o.recording},
          {"building", building},
          {"tolerance_ratio", tolerance},
          {"pairs", "every place with every place on another floor, both ways"},
          {"variants", variants},
          {"places", places},
          {"building_places_moved", c.building_places_moved},
          {"building_places_off_map", c.building_places_off_map},
          {"routes_planned", c.cases.size()},
          {"routes_left_out", c.left_out},
          {"maps", maps}};
}

void print_check(const EvalRoutesOptions& o, const std::string& building, const eval::RouteCheck& c,
                 double tolerance) {
  std::set<int> floors;
  int stays = 0;
  for (const eval::RoutePlace& p : c.places) floors.insert(p.floor), stays += p.stay_s > 0;
  std::printf(
      "recording %s (%s): %zu places on %zu floors, %d where it stood still, %zu on its path\n",
      o.recording.c_str(), building.c_str(), c.places.size(), floors.size(), stays,
      c.places.size() - stays);
  for (const eval::RoutePlace& p : c.places)
    if (p.stay_s > 0)
      std::printf("  %-16s stood %.1f s\n", eval::to_string(p).c_str(), p.stay_s);
    else
      std::printf("  %-16s walked past\n", eval::to_string(p).c_str());
  std::printf(
      "routes: %zu (pairs on two floors, both ways; defaults, no-stairs, cars-at-start, "
      "cars-at-goal); %d the building cannot plan, left out\n",
      c.cases.size(), c.left_out);
  for (const eval::MapRoutes& m : c.maps) {
    std::printf("%s: %zu routes, %d found, %d within %.2fx of the building's (%.1f %%)\n",
                m.name.c_str(), c.cases.size(), m.found, m.within, tolerance,
                share_percent(m.within, c.cases.size()));
    if (m.worst_case >= 0) {
      const eval::PlannedRoute &w = m.routes[m.worst_case], &ref = c.building[m.worst_case];
      std::printf("  ratio %.3f to %.3f; worst %s: %s %.1f s, the building %s %.1f s\n",
                  m.best_ratio, m.worst_ratio, eval::case_label(c, m.worst_case).c_str(),
                  w.means.c_str(), w.time_s, ref.means.c_str(), ref.time_s);
    }
    std::string means;
    for (const auto& [key, count] : m.means)
      means += (means.empty() ? "" : ", ") + key.first + " -> " + key.second + " " +
               std::to_string(count);
    std::printf("  means (building -> map): %s\n", means.c_str());
    if (m.places_moved || m.places_off_map)
      std::printf("  places: %d moved to the nearest free voxel, %d off the map\n", m.places_moved,
                  m.places_off_map);
  }
}

}  // namespace

int run_eval_routes(const EvalRoutesOptions& o) {
  if (o.maps.empty()) throw InputError("give at least one --map");
  if (o.places < 1) throw InputError("--places must be at least 1");
  std::error_code ec;
  if (!fs::is_directory(o.recording, ec))
    throw InputError("recording '" + o.recording + "' is not a folder (munes simulate --out)");
  const std::string spec_path = recording_file(o.recording, "building.yaml");
  const std::string truth_path = recording_file(o.recording, "groundtruth.tum");
  const std::string segments_path = recording_file(o.recording, "segments.json");

  const sim::BuildingSpec spec = sim::building_from_name_or_file(spec_path);
  eval::PlaceRule rule;
  rule.per_floor = o.places;
  const Trajectory truth = io::read_tum(truth_path);
  if (truth.empty()) throw InputError("recording folder: '" + truth_path + "' has no poses");
  const std::vector<eval::RoutePlace> places =
      eval::choose_places(truth, eval::read_floor_stretches(segments_path), rule);
  std::set<int> floors;
  for (const eval::RoutePlace& p : places) floors.insert(p.floor);
  if (floors.size() < 2)
    throw InputError("recording '" + o.recording +
                     "' stood on fewer than two floors: no pair of places to plan between");

  std::vector<voxel::NavigationMap> maps;
  for (const std::string& dir : o.maps) maps.push_back(read_map(dir, o.params));
  voxel::RasterOptions raster;
  raster.voxel_size = o.params.navigation.voxel_size;
  const voxel::NavigationMap building = voxel::rasterize_building(spec, raster);

  std::vector<std::pair<std::string, const voxel::NavigationMap*>> named;
  for (std::size_t i = 0; i < maps.size(); ++i) named.emplace_back(o.maps[i], &maps[i]);
  eval::RouteCheckOptions options;
  options.planner = o.params.planner;
  const eval::RouteCheck check = eval::check_routes(building, named, places, options);
  if (o.json)
    std::cout << check_json(o, spec.name, check, options.tolerance).dump(2) << "\n";
  else
    print_check(o, spec.name, check, options.tolerance);
  return kOk;
}

}  // namespace munes::cli
