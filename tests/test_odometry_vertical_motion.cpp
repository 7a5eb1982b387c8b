// The vertical part of the motion prediction: where z is free the
// prediction alone decides it, so what it may carry on is tested exactly.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "munes/odometry/lidar_odometry.hpp"
#include "munes/odometry/vertical_motion.hpp"
#include "support/box_scene.hpp"
#include "support/still_scan.hpp"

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
  // Pitched, the pitch suggesting 1 cm up: the mean rate agrees and is faster.
  const VerticalMotionState pitched{
      .unconstrained = true, .tilt_deg = 9.0, .mean_speed = 0.22, .pitch_rise = 0.01};
  EXPECT_NEAR(predicted_vertical_step(step, kDt, pitched, kConfig), 0.022, 1e-15);
  // The mean rate obeys the same limits (slope 1.2 x 0.01 m here).
  EXPECT_NEAR(predicted_vertical_step({0.01, 0, 0}, kDt, pitched, kConfig), 0.012, 1e-15);
  VerticalMotionConfig no_hold = kConfig;
  no_hold.hold_when_level = false;
  no_hold.use_pitch_rise = false;
  EXPECT_DOUBLE_EQ(predicted_vertical_step(step, kDt, level, no_hold), 0.012);
  EXPECT_NEAR(predicted_vertical_step(step, kDt, level_free, no_hold), 0.022, 1e-15);
}

TEST(VerticalMotion, ThePitchSaysWhichWay) {
  const Eigen::Vector3d step(0.035, 0, 0.012);
  // Leaving a landing nose down with z free: the mean rate (0) says nothing.
  VerticalMotionState leaving{
      .unconstrained = true, .tilt_deg = 5.0, .mean_speed = 0, .pitch_rise = -0.006};
  EXPECT_DOUBLE_EQ(predicted_vertical_step(step, kDt, leaving, kConfig), -0.006);
  leaving.mean_speed = 0.05;  // up, against the pitch
  EXPECT_DOUBLE_EQ(predicted_vertical_step(step, kDt, leaving, kConfig), -0.006);
  leaving.mean_speed = -0.03;  // agrees, slower than the pitch says
  EXPECT_DOUBLE_EQ(predicted_vertical_step(step, kDt, leaving, kConfig), -0.006);
  // Where the scan measures z the velocity stands, unless it goes against the pitch.
  const VerticalMotionState measured{
      .unconstrained = false, .tilt_deg = 10.0, .mean_speed = 0, .pitch_rise = -0.006};
  EXPECT_DOUBLE_EQ(predicted_vertical_step({0.035, 0, -0.02}, kDt, measured, kConfig), -0.02);
  EXPECT_DOUBLE_EQ(predicted_vertical_step({0.035, 0, 0.02}, kDt, measured, kConfig), -0.006);
}

TEST(VerticalMotion, GroundSlopeAndClimbSlope) {
  const double a = 10 * M_PI / 180;
  const Eigen::Vector3d up(-std::sin(a), 0, std::cos(a));  // nose up, facing +x
  EXPECT_NEAR(ground_slope_along(up, {1, 0}), std::tan(a), 1e-15);
  EXPECT_NEAR(ground_slope_along(up, {-1, 0}), -std::tan(a), 1e-15);
  EXPECT_NEAR(ground_slope_along(up, {0, 1}), 0.0, 1e-15);
  ClimbSlope slope(0.6, 1e-3);
  EXPECT_DOUBLE_EQ(slope.value(), 0.6);
  // Steps of 3.5 cm over the ground climbing 2.4 cm each: the stairs' 0.686.
  for (int i = 0; i < 100; ++i) slope.add(0.035, 0.024);
  EXPECT_NEAR(slope.value(), (100 * 0.035 * 0.024 + 0.6e-3) / (100 * 0.035 * 0.035 + 1e-3), 1e-12);
  // Descending steps learn the same slope.
  ClimbSlope down(0.6, 1e-3);
  for (int i = 0; i < 100; ++i) down.add(-0.035, -0.024);
  EXPECT_DOUBLE_EQ(down.value(), slope.value());
}

