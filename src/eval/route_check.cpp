#include "munes/eval/route_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>

#include "munes/core/error.hpp"
#include "munes/io/input_file.hpp"
#include "munes/planning/planner.hpp"

namespace munes::eval {
namespace {

using nlohmann::json;

struct Sample {
  double t = 0;
  Eigen::Vector2d xy;
};

struct Stay {
  double duration_s = 0;
  Eigen::Vector2d xy;
};

/// The stretches of `samples` in which the sensor stays within the rule's
/// radius of where it stopped for at least its shortest stay.
void find_stays(const std::vector<Sample>& samples, const PlaceRule& rule,
                std::vector<Stay>& stays) {
  std::size_t i = 0;
  while (i < samples.size()) {
    std::size_t j = i;
    while (j + 1 < samples.size() &&
           (samples[j + 1].xy - samples[i].xy).norm() <= rule.still_radius_m)
      ++j;
    const double duration = samples[j].t - samples[i].t;
    if (duration >= rule.min_stay_s) {
      stays.push_back({duration, samples[(i + j) / 2].xy});
      i = j + 1;
    } else {
      ++i;
    }
  }
}

/// One floor's stays and its walked path, a point about every kPathStepM.
struct FloorTrack {
  std::vector<Stay> stays;
  std::vector<Eigen::Vector2d> path;
};

constexpr double kPathStepM = 0.25;

double distance_to(const std::vector<RoutePlace>& chosen, const Eigen::Vector2d& xy) {
  double d = std::numeric_limits<double>::infinity();
  for (const RoutePlace& p : chosen) d = std::min(d, (Eigen::Vector2d(p.x_m, p.y_m) - xy).norm());
  return d;
}

std::vector<RoutePlace> places_on(int floor, FloorTrack track, const PlaceRule& rule) {
  std::vector<RoutePlace> chosen;
  const auto take = [&](const Eigen::Vector2d& xy, double stay_s) {
    chosen.push_back({floor, xy.x(), xy.y(), stay_s});
  };
  std::stable_sort(track.stays.begin(), track.stays.end(),
                   [](const Stay& a, const Stay& b) { return a.duration_s > b.duration_s; });
  for (const Stay& s : track.stays)
    if (static_cast<int>(chosen.size()) < rule.per_floor &&
        distance_to(chosen, s.xy) >= rule.min_spacing_m)
      take(s.xy, s.duration_s);
  if (chosen.empty() && !track.path.empty()) take(track.path[track.path.size() / 2], 0);
  while (static_cast<int>(chosen.size()) < rule.per_floor) {
    double farthest = -1;
    const Eigen::Vector2d* best = nullptr;
    for (const Eigen::Vector2d& xy : track.path)
      if (const double d = distance_to(chosen, xy); d > farthest) farthest = d, best = &xy;
    if (!best || farthest < rule.min_spacing_m) break;
    take(*best, 0);
  }
  return chosen;
}

/// The voxel of a place on map, or the nearest free floor voxel within
/// snap_m; -1 when there is none.
int place_node(const voxel::NavigationMap& map, const RoutePlace& place, double snap_m,
               bool& moved) {
  moved = false;
  const int f = place.floor - map.lowest_floor();
  if (f < 0 || f >= map.floor_count()) return -1;
  const int id = map.find(map.index_on_floor(f, place.x_m, place.y_m));
  if (id >= 0 && map.voxel(id).kind == voxel::VoxelKind::kFloor) return id;
  const int nearest = map.nearest_floor_voxel(f, place.x_m, place.y_m);
  if (nearest < 0) return -1;
  const Eigen::Vector3d p = map.position(map.voxel(nearest).index);
  if (std::hypot(p.x() - place.x_m, p.y() - place.y_m) > snap_m) return -1;
  moved = true;
  return nearest;
}

std::string means_of(const planning::Leg& leg) {
  bool stairs = false, ride = false;
  for (const planning::Segment& s : leg.segments) {
    stairs |= s.mode == planning::MoveMode::kStairs;
    ride |= s.mode == planning::MoveMode::kRide;
  }
  if (stairs && ride) return "stairs+elevator";
  return stairs ? "stairs" : ride ? "elevator" : "walk";
}

/// One map's planners (with and without stairs) and its places' voxels.
class MapPlanner {
 public:
  MapPlanner(const voxel::NavigationMap& map, const std::vector<RoutePlace>& places,
             const RouteCheckOptions& options)
      : map_(map), places_(places) {
    planning::PlannerConfig no_stairs = options.planner;
    no_stairs.allow_stairs = false;
    with_stairs_ = std::make_unique<planning::Planner>(map, options.planner);
    without_stairs_ = std::make_unique<planning::Planner>(map, no_stairs);
    for (const RoutePlace& p : places) {
      bool was_moved = false;
      nodes_.push_back(place_node(map, p, options.snap_radius_m, was_moved));
      moved += was_moved;
      off_map += nodes_.back() < 0;
    }
  }

