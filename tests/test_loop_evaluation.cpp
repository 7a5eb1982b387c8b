// Table 2's precision and recall on a walk with known revisits: out along
// a corridor for 50 s at 1 m/s and back, a keyframe a second. The whole
// detector's revisits on a longer walk on two floors.
#include <gtest/gtest.h>

#include <array>

#include "munes/eval/loop_evaluation.hpp"
#include "munes/eval/mapping_evaluation.hpp"
#include "munes/sim/building.hpp"
#include "support/run_cli.hpp"

using namespace munes;

namespace {

struct Walk {
  sim::SimulationResult run;
  mapping::MapResult map;
};

// Three detections: a true one accepted, a false one refused, a true one refused.
Walk walk() {
  Walk w;
  sim::SimulationResult& run = w.run;
  mapping::MapResult& map = w.map;
  for (int t = 0; t <= 100; ++t) {
    StampedPose p;
    p.stamp = t;
    p.position = Eigen::Vector3d(t <= 50 ? t : 100 - t, 0, 0.75);
    run.ground_truth.push_back(p);
    map.folder.keyframes.push_back(p);
    map.folder.trajectory.push_back(p);
    // Keyframes 27-31 were on no floor (as on stairs): neither queries nor matches.
    map.loop_queried.push_back(t < 27 || t > 31);
  }
  io::MapLoop right, wrong, refused;
  right.t_query = 80, right.t_match = 20, right.accepted = true;   // both at x = 20
  wrong.t_query = 85, wrong.t_match = 40, wrong.accepted = false;  // x = 15 against 40
  refused.t_query = 90, refused.t_match = 11;                      // x = 10 against 11: true
  map.folder.loops = std::vector<io::MapLoop>{right, wrong, refused};
  map.summary.loop_query_ms = 0.1;
  return w;
}

}  // namespace

TEST(LoopEvaluation, PrecisionAndRecallCountTrueRevisitsOnly) {
  const auto [run, map] = walk();
  const mapping::LoopClosureConfig config;  // exclusion: 30 s and 10 m
  const eval::LoopDetectionMetrics m = eval::loop_metrics(map, run, config);
  EXPECT_EQ(m.queries, 96u);
  EXPECT_EQ(m.detections, 3u);
  EXPECT_EQ(m.true_detections, 2u);
  EXPECT_EQ(m.accepted, 1u);
  EXPECT_DOUBLE_EQ(m.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.precision_verified, 1.0);
  // The way back from t = 65 on passes within 2 m of a keyframe more than
  // 30 s and 10 m older (t = 65 at x = 35 against t = 33 at x = 33; at
  // t = 64 the nearest such keyframe, t = 34, is exactly 30 s older), but
  // for t = 71 at x = 29, whose keyframes within 2 m were not queried.
  EXPECT_EQ(m.matchable, 35u);
  EXPECT_DOUBLE_EQ(m.recall, 2.0 / 35.0);
  EXPECT_DOUBLE_EQ(m.recall_verified, 1.0 / 35.0);
  EXPECT_DOUBLE_EQ(m.time_ms, 0.1);
  EXPECT_NEAR(m.ate_m, 0.0, 1e-9);
}

TEST(LoopEvaluation, MapMetricsCountTheFalseLoopsAccepted) {
  auto [run, map] = walk();
  const sim::BuildingSpec spec = sim::building_preset("building1");
  eval::MapMetrics m = eval::map_metrics(map, spec, run, "same-floor");
  EXPECT_TRUE(m.loops_closed);
  EXPECT_EQ(m.loops.accepted, 1u);
  EXPECT_EQ(m.loops.false_accepted, 0u);
  (*map.folder.loops)[1].accepted = true;  // x = 15 against 40
  m = eval::map_metrics(map, spec, run, "same-floor");
  EXPECT_EQ(m.loops.accepted, 2u);
  EXPECT_EQ(m.loops.false_accepted, 1u);
  EXPECT_EQ(m.loops.by_source.at("scan_context").false_accepted, 1u);  // the default source
}

