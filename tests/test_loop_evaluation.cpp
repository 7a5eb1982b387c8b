// Table 2's precision and recall on a walk with known revisits: out along
// a corridor for 50 s at 1 m/s and back, a keyframe a second.
#include <gtest/gtest.h>

#include "munes/eval/loop_evaluation.hpp"
#include "support/run_cli.hpp"

using namespace munes;

TEST(LoopEvaluation, PrecisionAndRecallCountTrueRevisitsOnly) {
  sim::SimulationResult run;
  mapping::MapResult map;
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

TEST(LoopEvaluation, ATableThePaperDoesNotHaveIsAnInputError) {
  const auto r = test::run_cli("eval paper --table 3");
  EXPECT_EQ(r.code, 2) << r.out;  // an input error
  EXPECT_NE(r.out.find("Tables 1 and 2"), std::string::npos) << r.out;
}
