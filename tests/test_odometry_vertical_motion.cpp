// The vertical part of the motion prediction: where z is free the
// prediction alone decides it, so what it may carry on is tested exactly.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "munes/odometry/vertical_motion.hpp"

using namespace munes::odometry;

namespace {
constexpr double kDt = 0.1;
const VerticalMotionConfig kConfig{};  // level within 1.5 deg, 0.3 m/s, slope 1.2

Eigen::Matrix3d about_y(double deg) {
  return Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
}  // namespace

TEST(VerticalMotion, WhereTheScanConstrainsZTheVelocityIsCarriedWithinItsLimits) {
  const VerticalMotionState constrained{.unconstrained = false, .tilt_deg = 15, .mean_speed = 0};
  EXPECT_DOUBLE_EQ(predicted_vertical_step({0.03, 0, 0.02}, kDt, constrained, kConfig), 0.02);
  // Faster than stairs climb: a step up taken for motion, cut to 0.3 m/s.
  EXPECT_DOUBLE_EQ(predicted_vertical_step({0.03, 0.03, 0.05}, kDt, constrained, kConfig), 0.03);
  EXPECT_DOUBLE_EQ(predicted_vertical_step({0.03, 0.03, -0.05}, kDt, constrained, kConfig), -0.03);
}

TEST(VerticalMotion, NoClimbWithoutMovingOverTheGround) {
  const VerticalMotionState state{.unconstrained = false, .tilt_deg = 10, .mean_speed = 0};
  // Turning in place: the sensor swings 2 mm, the drifted velocity says 1 cm down.
  EXPECT_NEAR(predicted_vertical_step({0.002, 0, -0.01}, kDt, state, kConfig), -0.0024, 1e-15);
  EXPECT_DOUBLE_EQ(predicted_vertical_step({0, 0, 0.01}, kDt, state, kConfig), 0.0);
  VerticalMotionConfig unlimited = kConfig;
  unlimited.max_climb_slope = 0;
  EXPECT_DOUBLE_EQ(predicted_vertical_step({0, 0, 0.01}, kDt, state, unlimited), 0.01);
}

TEST(VerticalMotion, ALevelRobotIsHeldAndAPitchedOneWithFreeZClimbsAtTheMeanRate) {
  const Eigen::Vector3d step(0.035, 0, 0.012);  // the last scan: a slow phase of a step
  const VerticalMotionState level_free{.unconstrained = true, .tilt_deg = 1.0, .mean_speed = 0.22};
  EXPECT_DOUBLE_EQ(predicted_vertical_step(step, kDt, level_free, kConfig), 0.0);
  const VerticalMotionState level{.unconstrained = false, .tilt_deg = 1.0, .mean_speed = 0.22};
  EXPECT_DOUBLE_EQ(predicted_vertical_step(step, kDt, level, kConfig), 0.0);
  const VerticalMotionState pitched{.unconstrained = true, .tilt_deg = 9.0, .mean_speed = 0.22};
  EXPECT_NEAR(predicted_vertical_step(step, kDt, pitched, kConfig), 0.022, 1e-15);
  // The mean rate obeys the same limits (slope 1.2 x 0.01 m here).
  EXPECT_NEAR(predicted_vertical_step({0.01, 0, 0}, kDt, pitched, kConfig), 0.012, 1e-15);
  VerticalMotionConfig no_hold = kConfig;
  no_hold.hold_when_level = false;
  EXPECT_DOUBLE_EQ(predicted_vertical_step(step, kDt, level, no_hold), 0.012);
  EXPECT_NEAR(predicted_vertical_step(step, kDt, level_free, no_hold), 0.022, 1e-15);
}

TEST(VerticalMotion, TiltIsTheRobotsNotTheMounts) {
  const Eigen::Matrix3d mount = about_y(-10);  // a sensor mounted nose up 10 deg
  EXPECT_NEAR(robot_tilt_deg(mount, mount), 0.0, 1e-6);
  EXPECT_NEAR(robot_tilt_deg(about_y(-15) * mount, mount), 15.0, 1e-9);
  EXPECT_NEAR(robot_tilt_deg(about_y(-15), Eigen::Matrix3d::Identity()), 15.0, 1e-9);
  // Yaw does not tilt.
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(robot_tilt_deg(yaw * mount, mount), 0.0, 1e-6);
}
