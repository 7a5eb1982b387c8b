#include "munes/sim/scenario.hpp"

#include <algorithm>
#include <random>

#include "munes/core/error.hpp"

namespace munes::sim {

std::vector<std::string> scenario_names() { return {"stairs", "elevator", "same-floor", "tour"}; }

namespace {

class Planner {
 public:
  Planner(const BuildingSpec& spec, const BuildingGeometry& geo, std::uint64_t seed)
      : spec_(spec), geo_(geo), rng_(seed * 2654435761ull + 12345) {}

  /// A random free point in a random space of the floor (reachable from
  /// `from` when given).
  Eigen::Vector2d random_goal(MotionBuilder& mb, int floor, const Eigen::Vector2d* from = nullptr,
                              double min_distance = 4.0, double max_distance = 1e9) {
    std::vector<const SpaceSpec*> spaces;
    for (const SpaceSpec& s : spec_.spaces) {
      const auto fl = spec_.expand(s.floors);
      if (std::find(fl.begin(), fl.end(), floor) != fl.end()) spaces.push_back(&s);
    }
    if (spaces.empty())
      throw InputError("building '" + spec_.name + "' has no spaces on floor " +
                       std::to_string(floor));
    const FloorGrid& grid = mb.grid(floor);
    // Without a point to start from, the goal must still be reachable from
    // the building's circulation (a stair or elevator door on this floor).
    std::optional<Eigen::Vector2d> anchor;
    if (!from) {
      for (const auto& s : geo_.stairwells)
        if (std::count(s.floors.begin(), s.floors.end(), floor)) anchor = s.outside_door(0.9);
      for (const auto& e : geo_.elevators)
        if (!anchor && std::count(e.floors.begin(), e.floors.end(), floor))
          anchor = e.outside_door(1.2);
    }
    for (int attempt = 0; attempt < 400; ++attempt) {
      const SpaceSpec& s =
          *spaces[std::uniform_int_distribution<size_t>(0, spaces.size() - 1)(rng_)];
      const double m = 0.8;
      if (s.rect.width() < 2 * m || s.rect.depth() < 2 * m) continue;
      const Eigen::Vector2d p{
          std::uniform_real_distribution<double>(s.rect.x0 + m, s.rect.x1 - m)(rng_),
          std::uniform_real_distribution<double>(s.rect.y0 + m, s.rect.y1 - m)(rng_)};
      if (!grid.free(p)) continue;
      // Prefer goals within max_distance; relax after many tries.
      const double reach = attempt < 200 ? max_distance : 1e9;
      if (from &&
          ((p - *from).norm() < min_distance || (p - *from).norm() > reach || !grid.plan(*from, p)))
        continue;
      if (anchor && !grid.plan(*anchor, p)) continue;
      return p;
    }
    throw InputError("building '" + spec_.name + "': no reachable free space found on floor " +
                     std::to_string(floor));
  }

  void walk_goals(MotionBuilder& mb, int count, double max_distance = 1e9) {
    for (int k = 0; k < count; ++k) {
      const Eigen::Vector2d here = mb.position();
      const Eigen::Vector2d g = random_goal(mb, mb.floor(), &here, 4.0, max_distance);
      if (!mb.walk_to(g))
        throw InputError("scenario: cannot walk to a goal on floor " + std::to_string(mb.floor()));
      if (uniform() < 0.3) mb.pause(0.5 + 1.5 * uniform());
    }
  }

  /// Moves one floor by the preferred means if possible, else the other.
  void hop(MotionBuilder& mb, int to, bool prefer_stairs) {
    for (int pass = 0; pass < 2; ++pass) {
      const bool stairs = (pass == 0) == prefer_stairs;
      const std::vector<size_t> ok = stairs ? stairwells_linking(geo_, mb.floor(), to)
                                            : elevators_linking(geo_, mb.floor(), to);
      if (ok.empty()) continue;
      const size_t k = ok[pick(ok.size())];
      if (stairs ? mb.take_stairs(k, to) : mb.ride_elevator(k, to)) return;
    }
    throw InputError("building '" + spec_.name + "': no stairs or elevator from floor " +
                     std::to_string(mb.floor()) + " to floor " + std::to_string(to));
  }

  double uniform() { return std::uniform_real_distribution<double>(0, 1)(rng_); }
  size_t pick(size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }
  int between(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng_); }

 private:
  const BuildingSpec& spec_;
  const BuildingGeometry& geo_;
  std::mt19937_64 rng_;
};

/// The floors connected to their neighbour above by stairs or elevator.
std::vector<int> connected_pair_floors(const BuildingGeometry& geo, bool stairs) {
  std::vector<int> lows;
  if (stairs) {
    for (const auto& s : geo.stairwells)
      for (size_t k = 0; k + 1 < s.floors.size(); ++k) lows.push_back(s.floors[k]);
  } else {
    for (const auto& e : geo.elevators)
      for (size_t k = 0; k + 1 < e.floors.size(); ++k)
        if (e.floors[k + 1] == e.floors[k] + 1) lows.push_back(e.floors[k]);
  }
  std::sort(lows.begin(), lows.end());
  lows.erase(std::unique(lows.begin(), lows.end()), lows.end());
  return lows;
}

}  // namespace

