// The loop search of the map (mapping::search_loops) on synthetic keyframe
// clouds: rooms of random wall panels over a floor, seen from a sensor
// 0.75 m above it, with the map's estimate given. Which candidate each
// source proposes, and what the verification refuses.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "munes/graph/pose_graph.hpp"
#include "munes/mapping/graph_builder.hpp"
#include "munes/mapping/loop_closure.hpp"
#include "support/random_panels.hpp"

using namespace munes;
using namespace munes::mapping;

namespace {

constexpr double kSensorHeight = 0.75;

// A room's points in its own frame: 10 wall panels 2.5 m high round its
// centre and the floor within 8 m, on a 0.1 m grid.
std::vector<Eigen::Vector3d> room(std::uint64_t seed) {
  std::vector<Eigen::Vector3d> pts;
  for (const Eigen::Vector3f& p : test::random_panels(seed, {10, 3, 5, 1, 2, 2.5, 0}))
    pts.push_back(p.cast<double>());
  for (double x = -8; x <= 8; x += 0.1)
    for (double y = -8; y <= 8; y += 0.1)
      if (x * x + y * y < 64) pts.emplace_back(x, y, 0);
  return pts;
}

Eigen::Isometry3d placed(const Eigen::Vector3d& at) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = at;
  return T;
}

// A run of keyframes: what each saw, where it truly stood, where the map
// puts it, and its floor label.
struct Walk {
  std::vector<KeyframeRecord> keyframes;
  std::vector<Eigen::Isometry3d> estimates;
  LoopFloorLabels labels;
  double t = 0;

  // A keyframe that sees `points` (world frame) from the sensor at `truth`;
  // the map puts it at `estimate`.
  void add(const std::vector<Eigen::Vector3d>& points, const Eigen::Isometry3d& truth,
           const Eigen::Isometry3d& estimate, int label = 1) {
    KeyframeRecord k;
    k.stamp = t, t += 1;
    k.scan = keyframes.size();
    k.height_above_floor = kSensorHeight;
    const Eigen::Isometry3d to_sensor = truth.inverse();
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3f q = (to_sensor * p).cast<float>();
      if (q.head<2>().norm() < 20) k.points.push_back({q.x(), q.y(), q.z(), 0, 0});
    }
    k.odometry = estimate;
    keyframes.push_back(std::move(k));
    estimates.push_back(estimate);
    labels.label.push_back(label);
    labels.in_stairwell.push_back(false);
  }
  // Eight keyframes 0.5 m apart along x through the room centred at
  // `centre` (world), `side` metres off its centre line, the map `drift`
  // off the truth.
  void visit(const std::vector<Eigen::Vector3d>& local, const Eigen::Vector2d& centre,
             double side = 0, const Eigen::Vector2d& drift = Eigen::Vector2d::Zero()) {
    std::vector<Eigen::Vector3d> world;
    for (const Eigen::Vector3d& p : local)
      world.push_back(p + Eigen::Vector3d(centre.x(), centre.y(), 0));
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d at(centre.x() - 2 + 0.5 * k, centre.y() + side, kSensorHeight);
      add(world, placed(at), placed(at + Eigen::Vector3d(drift.x(), drift.y(), 0)));
    }
  }
  // A walk elsewhere on no floor (not searched), `metres` long, one minute.
  void walk(double metres) {
    const Eigen::Vector3d far = estimates.back().translation() + Eigen::Vector3d(0, metres / 2, 0);
    const Eigen::Isometry3d there = placed(far);
    add({}, there, there, loop::kNoFloorLabel);
    t += 60;
    const Eigen::Isometry3d back = estimates[estimates.size() - 2];
    add({}, back, back, loop::kNoFloorLabel);
  }
  LoopSearch search(const LoopClosureConfig& config) const {
    return search_loops(keyframes, {}, labels, estimates, kSensorHeight, 3.5, config);
  }
};

// The accepted loops' queries among keyframes first..last, and their sources.
std::vector<std::string> accepted_sources(const LoopSearch& s, const Walk& run, std::size_t first,
                                          std::size_t last) {
  std::vector<std::string> out;
  for (const io::MapLoop& l : s.candidates)
    if (l.accepted && l.t_query >= run.keyframes[first].stamp &&
        l.t_query <= run.keyframes[last].stamp)
      out.push_back(l.source);
  return out;
}

// The second pass of passed_twice: where its place stands, how far off
// the first pass's line it runs, how far off the truth the map puts it, and
// the walk before it [m].
struct SecondPass {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double side = 0;
  Eigen::Vector2d drift = Eigen::Vector2d::Zero();
  double walk_m = 40;
};

// The place passed at the origin, a walk elsewhere, and the place passed
// again as `second` says; first..last: the second pass's keyframes.
struct TwoPasses {
  Walk run;
  std::size_t first = 0, last = 0;
};
TwoPasses passed_twice(const std::vector<Eigen::Vector3d>& place, const SecondPass& second) {
  TwoPasses p;
  p.run.visit(place, {0, 0});
  p.run.walk(second.walk_m);
  p.first = p.run.keyframes.size();
  p.run.visit(place, second.centre, second.side, second.drift);
  p.last = p.run.keyframes.size() - 1;
  return p;
}

