#pragma once
// What `munes plan` and `munes tour` share: loading the navigation map,
// the planner config from the options, and printing an itinerary.
#include <vector>

#include "commands.hpp"
#include "munes/planning/planner.hpp"

namespace munes::cli {

/// Exactly one of --building, --map, --voxels; throws InputError.
voxel::NavigationMap load_navigation_map(const NavigationOptions& o);
planning::PlannerConfig planner_config(const NavigationOptions& o);
/// Prints the legs as text or JSON and writes the SVG top views if asked.
void report_itinerary(const NavigationOptions& o, const voxel::NavigationMap& map,
                      const std::vector<planning::Leg>& legs, const std::vector<int>& order);
/// Prints "munes: error: no route: ..." and returns kNoRoute.
int report_no_route(const planning::NoRouteError& e);

}  // namespace munes::cli
