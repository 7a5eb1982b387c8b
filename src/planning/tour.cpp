#include "munes/planning/tour.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "munes/core/error.hpp"

namespace munes::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TourSolver::TourSolver(Planner& planner, const std::vector<Location>& stops, CarFloors cars)
    : planner_(&planner), stops_(stops) {
  if (stops.empty()) throw InputError("a tour needs at least a start");
  if (stops.size() > 64) throw InputError("a tour takes at most 63 destinations");
  nodes_.push_back(planner.node_at(stops[0], "start"));
  for (std::size_t i = 1; i < stops.size(); ++i)
    nodes_.push_back(planner.node_at(stops[i], "stop " + std::to_string(i)));
  intern(cars);
}

int TourSolver::intern(const CarFloors& cars) {
  auto [it, inserted] = car_ids_.try_emplace(cars, static_cast<int>(car_states_.size()));
  if (inserted) car_states_.push_back(cars);
  return it->second;
}

const std::vector<TourSolver::LegResult>& TourSolver::legs_from(int stop, int cars) {
  auto it = cache_.find({stop, cars});
  if (it != cache_.end()) return it->second;
  ++searches_;
  if (!overlay_) overlay_ = std::make_unique<RideOverlay>(planner_->graph(), nodes_);
  std::vector<LegResult> legs;
  for (const auto& leg : overlay_->legs_from(stop, car_states_[cars]))
    legs.push_back({leg.time_s, intern(leg.cars_after)});
  return cache_.emplace(std::pair{stop, cars}, std::move(legs)).first->second;
}

double TourSolver::evaluate(const std::vector<int>& order) {
  double total = 0;
  int cars = 0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    const LegResult leg = legs_from(order[i - 1], cars)[order[i]];
    total += leg.time_s;
    cars = leg.cars_after;
    if (total == kInf) break;
  }
  return total;
}

std::vector<int> TourSolver::exact_order(bool return_to_start) {
  // DP over (visited destinations, last stop, car floors); masks only grow,
  // so visiting masks in increasing numeric order settles each state before use.
  const int k = static_cast<int>(stops_.size()) - 1;
  struct State {
    std::uint32_t mask;
    int last;
    int cars;
    double cost;
    int parent;
  };
  std::vector<State> states{{0, 0, 0, 0.0, -1}};
  std::unordered_map<std::uint64_t, int> index;
  std::vector<std::vector<int>> by_mask(std::size_t{1} << k);
  by_mask[0].push_back(0);
  auto key = [](std::uint32_t mask, int last, int cars) {
    return (std::uint64_t{mask} << 38) | (std::uint64_t(last) << 32) | std::uint32_t(cars);
  };
  for (std::uint32_t mask = 0; mask < (1u << k); ++mask)
    for (int s : by_mask[mask]) {
      const State from = states[s];
      const auto& legs = legs_from(from.last, from.cars);
      for (int j = 1; j <= k; ++j) {
        const std::uint32_t bit = 1u << (j - 1);
        if ((mask & bit) || legs[j].time_s == kInf) continue;
        const double cost = from.cost + legs[j].time_s;
        const std::uint64_t id = key(mask | bit, j, legs[j].cars_after);
        auto [it, inserted] = index.try_emplace(id, static_cast<int>(states.size()));
        if (inserted) {
          states.push_back({mask | bit, j, legs[j].cars_after, cost, s});
          by_mask[mask | bit].push_back(it->second);
        } else if (cost < states[it->second].cost) {
          states[it->second].cost = cost;
          states[it->second].parent = s;
        }
      }
    }
  int best = -1;
  double best_cost = kInf;
  for (int s : by_mask[(1u << k) - 1]) {
    double cost = states[s].cost;
    if (return_to_start) cost += legs_from(states[s].last, states[s].cars)[0].time_s;
    if (cost < best_cost) {
      best_cost = cost;
      best = s;
    }
  }
  if (best < 0) return {};
  std::vector<int> order;
  for (int s = best; s >= 0; s = states[s].parent) order.push_back(states[s].last);
  std::reverse(order.begin(), order.end());
  if (return_to_start) order.push_back(0);
  return order;
}

