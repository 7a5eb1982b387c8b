#pragma once
// The route check (route_check.hpp) of one simulated run's map, as `munes
// eval map --routes` reports it: between the places the run stood on, the
// map's routes against the building spec's.
#include <cstddef>
#include <limits>
#include <string>

#include "munes/io/map_folder.hpp"
#include "munes/planning/cost_model.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/simulate.hpp"
#include "munes/voxel/map_voxelizer.hpp"

namespace munes::eval {

struct MapRouteMetrics {
  bool checked = false;
  std::size_t planned = 0;  ///< every pair on two floors, both ways, four variants
  int found = 0, within = 0;
  double tolerance_ratio = 1.10;
  /// Largest and smallest ratio map / building of the routes found; NaN when none.
  double worst_ratio = std::numeric_limits<double>::quiet_NaN();
  double best_ratio = std::numeric_limits<double>::quiet_NaN();
  std::string worst;  ///< "F:x,y -> F:x,y, variant: map MEANS T s, building MEANS T s"
  std::string error;  ///< why the map gave no navigation map, when it did not
};

struct MapRouteOptions {
  voxel::MapVoxelizerOptions navigation;
  planning::PlannerConfig planner;
  int places_per_floor = 4;
};

/// The check of `folder` (in the building's frame: mapped from the run's
/// first true pose) against `spec`, between the places of `run`.
MapRouteMetrics map_route_metrics(const io::MapFolder& folder, const sim::BuildingSpec& spec,
                                  const sim::SimulationResult& run,
                                  const MapRouteOptions& options = {});

}  // namespace munes::eval
