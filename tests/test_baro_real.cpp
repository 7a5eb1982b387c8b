// The real NYC phone trials (tests/data/real/baro/nyc-floor-trials):
// leave one trial out, learn the building's floors from the others.
#include <gtest/gtest.h>

#include <filesystem>

#include "munes/eval/baro_real.hpp"

TEST(BaroReal, LeaveOneOutEndFloorIsExactInAtLeast90Percent) {
  const std::string dir = std::string(MUNES_REAL_DATA_DIR) + "/baro/nyc-floor-trials";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << "no real data at " << dir;
  const munes::eval::BaroRealReport r = munes::eval::evaluate_baro_real(dir);
  ASSERT_EQ(r.trials.size(), 34u);
  EXPECT_GE(r.exact_share, 0.9);
  // Counting fixed 3.55 m storeys does much worse: storeys differ by building.
  EXPECT_LT(r.fixed_storey_exact_share, r.exact_share);
  for (const auto& t : r.trials) {
    EXPECT_GE(t.trials_in_table, 3) << t.name;
    EXPECT_GE(t.transitions.size(), 1u) << t.name;  // every trial changes floor
    EXPECT_GE(t.samples.accepted, 70u) << t.name;
  }
}
