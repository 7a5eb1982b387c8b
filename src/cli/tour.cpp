// munes tour: visit several places in the fastest order (MF-TSP).
#include "munes/planning/tour.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "munes/core/error.hpp"
#include "navigation_input.hpp"

namespace munes::cli {
namespace {

std::vector<planning::Location> read_stops(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError("stops file '" + path + "' is not a readable file");
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap() || !root["stops"] || !root["stops"].IsSequence() || root["stops"].size() == 0)
      throw InputError(path + ": expected stops: [\"F:x,y\", ...] with at least a start");
    std::vector<planning::Location> stops;
    for (const auto& item : root["stops"]) {
      if (!item.IsScalar()) throw InputError(path + ": each stop must be a string \"F:x,y\"");
      stops.push_back(planning::parse_location(item.as<std::string>()));
    }
    return stops;
  } catch (const YAML::Exception& e) {
    throw InputError("cannot read stops file " + path + ": " + e.msg);
  }
}

}  // namespace

int run_tour(const TourCliOptions& o) {
  if (o.order != "optimal" && o.order != "fixed")
    throw InputError("--order must be optimal or fixed, got '" + o.order + "'");
  const planning::PlannerConfig config = planner_config(o.nav);
  const std::vector<planning::Location> stops = read_stops(o.stops_file);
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