TEST(VerticalMotion, ThePitchSaysTheStepIsOnAFlightFromAFewDegrees) {
  // 3 deg along the step or more: the whole run, signed as the slope.
  EXPECT_DOUBLE_EQ(pitched_run(std::tan(17 * M_PI / 180), 0.035, 3.0), 0.035);
  EXPECT_DOUBLE_EQ(pitched_run(-std::tan(3 * M_PI / 180), 0.035, 3.0), -0.035);
  // Below, in proportion to the slope: leaving a landing nose down at 1.5 deg.
  EXPECT_NEAR(pitched_run(-std::tan(1.5 * M_PI / 180), 0.02, 3.0),
              -0.02 * std::tan(1.5 * M_PI / 180) / std::tan(3 * M_PI / 180), 1e-15);
  EXPECT_DOUBLE_EQ(pitched_run(0.0, 0.02, 3.0), 0.0);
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

// A sensor on a mast: pitching about its feet moves it, the feet stay.
TEST(VerticalMotion, TheMastStepIsTheSensorsStepLessTheFeets) {
  const double h = 0.75;
  const Eigen::Matrix3d mount =
      about_y(-4) * Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  struct Body {
    Eigen::Vector3d feet;
    Eigen::Matrix3d attitude;
    Eigen::Vector3d sensor(double height) const {
      return feet + attitude * Eigen::Vector3d(0, 0, height);
    }
  };
  // Up a flight: the feet climb 6 cm over 0.1 m while the body pitches on.
  const Body before{{1.0, 2.0, 0.0}, yaw * about_y(-10)},
      after{{1.1, 2.02, 0.06}, yaw * about_y(-15)};
  const Eigen::Vector3d step = after.sensor(h) - before.sensor(h);
  const Eigen::Vector3d mast = mast_step(before.attitude * mount, after.attitude * mount, mount, h);
  EXPECT_LT((step - mast - (after.feet - before.feet)).norm(), 1e-12);
  // Pitching in place from level to 15 deg: the sensor drops 0.75 (1 - cos 15).
  const Eigen::Vector3d in_place = mast_step(mount, about_y(-15) * mount, mount, h);
  EXPECT_NEAR(in_place.z(), -h * (1 - std::cos(15 * M_PI / 180)), 1e-12);
  EXPECT_NEAR(in_place.x(), -h * std::sin(15 * M_PI / 180), 1e-12);
  EXPECT_EQ(mast_step(mount, about_y(-15) * mount, mount, 0.0).norm(), 0.0);
}

// A level robot standing in a 5.5 x 5.5 m room: its walls 2.75 m away, the floor
// seen only towards the corners (beyond 2.8 m for a sensor 0.75 m up), the
// ceiling not at all. z is weakly seen but not degenerate, like a walled
// stair landing; range noise moves the registration's z a little each scan.
TEST(VerticalMotion, ALevelRobotsZIsHeldWhereTheScanBarelySeesIt) {
  const munes::sim::RayCaster caster = munes::test::box_scene(5.5, 5.5, 0.2);
  const Eigen::Isometry3d at =
      Eigen::Translation3d(2.75, 2.75, 0.75) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const auto run = [&](double weak_information) {
    OdometryConfig config;
    config.vertical.weak_information = weak_information;
    LidarOdometry odometry(config);
    std::vector<OdometryStep> steps;
    for (int i = 0; i < 12; ++i)
      steps.push_back(
          odometry.process(munes::test::still_scan(caster, at, 0.02, 0.4, 7 + i, 0.1 * i)));
    return steps;
  };
  const std::vector<OdometryStep> held = run(VerticalMotionConfig{}.weak_information);
  const std::vector<OdometryStep> free = run(0);
  double max_free_dz = 0;
  for (std::size_t i = 1; i < held.size(); ++i) {
    ASSERT_TRUE(held[i].accepted);
    // Weak but there: between the degenerate threshold and the trusted one.
    const double z_information = held[i].translation_information(2, 2);
    EXPECT_GT(z_information, RegistrationConfig{}.degeneracy_threshold);
    EXPECT_LT(z_information, VerticalMotionConfig{}.weak_information);
    EXPECT_NEAR(held[i].registered.translation().z(), held[0].registered.translation().z(), 1e-12);
    max_free_dz = std::max(max_free_dz, std::abs(free[i].registered.translation().z() -
                                                 free[0].registered.translation().z()));
  }
  // Without the hold the same scans move z (the noise is all it sees there).
  EXPECT_GT(max_free_dz, 1e-4);
}
