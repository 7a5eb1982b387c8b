// Table 2's precision and recall on a walk with known revisits: out along
// a corridor for 50 s at 1 m/s and back, a keyframe a second.
#include <gtest/gtest.h>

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
  EXPECT_EQ(m.loops_accepted, 1u);
  EXPECT_EQ(m.false_loops_accepted, 0u);
  (*map.folder.loops)[1].accepted = true;  // x = 15 against 40
  m = eval::map_metrics(map, spec, run, "same-floor");
  EXPECT_EQ(m.loops_accepted, 2u);
  EXPECT_EQ(m.false_loops_accepted, 1u);
}

TEST(LoopEvaluation, ATableThePaperDoesNotHaveIsAnInputError) {
  const auto r = test::run_cli("eval paper --table 3");
  EXPECT_EQ(r.code, 2) << r.out;  // an input error
  EXPECT_NE(r.out.find("Tables 1 and 2"), std::string::npos) << r.out;
}
