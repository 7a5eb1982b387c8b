// The body's motion on stairs: it pitches with the flight and is level
// again, smoothly, where it stands on a landing.
#include <gtest/gtest.h>

#include <cmath>

#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/scenario.hpp"

using namespace munes;

namespace {

double pitch_deg(const StampedPose& p) {
  const Eigen::Matrix3d r = p.isometry().linear();
  return -std::asin(std::clamp(r(2, 0), -1.0, 1.0)) * 180 / M_PI;
}

}  // namespace

TEST(StairsMotion, BodyIsLevelAtRestAndPitchesSmoothly) {
  const sim::BuildingSpec spec = sim::building_preset("building1");
  const sim::BuildingGeometry geometry = sim::build_geometry(spec);
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const sim::Motion motion = sim::plan_scenario(spec, geometry, "stairs", seed);
    const std::vector<StampedPose>& poses = motion.base.poses();
    ASSERT_GT(poses.size(), 100u);
    double steepest = 0, max_rate = 0, max_at_rest = 0;
    for (std::size_t i = 1; i < poses.size(); ++i) {
      const double dt = poses[i].stamp - poses[i - 1].stamp;
      if (dt <= 0) continue;
      const double a = pitch_deg(poses[i - 1]), b = pitch_deg(poses[i]);
      steepest = std::max(steepest, std::abs(b));
      max_rate = std::max(max_rate, std::abs(b - a) / dt);
      // Standing (the base did not move): on a landing or a floor, level.
      if ((poses[i].position - poses[i - 1].position).norm() < 1e-9)
        max_at_rest = std::max(max_at_rest, std::abs(b));
    }
    EXPECT_GT(steepest, 12.0) << "seed " << seed << ": the body pitches with the flight";
    // Was 17 deg standing on a landing, then snapped upright at ~60 deg/s.
    EXPECT_LT(max_at_rest, 0.5) << "seed " << seed;
    EXPECT_LT(max_rate, 45.0) << "seed " << seed;
  }
}
