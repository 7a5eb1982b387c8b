#include <gtest/gtest.h>

#include "munes/core/trajectory.hpp"

using namespace munes;

TEST(Trajectory, InterpolatesPositionAndRotation) {
  StampedPose a, b;
  a.stamp = 1.0;
  b.stamp = 3.0;
  b.position = {2.0, -4.0, 1.0};
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  Trajectory tr({b, a});  // unsorted on purpose
  const StampedPose m = tr.pose_at(2.0);
  EXPECT_NEAR(m.position.x(), 1.0, 1e-12);
  EXPECT_NEAR(m.position.y(), -2.0, 1e-12);
  EXPECT_NEAR(m.position.z(), 0.5, 1e-12);
  const double yaw = Eigen::AngleAxisd(m.orientation).angle();
  EXPECT_NEAR(yaw, M_PI / 4, 1e-12);
  EXPECT_NEAR(tr.pose_at(0.0).position.norm(), 0.0, 1e-12);  // clamped
  EXPECT_NEAR(tr.pose_at(9.0).position.x(), 2.0, 1e-12);
}
