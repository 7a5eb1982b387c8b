#pragma once
// Whether a map plans the building's routes (issues 33 and 35): between the
// places a simulated recording stood on, on different floors, the fastest
// routes on each map against those on the building's own spec, with the
// defaults, without stairs, and with the cars on the start or goal floor.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "munes/core/trajectory.hpp"
#include "munes/planning/cost_model.hpp"
#include "munes/voxel/navigation_map.hpp"

namespace munes::eval {

/// An interval of a recording spent on one floor (a "floor" segment of
/// segments.json), absolute stamps as groundtruth.tum's.
struct FloorStretch {
  int floor = 0;
  double t_start_s = 0, t_end_s = 0;
};

/// The floor segments of a recording's segments.json; throws InputError
/// naming the file when it is missing, not JSON or a segment lacks a field.
std::vector<FloorStretch> read_floor_stretches(const std::string& segments_json_path);

/// A place the robot was at: floor (as the spec numbers it) and the true
/// sensor's x, y, which are the robot's feet.
struct RoutePlace {
  int floor = 0;
  double x_m = 0, y_m = 0;
  double stay_s = 0;  ///< how long it stood there; 0: a point of its walked path
};

/// "F:x,y" with centimetres, as `munes plan` takes a place.
std::string to_string(const RoutePlace& place);

/// How places are chosen on each floor: the middles of the longest stays
/// (the sensor within `still_radius_m` of where it stopped for at least
/// `min_stay_s`), longest first, each at least `min_spacing_m` from the
/// places already chosen on that floor; while a floor has fewer than
/// `per_floor`, the point of its walked path farthest from those chosen
/// (the middle of the path when none is), again at least `min_spacing_m` away.
struct PlaceRule {
  int per_floor = 4;
  double min_spacing_m = 2.0;
  double still_radius_m = 0.1;
  double min_stay_s = 1.0;
};

/// Places floor by floor (ascending floors); throws InputError on a rule out of range.
std::vector<RoutePlace> choose_places(const Trajectory& truth,
                                      const std::vector<FloorStretch>& stretches,
                                      const PlaceRule& rule = {});

/// The four ways each pair is planned.
enum class RouteVariant { kDefaults, kNoStairs, kCarsAtStart, kCarsAtGoal };
/// "defaults", "no-stairs", "cars-at-start", "cars-at-goal".
const char* to_string(RouteVariant variant);
inline constexpr RouteVariant kRouteVariants[] = {RouteVariant::kDefaults, RouteVariant::kNoStairs,
                                                  RouteVariant::kCarsAtStart,
                                                  RouteVariant::kCarsAtGoal};

/// One route on one map.
struct PlannedRoute {
  bool found = false;
  double time_s = 0;
  std::string means;  ///< "stairs", "elevator", "stairs+elevator" or "walk"; empty: not found
};

/// A pair of places (indices into RouteCheck::places) and a variant.
struct RouteCase {
  int from = 0, to = 0;
  RouteVariant variant = RouteVariant::kDefaults;
};

/// A map against the building: one entry per case of RouteCheck::cases.
struct MapRoutes {
  std::string name;
  std::vector<PlannedRoute> routes;
  int found = 0, within = 0;
  /// Largest and smallest time ratio (map over building) of the routes found,
  /// and their indices into cases (-1 when none was found).
  double worst_ratio = 0, best_ratio = 0;
  int worst_case = -1, best_case = -1;
  /// Places that are not on a free floor voxel of this map, taken to the
  /// nearest one within RouteCheckOptions::snap_radius_m; places beyond that
  /// (or on a floor the map lacks) give no route.
  int places_moved = 0, places_off_map = 0;
  /// (building's means, map's means) -> routes; the map's is "none" when it found none.
  std::map<std::pair<std::string, std::string>, int> means;
};

struct RouteCheckOptions {
  planning::PlannerConfig planner;  ///< the defaults; kNoStairs turns stairs off
  double tolerance = 1.10;          ///< a route is within when map / building <= this
  double snap_radius_m = 0.75;
};

struct RouteCheck {
  std::vector<RoutePlace> places;
  /// Every ordered pair of places on different floors (both ways) times every
  /// variant, but those the building cannot plan.
  std::vector<RouteCase> cases;
  std::vector<PlannedRoute> building;  ///< the reference, one per case
  int left_out = 0;                    ///< cases the building itself cannot plan
  int building_places_moved = 0, building_places_off_map = 0;  ///< as MapRoutes'
  std::vector<MapRoutes> maps;
};

/// "F:x,y -> F:x,y, variant" of case i of the check.
std::string case_label(const RouteCheck& check, int i);

/// Plans every case on the building and on each named map. The cars wait
/// where the building's cars wait (kDefaults, kNoStairs: a map's car where
/// the building's car in the same shaft waits, when it serves that floor, as
/// the map cannot know it) or, every car that serves it, on the start
/// (kCarsAtStart) or goal floor (kCarsAtGoal). Throws
/// InputError on an invalid planner config.
RouteCheck check_routes(
    const voxel::NavigationMap& building,
    const std::vector<std::pair<std::string, const voxel::NavigationMap*>>& maps,
    const std::vector<RoutePlace>& places, const RouteCheckOptions& options = {});

}  // namespace munes::eval