std::vector<int> TourSolver::heuristic_order(bool return_to_start, std::size_t budget) {
  // Nearest neighbour with the true car state, then relocate and reverse moves
  // evaluated with the chained legs until no move helps or the budget is spent.
  const int k = static_cast<int>(stops_.size()) - 1;
  std::vector<int> order{0};
  std::vector<bool> visited(k + 1, false);
  int cars = 0;
  for (int step = 0; step < k; ++step) {
    const auto& legs = legs_from(order.back(), cars);
    int next = -1;
    for (int j = 1; j <= k; ++j)
      if (!visited[j] && (next < 0 || legs[j].time_s < legs[next].time_s)) next = j;
    if (legs[next].time_s == kInf) return {};
    visited[next] = true;
    cars = legs[next].cars_after;
    order.push_back(next);
  }
  if (return_to_start) order.push_back(0);
  const std::size_t limit = searches_ + budget;
  const int last = k;  // positions 1..k are movable (a returning tour ends at 0)
  double best = evaluate(order);
  for (bool improved = true; improved && searches_ < limit;) {
    improved = false;
    for (int i = 1; i <= last && searches_ < limit; ++i)
      for (int j = 1; j <= last && searches_ < limit; ++j) {
        if (i == j) continue;
        std::vector<int> moved = order;
        const int stop = moved[i];
        moved.erase(moved.begin() + i);
        moved.insert(moved.begin() + j, stop);
        double cost = evaluate(moved);
        if (cost < best - 1e-9) {
          best = cost;
          order = std::move(moved);
          improved = true;
          continue;
        }
        if (j <= i) continue;
        std::vector<int> reversed = order;
        std::reverse(reversed.begin() + i, reversed.begin() + j + 1);
        cost = evaluate(reversed);
        if (cost < best - 1e-9) {
          best = cost;
          order = std::move(reversed);
          improved = true;
        }
      }
  }
  return order;
}

Tour TourSolver::build(const std::vector<int>& order) {
  Tour tour;
  tour.order = order;
  CarFloors cars = car_states_[0];
  for (std::size_t i = 1; i < order.size(); ++i) {
    // The same search as legs_from, so the legs are the ones the solver chose.
    if (!overlay_) overlay_ = std::make_unique<RideOverlay>(planner_->graph(), nodes_);
    const auto path = overlay_->path(order[i - 1], order[i], cars);
    if (!path)
      throw NoRouteError(planner_->no_route_message(nodes_[order[i - 1]], nodes_[order[i]]));
    tour.legs.push_back(make_leg(planner_->graph(), *path, cars, to_string(stops_[order[i - 1]]),
                                 to_string(stops_[order[i]])));
    cars = tour.legs.back().cars_after;
    tour.total_time_s += tour.legs.back().time_s;
  }
  return tour;
}

Tour TourSolver::solve(const TourOptions& options) {
  const int k = static_cast<int>(stops_.size()) - 1;
  std::vector<int> order;
  bool exact = true;
  if (options.order == TourOrder::kFixed || k <= 1) {
    for (int i = 0; i <= k; ++i) order.push_back(i);
    if (options.return_to_start && k > 0) order.push_back(0);
  } else if (k <= options.exact_max_destinations && k <= 20) {
    order = exact_order(options.return_to_start);
  } else {
    order = heuristic_order(options.return_to_start, options.heuristic_search_budget);
    exact = false;
  }
  if (order.empty() || evaluate(order) == kInf) {
    for (int j = 1; j <= k; ++j)
      if (legs_from(0, 0)[j].time_s == kInf)
        throw NoRouteError(planner_->no_route_message(nodes_[0], nodes_[j]));
    throw NoRouteError("no route: no order of the stops can be completed");
  }
  Tour tour = build(order);
  tour.exact = exact;
  return tour;
}

}  // namespace munes::planning