  PlannedRoute plan(const RouteCase& c) {
    PlannedRoute r;
    const int from = nodes_[c.from], to = nodes_[c.to];
    if (from < 0 || to < 0) return r;
    planning::Planner& planner =
        c.variant == RouteVariant::kNoStairs ? *without_stairs_ : *with_stairs_;
    planning::CarFloors cars = waiting_.empty() ? planner.map_cars() : waiting_;
    if (c.variant == RouteVariant::kCarsAtStart || c.variant == RouteVariant::kCarsAtGoal) {
      const int floor = places_[c.variant == RouteVariant::kCarsAtStart ? c.from : c.to].floor -
                        map_.lowest_floor();
      for (std::size_t e = 0; e < cars.size(); ++e) {
        const auto& served = map_.elevators()[e].floors_served;
        if (std::find(served.begin(), served.end(), floor) != served.end()) cars[e] = floor;
      }
    }
    try {
      const planning::Leg leg = planner.plan_nodes(from, to, cars, "", "");
      r.found = true;
      r.time_s = leg.time_s;
      r.means = means_of(leg);
    } catch (const planning::NoRouteError&) {
    }
    return r;
  }

  /// Each car waits where the car of `building` in the same shaft (centres
  /// within a metre) waits, when it serves that floor: a map cannot know
  /// where a car is, and the routes are to compare like with like.
  void wait_as(const voxel::NavigationMap& building) {
    waiting_ = with_stairs_->map_cars();
    for (std::size_t e = 0; e < map_.elevators().size(); ++e) {
      const voxel::Elevator& car = map_.elevators()[e];
      const Eigen::Vector3d at = map_.position({car.x, car.y, 0});
      for (const voxel::Elevator& b : building.elevators()) {
        const Eigen::Vector3d there = building.position({b.x, b.y, 0});
        if ((at - there).head<2>().norm() > 1.0) continue;
        const int floor = b.current_floor + building.lowest_floor() - map_.lowest_floor();
        if (std::find(car.floors_served.begin(), car.floors_served.end(), floor) !=
            car.floors_served.end())
          waiting_[e] = floor;
      }
    }
  }

  int moved = 0, off_map = 0;

