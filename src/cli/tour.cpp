// munes tour: visit several places in the fastest order (MF-TSP).
#include "munes/planning/tour.hpp"

#include "munes/core/error.hpp"
#include "munes/planning/stops.hpp"
#include "navigation_input.hpp"

namespace munes::cli {

int run_tour(const TourCliOptions& o) {
  if (o.order != "optimal" && o.order != "fixed")
    throw InputError("--order must be optimal or fixed, got '" + o.order + "'");
  const planning::PlannerConfig config = planner_config(o.nav);
  const std::vector<planning::Location> stops = planning::read_stops_file(o.stops_file);
  const voxel::NavigationMap map = load_navigation_map(o.nav);
  planning::Planner planner(map, config);
  const planning::CarFloors cars = planner.with_assignments(planner.map_cars(), o.nav.elevators);
  planning::TourOptions options;
  options.order = o.order == "fixed" ? planning::TourOrder::kFixed : planning::TourOrder::kOptimal;
  options.return_to_start = o.return_to_start;
  try {
    planning::TourSolver solver(planner, stops, cars);
    const planning::Tour tour = solver.solve(options);
    report_itinerary(o.nav, map, tour.legs, tour.order);
  } catch (const planning::NoRouteError& e) {
    return report_no_route(e);
  }
  return kOk;
}

}  // namespace munes::cli