Motion plan_scenario(const BuildingSpec& spec, const BuildingGeometry& geo,
                     const std::string& scenario, std::uint64_t seed, double duration,
                     const MotionConfig& config) {
  const auto names = scenario_names();
  if (std::find(names.begin(), names.end(), scenario) == names.end())
    throw InputError("unknown scenario '" + scenario +
                     "' (scenarios: stairs, elevator, same-floor, tour)");
  Planner P(spec, geo, seed);
  int start_floor = spec.lowest_floor;
  std::vector<int> lows;
  if (scenario == "stairs" || scenario == "elevator") {
    lows = connected_pair_floors(geo, scenario == "stairs");
    if (lows.empty())
      throw InputError("building '" + spec.name + "' has no " +
                       (scenario == "stairs" ? "stairs" : "elevator") +
                       " between adjacent floors for scenario '" + scenario + "'");
  }
  int low = lows.empty() ? spec.lowest_floor : lows[P.pick(lows.size())];
  if (scenario == "stairs") start_floor = low + 1;  // one storey down
  if (scenario == "elevator") start_floor = low;    // one storey up
  if (scenario == "same-floor")
    start_floor = spec.lowest_floor + P.between(0, spec.floor_count - 1);
  // Start somewhere free, facing a random way.
  MotionBuilder probe(spec, geo, config, start_floor, spec.footprint.center(), 0);
  const Eigen::Vector2d start = P.random_goal(probe, start_floor);
  MotionBuilder mb(spec, geo, config, start_floor, start, (P.uniform() * 2 - 1) * M_PI);
  mb.pause(2.0);  // stand still first, as a real recording does

  if (scenario == "stairs") {
    P.walk_goals(mb, 1);
    P.hop(mb, low, true);
    P.walk_goals(mb, 1 + P.between(0, 1));
  } else if (scenario == "elevator") {
    P.walk_goals(mb, 1);
    P.hop(mb, low + 1, false);
    P.walk_goals(mb, 1 + P.between(0, 1));
  } else if (scenario == "same-floor") {
    // A loop with revisits: A B C A B, then back to the start.
    const Eigen::Vector2d a = P.random_goal(mb, start_floor, &start);
    const Eigen::Vector2d b = P.random_goal(mb, start_floor, &a);
    const Eigen::Vector2d c = P.random_goal(mb, start_floor, &b);
    for (const Eigen::Vector2d& g : {a, b, c, a, b, start})
      if (!mb.walk_to(g)) throw InputError("scenario same-floor: goal not reachable");
  } else {  // tour: up through every floor and down again, alternating means
    std::vector<int> order;
    for (int f = spec.lowest_floor; f <= spec.highest_floor(); ++f) order.push_back(f);
    for (int f = spec.highest_floor() - 1; f >= spec.lowest_floor; --f) order.push_back(f);
    constexpr double kNear = 15.0;  // keeps the tour a few minutes long
    P.walk_goals(mb, 1, kNear);
    int hop = 0;
    for (size_t k = 1; k < order.size(); ++k) {
      P.hop(mb, order[k], hop++ % 2 == 0);
      const bool top = order[k] == spec.highest_floor();
      if (top) {  // visited once on the way: revisit a place within it
        const Eigen::Vector2d here = mb.position();
        const Eigen::Vector2d g = P.random_goal(mb, mb.floor(), &here, 4.0, kNear);
        mb.walk_to(g);
        mb.walk_to(here);
      } else {
        P.walk_goals(mb, 1, kNear);
      }
    }
  }
  while (duration > 0 && mb.time() < duration - 10.0) P.walk_goals(mb, 1);
  mb.pause(10.0);  // and stand still at the end, as a recording ends
  mb.finish();

  Motion m = to_motion(mb);
  if (duration > 0 && m.duration > duration) {
    std::vector<StampedPose> cut;
    for (const StampedPose& p : m.base.poses())
      if (p.stamp <= duration) cut.push_back(p);
    if (cut.back().stamp < duration) cut.push_back(m.base.pose_at(duration));
    m.base = Trajectory(cut);
    std::vector<MotionSegment> segs;
    for (MotionSegment s : m.segments) {
      if (s.t_start >= duration) break;
      s.t_end = std::min(s.t_end, duration);
      segs.push_back(s);
    }
    m.segments = segs;
    m.duration = duration;
  }
  return m;
}

Motion to_motion(const MotionBuilder& mb) {
  Motion m;
  m.base = mb.base_trajectory();
  m.segments = mb.segments();
  m.elevators = mb.elevators();
  m.door_events = mb.door_events();
  m.duration = mb.time();
  // Drop empty segments (zero length).
  m.segments.erase(
      std::remove_if(m.segments.begin(), m.segments.end(),
                     [](const MotionSegment& s) { return s.t_end - s.t_start < 1e-6; }),
      m.segments.end());
  return m;
}

}  // namespace munes::sim