// Every query verified; with or without the position's candidates.
LoopClosureConfig every_query(bool positions) {
  LoopClosureConfig c;
  c.detector.use_positions = positions;
  c.loop_spacing_m = 0;
  return c;
}

}  // namespace

TEST(LoopClosure, APositionCandidateWhereScanContextFindsNone) {
  // The room passed again 1.2 m to the side of the first pass: Scan Context's
  // rings change with the sensor's place, the walls and the position do not.
  const auto [run, first, last] = passed_twice(room(1), {.side = 1.2});
  EXPECT_TRUE(accepted_sources(run.search(every_query(false)), run, first, last).empty());
  const std::vector<std::string> found =
      accepted_sources(run.search(every_query(true)), run, first, last);
  ASSERT_GE(found.size(), 4u);
  for (const std::string& s : found) EXPECT_EQ(s, "position");
}

TEST(LoopClosure, ALookAlikeRoomOnTheSameFloorIsRefused) {
  // Two rooms of one layout 30 m apart on one floor: Scan Context and the
  // walls match them, the odometry cannot have drifted 30 m in 60 m of path.
  const auto [run, first, last] =
      passed_twice(room(2), {.centre = Eigen::Vector2d(30, 0), .walk_m = 30});
  const LoopSearch s = run.search(every_query(true));
  EXPECT_TRUE(s.accepted.empty());
  int refused_by_drift = 0;
  for (const io::MapLoop& l : s.candidates) {
    EXPECT_GE(l.t_query, run.keyframes[first].stamp);
    refused_by_drift += l.reason == "moves the query farther than the odometry can have drifted";
  }
  EXPECT_GT(refused_by_drift, 0) << "Scan Context proposed the look-alike";
}

TEST(LoopClosure, ScanContextClosesWhatTheDriftCarriedPastThePositionsReach) {
  // After a long way round the map puts the second pass 2.5 m off: past the
  // position's floor, within the drift a 1 km path allows.
  const auto [run, first, last] =
      passed_twice(room(3), {.drift = Eigen::Vector2d(2.5, 0), .walk_m = 1000});
  LoopClosureConfig config = every_query(true);
  config.detector.max_position_radius_m = 2.0;  // positions only within their floor
  const LoopSearch s = run.search(config);
  const std::vector<std::string> found = accepted_sources(s, run, first, last);
  ASSERT_FALSE(found.empty());
  for (const std::string& src : found) EXPECT_EQ(src, "scan_context");
  for (const VerifiedLoop& l : s.accepted)  // the registration undid the drift
    EXPECT_NEAR(l.match_to_query.translation().head<2>().norm(), 0.0, 0.2);
}

TEST(LoopClosure, DescriptorsMadeAsAddedGiveTheSameSearch) {
  const Walk run = passed_twice(room(4), {.side = 0.5}).run;
  LoopClosureConfig config;
  KeyframeDescriptors made;
  made.context = config.detector.context, made.walls = config.detector.walls;
  for (std::size_t k = 0; k < run.keyframes.size(); ++k) {
    made.descriptors.push_back(
        describe_keyframe(run.keyframes[k], run.estimates[k], kSensorHeight, config));
    made.ms.push_back(0.01);
  }
  ASSERT_TRUE(made.fit(config, run.keyframes.size()));
  const LoopSearch a = run.search(config);
  const LoopSearch b =
      search_loops(run.keyframes, made, run.labels, run.estimates, kSensorHeight, 3.5, config);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  ASSERT_FALSE(a.accepted.empty());
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].t_query, b.candidates[i].t_query);
    EXPECT_EQ(a.candidates[i].t_match, b.candidates[i].t_match);
    EXPECT_EQ(a.candidates[i].accepted, b.candidates[i].accepted);
  }
  // Descriptors made with other settings are made again.
  LoopClosureConfig other = config;
  other.detector.context.sectors = 30;
  EXPECT_FALSE(made.fit(other, run.keyframes.size()));
}

TEST(LoopClosure, ALoopInACorridorTiesAcrossItNotAlong) {
  // Node 1 held 1 m along x from node 0 (its odometry); a loop registered in
  // a corridor along x says it stands at node 0 shifted 0.2 m in y, with no
  // information along x: the graph moves it across, not along.
  graph::PoseGraph g;
  g.add_node(0, Eigen::Isometry3d::Identity());
  g.add_node(1, placed({1, 0, 0}));
  graph::Matrix6d strong = graph::Matrix6d::Identity() * 1e6;
  graph::Matrix6d along = graph::Matrix6d::Zero();
  along.diagonal() << 1e6, 1e6, 1e6, 1e2, 1e-6, 1e6;  // x held weakly, y free-ish
  g.add_prior(0, Eigen::Isometry3d::Identity(), strong);
  g.add_prior(1, placed({1, 0, 0}), along);
  VerifiedLoop loop;
  loop.match = 0, loop.query = 1;
  loop.match_to_query = placed({0, 0.2, 0});
  loop.translation_information = Eigen::Vector3d(0, 1, 1).asDiagonal();  // a corridor along x
  add_loop_factors(g, {loop}, LoopClosureConfig{});
  g.optimize();
  EXPECT_NEAR(g.pose(1).translation().x(), 1.0, 0.01);  // along: the odometry's
  EXPECT_NEAR(g.pose(1).translation().y(), 0.2, 0.01);  // across: the loop's
}

