#include "navigation_input.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "munes/core/error.hpp"
#include "munes/sim/building.hpp"
#include "munes/voxel/building_raster.hpp"
#include "munes/voxel/map_voxelizer.hpp"
#include "munes/voxel/top_view.hpp"
#include "munes/voxel/voxel_csv.hpp"

namespace munes::cli {

voxel::NavigationMap load_navigation_map(const NavigationOptions& o) {
  const int sources = !o.building.empty() + !o.map_dir.empty() + !o.voxels.empty();
  if (sources != 1) throw InputError("give exactly one of --building, --map, --voxels");
  if (!(o.voxel_size > 0)) throw InputError("--voxel-size must be positive");
  if (!o.map_dir.empty()) {
    if (!(o.robot_radius >= 0)) throw InputError("--robot-radius must not be negative");
    if (o.max_ground_ring < 0) throw InputError("--max-ground-ring must not be negative");
    voxel::MapVoxelizerOptions options = o.params.navigation;
    options.voxel_size = o.voxel_size;
    options.robot_radius = o.robot_radius;
    options.max_ground_ring = o.max_ground_ring;
    return voxel::read_map_navigation(o.map_dir, options);
  }
  if (!o.voxels.empty())
    return voxel::read_voxel_csv(o.voxels, {o.voxel_size, o.voxel_size, o.voxel_size});
  voxel::RasterOptions raster;
  raster.voxel_size = o.voxel_size;
  return voxel::rasterize_building(sim::building_from_name_or_file(o.building), raster);
}

planning::PlannerConfig planner_config(const NavigationOptions& o) {
  planning::PlannerConfig c = o.params.planner;
  c.robot_speed = o.robot_speed;
  c.elevator_speed = o.elevator_speed;
  c.stairs_speed = o.stairs_speed;
  c.allow_stairs = !o.no_stairs;
  c.call_ahead = o.call_ahead;
  c.elevator_door_time = o.door_time;
  c.validate();
  return c;
}

void report_itinerary(const NavigationOptions& o, const voxel::NavigationMap& map,
                      const std::vector<planning::Leg>& legs, const std::vector<int>& order) {
  if (!o.svg_dir.empty()) {
    std::vector<voxel::Polyline> routes;
    for (const auto& leg : legs) {
      voxel::Polyline line;
      for (const auto& s : leg.segments) line.insert(line.end(), s.points.begin(), s.points.end());
      routes.push_back(std::move(line));
    }
    voxel::write_floor_svgs(map, o.svg_dir, routes);
  }
  if (o.json) {
    std::printf("%s\n", planning::itinerary_json(legs, order).dump(2).c_str());
    return;
  }
  double t0 = 0;
  for (const auto& leg : legs) {
    std::printf("%s -> %s: %.1f s\n", leg.from.c_str(), leg.to.c_str(), leg.time_s);
    for (const auto& s : leg.segments) {
      std::printf("  %-8s %7.1f - %7.1f s %7.1f m", planning::to_string(s.mode), t0 + s.t_start_s,
                  t0 + s.t_end_s, s.length_m);
      if (s.mode == planning::MoveMode::kRide)
        std::printf("  %s: car from floor %d, wait %.1f s, floor %d -> %d, ride %.1f s",
                    s.elevator.c_str(), s.call_floor, s.wait_s, s.board_floor, s.exit_floor,
                    s.ride_s + s.door_s);
      else
        std::printf(
            "  floor %d%s", s.floor_start,
            s.floor_end != s.floor_start ? (" -> " + std::to_string(s.floor_end)).c_str() : "");
      std::printf("\n");
    }
    t0 += leg.time_s;
  }
  std::printf("total %.1f s\n", t0);
}

int report_no_route(const planning::NoRouteError& e) {
  std::fprintf(stderr, "munes: error: %s\n", e.what());
  return kNoRoute;
}

}  // namespace munes::cli
