#pragma once
// Tours through several destinations, the multifloor TSP (MF-TSP).
//
// Leg times depend on where the cars wait, and each car is left where the
// robot got out, so the cost of a leg depends on the legs before it. A tour
// here is a sequence of legs, each the fastest given the car floors at its
// start. The exact solver is a DP over (visited set, last stop, car floors):
// two partial tours with the same visited set and last stop but different car
// floors are different states, which is what keeps it equal to trying every
// order. (A deliberately slower leg that parks a car for later is not searched.)
#include <cstddef>
#include <map>
#include <memory>
#include <vector>

#include "munes/planning/planner.hpp"
#include "munes/planning/ride_overlay.hpp"

namespace munes::planning {

enum class TourOrder { kOptimal, kFixed };

struct TourOptions {
  TourOrder order = TourOrder::kOptimal;
  bool return_to_start = false;
  /// Exact DP up to this many destinations, a heuristic beyond.
  int exact_max_destinations = 10;
  /// Leg searches the heuristic may run while improving an order (each is one Dijkstra).
  std::size_t heuristic_search_budget = 120;
};

struct Tour {
  std::vector<int>
      order;  // indices into the stops, starting with 0 (and ending with 0 if returning)
  std::vector<Leg> legs;
  double total_time_s = 0;
  bool exact = false;  // the order is proven optimal (or was fixed)
};

class TourSolver {
 public:
  /// stops[0] is the start. Throws InputError on a stop off the map.
  TourSolver(Planner& planner, const std::vector<Location>& stops, CarFloors cars);

  /// Total time of visiting stops in this order (order[0] == 0), legs chained
  /// with the car state; infinity when some leg has no route.
  double evaluate(const std::vector<int>& order);
  /// Throws NoRouteError when no order reaches every stop.
  Tour solve(const TourOptions& options);
  /// Leg searches run so far (one stop to all stops, over the ride overlay).
  std::size_t searches() const { return searches_; }

 private:
  struct LegResult {
    double time_s;
    int cars_after;  // id of the car floors after the leg
  };
  int intern(const CarFloors& cars);
  const std::vector<LegResult>& legs_from(int stop, int cars);
  std::vector<int> exact_order(bool return_to_start);
  std::vector<int> heuristic_order(bool return_to_start, std::size_t budget);
  Tour build(const std::vector<int>& order);

  Planner* planner_;
  std::vector<Location> stops_;
  std::vector<int> nodes_;
  std::vector<CarFloors> car_states_;
  std::map<CarFloors, int> car_ids_;
  std::map<std::pair<int, int>, std::vector<LegResult>> cache_;
  std::size_t searches_ = 0;
  std::unique_ptr<RideOverlay> overlay_;  // built at the first leg
};

}  // namespace munes::planning