TEST(LoopClosure, APositionCandidateInACorridorIsVerifiedWhereScanContextSeesARidge) {
  // A corridor 2.4 m wide, 40 m long, its doors 6 m apart: passed twice.
  std::vector<Eigen::Vector3d> corridor;
  for (double x = -20; x <= 20; x += 0.1)
    for (double h = 0; h <= 2.5; h += 0.1)
      for (const double y : {-1.2, 1.2})
        if (std::fmod(std::abs(x) + 100, 6.0) > 1.0) corridor.emplace_back(x, y, h);
  for (double x = -20; x <= 20; x += 0.1)
    for (double y = -1.2; y <= 1.2; y += 0.1) corridor.emplace_back(x, y, 0);
  const auto [run, first, last] = passed_twice(corridor, {.side = 0.3});
  EXPECT_TRUE(accepted_sources(run.search(every_query(false)), run, first, last).empty());
  const LoopSearch s = run.search(every_query(true));
  const std::vector<std::string> found = accepted_sources(s, run, first, last);
  ASSERT_GE(found.size(), 4u);
  for (const VerifiedLoop& l : s.accepted) {
    // Across the corridor the registration measured the 0.3 m; along it, little.
    EXPECT_NEAR(l.match_to_query.translation().y(), 0.3, 0.05);
    EXPECT_LT(l.translation_information(0, 0), l.translation_information(1, 1));
  }
}

TEST(LoopClosure, KeyframesOnAStairwellsLandingAreOnItsFloor) {
  // Floor 1 at z 0, floor 2 at 3.6 m; the barometer's transitions: stairs
  // 10-40 s (1 -> 2), a ride 60-80 s (2 -> 1). The sensor 0.75 m high.
  baro::FloorTrack track;
  track.start_floor = 1;
  baro::Transition up, down;
  up.t_start = 10, up.t_end = 40, up.from_floor = 1, up.to_floor = 2;
  up.kind = transit::TransitionKind::kStairs;
  down.t_start = 60, down.t_end = 80, down.from_floor = 2, down.to_floor = 1;
  down.kind = transit::TransitionKind::kElevator;
  track.transitions = {up, down};
  // (stamp, feet z): on floor 1; the stairwell's landing on floor 1; a step;
  // the landing of floor 2 before the barometer says so; in the car at floor 2.
  const std::vector<std::pair<double, double>> at = {
      {5, 0.0}, {12, 0.01}, {20, 0.17}, {38, 3.62}, {62, 3.6}};
  std::vector<KeyframeRecord> keyframes;
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& [t, z] : at) {
    KeyframeRecord k;
    k.stamp = t;
    keyframes.push_back(k);
    poses.push_back(placed({0, 0, z + 0.75}));
  }
  const std::vector<KeyframePlace> places = place_keyframes(keyframes, track, 1.0);
  const LoopFloorLabels labels =
      loop_floor_labels(keyframes, places, track, poses, {{1, 0.0}, {2, 3.6}}, 0.75, 1.0);
  EXPECT_EQ(labels.label, (std::vector<int>{1, 1, loop::kNoFloorLabel, 2, loop::kNoFloorLabel}));
  // The landings are labelled by the stairwell rule alone.
  EXPECT_EQ(labels.in_stairwell, (std::vector<bool>{false, true, false, true, false}));
}

TEST(LoopClosure, AStairwellsLandingIsClosedByPositionOnly) {
  // A landing passed twice. Every stairwell of a design looks the same
  // there: Scan Context, which finds it as any place, may not; the position may.
  TwoPasses p = passed_twice(room(5), {});
  EXPECT_FALSE(accepted_sources(p.run.search(every_query(false)), p.run, p.first, p.last).empty());
  for (std::size_t k = 0; k < p.run.keyframes.size(); ++k)
    p.run.labels.in_stairwell[k] = p.run.labels.label[k] != loop::kNoFloorLabel;
  const LoopSearch by_appearance = p.run.search(every_query(false));
  EXPECT_TRUE(by_appearance.candidates.empty());
  for (const bool queried : by_appearance.queried) EXPECT_FALSE(queried);
  const std::vector<std::string> found =
      accepted_sources(p.run.search(every_query(true)), p.run, p.first, p.last);
  ASSERT_GE(found.size(), 4u);
  for (const std::string& s : found) EXPECT_EQ(s, "position");
}