 private:
  const voxel::NavigationMap& map_;
  const std::vector<RoutePlace>& places_;
  std::unique_ptr<planning::Planner> with_stairs_, without_stairs_;
  std::vector<int> nodes_;
  planning::CarFloors waiting_;  ///< the cars' floors for the defaults; empty: the map's
};

}  // namespace

std::vector<FloorStretch> read_floor_stretches(const std::string& path) {
  std::ifstream in = io::open_input(path, "recording folder: '" + path + "'");
  std::vector<FloorStretch> out;
  try {
    const json j = json::parse(in);
    if (!j.contains("segments") || !j["segments"].is_array())
      throw InputError("recording folder: '" + path + "' has no segments array");
    for (const json& s : j["segments"])
      if (s.at("kind").get<std::string>() == "floor")
        out.push_back({s.at("floor").get<int>(), s.at("t_start_s").get<double>(),
                       s.at("t_end_s").get<double>()});
  } catch (const json::exception& e) {
    throw InputError("recording folder: '" + path + "' is not a segments.json (" + e.what() + ")");
  }
  return out;
}

std::vector<RoutePlace> choose_places(const Trajectory& truth,
                                      const std::vector<FloorStretch>& stretches,
                                      const PlaceRule& rule) {
  if (rule.per_floor < 1) throw InputError("places per floor must be at least 1");
  if (!(rule.min_spacing_m >= 0) || !(rule.still_radius_m > 0) || !(rule.min_stay_s > 0))
    throw InputError("place rule: spacing, still radius and stay must be positive");
  const std::vector<StampedPose>& poses = truth.poses();
  std::map<int, FloorTrack> floors;
  for (const FloorStretch& s : stretches) {
    auto it = std::lower_bound(poses.begin(), poses.end(), s.t_start_s,
                               [](const StampedPose& p, double t) { return p.stamp < t; });
    std::vector<Sample> samples;
    for (; it != poses.end() && it->stamp <= s.t_end_s; ++it)
      samples.push_back({it->stamp, it->position.head<2>()});
    FloorTrack& track = floors[s.floor];
    find_stays(samples, rule, track.stays);
    for (const Sample& x : samples)
      if (track.path.empty() || (x.xy - track.path.back()).norm() >= kPathStepM)
        track.path.push_back(x.xy);
  }
  std::vector<RoutePlace> places;
  for (auto& [floor, track] : floors) {
    const std::vector<RoutePlace> on = places_on(floor, std::move(track), rule);
    places.insert(places.end(), on.begin(), on.end());
  }
  return places;
}

std::string to_string(const RoutePlace& p) {
  char b[64];
  std::snprintf(b, sizeof b, "%d:%.2f,%.2f", p.floor, p.x_m, p.y_m);
  return b;
}

std::string case_label(const RouteCheck& c, int i) {
  const RouteCase& k = c.cases[static_cast<std::size_t>(i)];
  return to_string(c.places[static_cast<std::size_t>(k.from)]) + " -> " +
         to_string(c.places[static_cast<std::size_t>(k.to)]) + ", " + to_string(k.variant);
}

const char* to_string(RouteVariant v) {
  switch (v) {
    case RouteVariant::kDefaults:
      return "defaults";
    case RouteVariant::kNoStairs:
      return "no-stairs";
    case RouteVariant::kCarsAtStart:
      return "cars-at-start";
    case RouteVariant::kCarsAtGoal:
      return "cars-at-goal";
  }
  return "?";
}

RouteCheck check_routes(
    const voxel::NavigationMap& building,
    const std::vector<std::pair<std::string, const voxel::NavigationMap*>>& maps,
    const std::vector<RoutePlace>& places, const RouteCheckOptions& options) {
  options.planner.validate();
  if (!(options.tolerance >= 1)) throw InputError("route tolerance must be at least 1");
  RouteCheck out;
  out.places = places;
  MapPlanner reference(building, out.places, options);
  out.building_places_moved = reference.moved;
  out.building_places_off_map = reference.off_map;
  const int n = static_cast<int>(places.size());
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      if (places[a].floor == places[b].floor) continue;
      for (RouteVariant v : kRouteVariants) {
        const RouteCase c{a, b, v};
        PlannedRoute r = reference.plan(c);
        if (!r.found) {
          ++out.left_out;
          continue;
        }
        out.cases.push_back(c);
        out.building.push_back(std::move(r));
      }
    }
  for (const auto& [name, map] : maps) {
    MapRoutes m;
    m.name = name;
    MapPlanner planner(*map, out.places, options);
    planner.wait_as(building);
    m.places_moved = planner.moved;
    m.places_off_map = planner.off_map;
    for (std::size_t i = 0; i < out.cases.size(); ++i) {
      PlannedRoute r = planner.plan(out.cases[i]);
      const PlannedRoute& ref = out.building[i];
      ++m.means[{ref.means, r.found ? r.means : "none"}];
      if (r.found) {
        ++m.found;
        const double ratio = r.time_s / ref.time_s;
        m.within += ratio <= options.tolerance;
        if (m.worst_case < 0 || ratio > m.worst_ratio)
          m.worst_ratio = ratio, m.worst_case = static_cast<int>(i);
        if (m.best_case < 0 || ratio < m.best_ratio)
          m.best_ratio = ratio, m.best_case = static_cast<int>(i);
      }
      m.routes.push_back(std::move(r));
    }
    out.maps.push_back(std::move(m));
  }
  return out;
}

}  // namespace munes::eval
