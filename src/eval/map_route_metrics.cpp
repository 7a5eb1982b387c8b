#include "munes/eval/map_route_metrics.hpp"

#include <cstdio>
#include <set>

#include "munes/core/error.hpp"
#include "munes/eval/route_check.hpp"
#include "munes/voxel/building_raster.hpp"

namespace munes::eval {
namespace {

// "F:x,y -> F:x,y, variant: map MEANS T s, building MEANS T s"
std::string case_text(const RouteCheck& c, const MapRoutes& m, int i) {
  const PlannedRoute &map = m.routes[static_cast<std::size_t>(i)],
                     &building = c.building[static_cast<std::size_t>(i)];
  char b[160];
  std::snprintf(b, sizeof b, ": map %s %.1f s, building %s %.1f s", map.means.c_str(), map.time_s,
                building.means.c_str(), building.time_s);
  return case_label(c, i) + b;
}

}  // namespace

MapRouteMetrics map_route_metrics(const io::MapFolder& folder, const sim::BuildingSpec& spec,
                                  const sim::SimulationResult& run, const MapRouteOptions& o) {
  MapRouteMetrics r;
  r.checked = true;
  std::vector<FloorStretch> stretches;
  for (const sim::MotionSegment& s : run.motion.segments)
    if (s.kind == "floor")
      stretches.push_back({s.floor, run.epoch + s.t_start, run.epoch + s.t_end});
  PlaceRule rule;
  rule.per_floor = o.places_per_floor;
  const std::vector<RoutePlace> places =
      choose_places(Trajectory(run.ground_truth), stretches, rule);
  std::set<int> floors;
  for (const RoutePlace& p : places) floors.insert(p.floor);
  if (floors.size() < 2) return r;  // one floor: no pair to plan between
  voxel::NavigationMap map;
  try {
    map = voxel::voxelize_map_folder(folder, o.navigation);
  } catch (const InputError& e) {
    r.error = e.what();
    return r;
  }
  voxel::RasterOptions raster;
  raster.voxel_size = o.navigation.voxel_size;
  const voxel::NavigationMap building = voxel::rasterize_building(spec, raster);
  RouteCheckOptions options;
  options.planner = o.planner;
  const RouteCheck c = check_routes(building, {{"map", &map}}, places, options);
  const MapRoutes& m = c.maps.front();
  r.planned = c.cases.size(), r.found = m.found, r.within = m.within;
  r.tolerance_ratio = options.tolerance;
  if (m.worst_case >= 0) {
    r.worst_ratio = m.worst_ratio, r.best_ratio = m.best_ratio;
    r.worst = case_text(c, m, m.worst_case);
  }
  return r;
}

}  // namespace munes::eval