namespace {

// The sensor's truth through waypoints {t, x, y, z} (relative time, linear
// between them) at 10 Hz, absolute stamps from an epoch of 1000 s.
sim::SimulationResult through(const std::vector<std::array<double, 4>>& waypoints) {
  sim::SimulationResult run;
  run.epoch = 1000;
  std::size_t k = 0;
  for (long i = 0, n = std::lround(waypoints.back()[0] * 10); i <= n; ++i) {
    const double t = i / 10.0;
    while (k + 2 < waypoints.size() && waypoints[k + 1][0] <= t) ++k;
    const auto &a = waypoints[k], &b = waypoints[k + 1];
    const double u = (t - a[0]) / (b[0] - a[0]);
    StampedPose p;
    p.stamp = run.epoch + t;
    for (int d = 0; d < 3; ++d) p.position[d] = a[d + 1] + u * (b[d + 1] - a[d + 1]);
    run.ground_truth.push_back(p);
  }
  run.motion.duration = waypoints.back()[0];
  return run;
}

sim::MotionSegment segment(const std::string& kind, int floor, double t_start, double t_end) {
  sim::MotionSegment s;
  s.kind = kind, s.floor = floor, s.t_start = t_start, s.t_end = t_end;
  return s;
}

io::MapLoop candidate(double t_query, double t_match, const std::string& source,
                      bool accepted = true) {
  io::MapLoop l;
  l.t_query = 1000 + t_query, l.t_match = 1000 + t_match, l.source = source;
  l.accepted = accepted;
  return l;
}

// Floor 1 (sensor at z = 0.75): 60 s standing at the origin (no revisit:
// never left), east along y = 0 to x = 50 and back at 1 m/s (the way back
// revisits from x = 36, where the way out was 30 s before at x = 34, to the
// origin and on north to (0, 2): 124-162 s), east along y = 10, then south
// across y = 0 at x = 30 at 2 m/s (2 s within 2 m of the corridor: too
// short), back north to (30, -3) and up the stairs, which cross y = 0 at
// x = 30 in their first 0.5 m of rise (4 s within 2 m and 1 m: on stairs,
// no revisit). Floor 2 (z = 4.39), above floor 1's places (no revisit of
// them): north from (30, 10) to (30, 30) and back, revisiting from y = 16
// (outbound at y = 14, 30 s before) to the end, standing at (30, 10).
sim::SimulationResult two_floors() {
  sim::SimulationResult run = through({{0, 0, 0, 0.75},
                                       {60, 0, 0, 0.75},
                                       {110, 50, 0, 0.75},
                                       {160, 0, 0, 0.75},
                                       {170, 0, 10, 0.75},
                                       {200, 30, 10, 0.75},
                                       {210, 30, -10, 0.75},
                                       {217, 30, -3, 0.75},
                                       {223, 30, 3, 1.25},
                                       {240, 30, 10, 4.39},
                                       {260, 30, 30, 4.39},
                                       {280, 30, 10, 4.39},
                                       {290, 30, 10, 4.39}});
  run.motion.segments = {segment("floor", 1, 0, 217), segment("stairs", 0, 217, 240),
                         segment("floor", 2, 240, 290)};
  return run;
}

}  // namespace

TEST(LoopEvaluation, RevisitsAreStretchesBackAtAPlaceOfTheFloorLeftLongEnoughBefore) {
  sim::SimulationResult run = two_floors();
  std::vector<eval::Revisit> r = eval::find_revisits(run);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0].t_start, 1124.0, 0.15);
  EXPECT_NEAR(r[0].t_end, 1162.1, 0.15);
  EXPECT_EQ(r[0].floor, 1);
  EXPECT_NEAR(r[1].t_start, 1274.0, 0.15);
  EXPECT_NEAR(r[1].t_end, 1290.1, 0.15);
  EXPECT_EQ(r[1].floor, 2);

  // The stairs' first 6 s on floor 1 instead: their 4 s across the corridor revisit it.
  run.motion.segments = {segment("floor", 1, 0, 223), segment("stairs", 0, 223, 240),
                         segment("floor", 2, 240, 290)};
  r = eval::find_revisits(run);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[1].t_end - r[1].t_start, 4.0, 0.25);

  // Standing still is no revisit however long.
  EXPECT_TRUE(eval::find_revisits(through({{0, 5, 5, 0.75}, {100, 5, 5, 0.75}})).empty());
}

TEST(LoopEvaluation, TheDetectorClosesARevisitWithATrueLoopAcceptedInIt) {
  const sim::SimulationResult run = two_floors();
  mapping::MapResult map;
  map.folder.loops = std::vector<io::MapLoop>{
      candidate(140, 80, "position"),           // x = 20 both ways: closes the first revisit
      candidate(150, 70, "scan_context"),       // x = 10 both ways: so does Scan Context
      candidate(205, 90, "scan_context"),       // (30, 0) crossed: true, in no revisit
      candidate(285, 200, "scan_context"),      // (30, 10) on floor 2 against floor 1: false
      candidate(284, 241, "position", false)};  // true but refused: the second stays open
  const eval::DetectorMetrics m = eval::detector_metrics(map, run);
  using Counts = std::array<std::size_t, 3>;  // accepted, false, revisits closed
  const auto counts = [](const eval::LoopSourceMetrics& c) {
    return Counts{c.accepted, c.false_accepted, c.revisits_closed};
  };
  EXPECT_EQ(m.revisits, 2u);
  EXPECT_EQ(counts(m), (Counts{4, 1, 1}));
  ASSERT_EQ(m.by_source.size(), 2u);
  EXPECT_EQ(counts(m.by_source.at("position")), (Counts{1, 0, 1}));
  EXPECT_EQ(counts(m.by_source.at("scan_context")), (Counts{3, 1, 1}));

  // Summed over runs; a map without loop closure closes none but has the revisits.
  eval::DetectorMetrics sum = m;
  sum += eval::detector_metrics(mapping::MapResult{}, run);
  EXPECT_EQ(sum.revisits, 4u);
  EXPECT_EQ(sum.revisits_closed, 1u);
  EXPECT_EQ(sum.by_source.at("scan_context").accepted, 3u);
}

TEST(LoopEvaluation, ATableThePaperDoesNotHaveIsAnInputError) {
  const auto r = test::run_cli("eval paper --table 3");
  EXPECT_EQ(r.code, 2) << r.out;  // an input error
  EXPECT_NE(r.out.find("Tables 1 and 2"), std::string::npos) << r.out;
}
