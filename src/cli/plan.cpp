// munes plan: the fastest route between two places.
#include "munes/planning/planner.hpp"
#include "navigation_input.hpp"

namespace munes::cli {

int run_plan(const PlanOptions& o) {
  const planning::PlannerConfig config = planner_config(o.nav);
  const voxel::NavigationMap map = load_navigation_map(o.nav);
  planning::Planner planner(map, config);
  const planning::CarFloors cars = planner.with_assignments(planner.map_cars(), o.nav.elevators);
  try {
    const planning::Leg leg =
        planner.plan(planning::parse_location(o.from), planning::parse_location(o.to), cars);
    report_itinerary(o.nav, map, {leg}, {0, 1});
  } catch (const planning::NoRouteError& e) {
    return report_no_route(e);
  }
  return kOk;
}

}  // namespace munes::cli
