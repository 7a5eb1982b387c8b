// A long bare corridor constrains everything but the motion along it: the
// registration must say so and keep the prediction in that direction.
#include <gtest/gtest.h>

#include <cmath>

#include "munes/odometry/lidar_odometry.hpp"
#include "munes/odometry/registration.hpp"
#include "munes/sim/lidar.hpp"
#include "support/box_scene.hpp"
#include "support/one_view_map.hpp"
#include "support/still_scan.hpp"

using namespace munes;
using namespace munes::odometry;

namespace {

/// Sensor-frame points of a still scan at `at`.
std::vector<Eigen::Vector3d> scan_points(const sim::RayCaster& caster, const Eigen::Isometry3d& at,
                                         double max_range = 60) {
  const Scan s = test::still_scan(caster, at, 0, 0.4, 3);
  PreprocessingConfig crop;
  crop.max_range = max_range;
  return positions(crop_scan(s, crop).points);
}

std::vector<Eigen::Vector3d> in_world(const Eigen::Isometry3d& at,
                                      std::vector<Eigen::Vector3d> points) {
  for (Eigen::Vector3d& p : points) p = at * p;
  return points;
}

}  // namespace

TEST(Degeneracy, CorridorIsFlaggedAlongItsAxisAndKeepsThePrediction) {
  // 200 m long, 2.4 m wide, nothing in it: the ends lie beyond the range crop.
  const sim::RayCaster caster = test::box_scene(200, 2.4, 0.2);
  const Eigen::Isometry3d a = Eigen::Translation3d(100, 1.2, 0.75) * Eigen::Isometry3d::Identity();
  // The truth moved 0.3 m along the corridor, 4 cm sideways and 2 cm down.
  const Eigen::Vector3d moved(0.3, 0.04, -0.02);
  const Eigen::Isometry3d b = Eigen::Translation3d(moved) * a;

  LocalMap map(test::one_view_map_config());
  map.update(voxel_downsample(in_world(a, scan_points(caster, a)), 0.15), a.translation());
  const std::vector<Eigen::Vector3d> source = voxel_downsample(scan_points(caster, b), 0.3);
  // The prediction says 0.1 m along the corridor and nothing else.
  const Eigen::Isometry3d predicted = Eigen::Translation3d(0.1, 0, 0) * a;
  // Full range, default threshold: plane fits through one ring's line on
  // the far floor once tilted at random and pretended to constrain the
  // axis (eigenvalue 0.007); such lines now get no plane
  // (LocalMapConfig::min_plane_spread).
  const RegistrationResult r = register_scan(source, map, predicted, 0.5, 0.05);
  ASSERT_FALSE(r.failed);
  EXPECT_LT(r.degeneracy.weakest(), RegistrationConfig{}.degeneracy_threshold);
  ASSERT_TRUE(r.degeneracy.degenerate()) << r.degeneracy.eigenvalues.transpose();
  ASSERT_EQ(r.degeneracy.directions.size(), 1u);
  // The unconstrained direction is translation along x.
  EXPECT_GT(std::abs(r.degeneracy.directions[0](0)), 0.99);
  EXPECT_FALSE(r.degeneracy.vertical());
  // Along the axis the prediction is kept; across it the truth is found.
  const Eigen::Vector3d t = r.pose.translation() - a.translation();
  EXPECT_NEAR(t.x(), 0.1, 5e-3);  // not the true 0.3: nothing shows it
  EXPECT_NEAR(t.y(), moved.y(), 5e-3);
  EXPECT_NEAR(t.z(), moved.z(), 5e-3);
  EXPECT_LT(Eigen::AngleAxisd(r.pose.linear()).angle(), 1e-3);
}

TEST(Degeneracy, EnclosedSpaceWithoutFloorOrCeilingInViewIsVerticallyUnconstrained) {
  // A closed 1.6 x 1.4 m lift car seen from its centre: the VLP-16's +-15 deg
  // beams hit only the four walls, never the car's floor or ceiling.
  const sim::RayCaster caster = test::box_scene(1.8, 1.6, 0.1);
  const Eigen::Isometry3d a = Eigen::Translation3d(0.9, 0.8, 1.4) * Eigen::Isometry3d::Identity();
  LocalMap map(test::one_view_map_config());
  map.update(voxel_downsample(in_world(a, scan_points(caster, a)), 0.05), a.translation());
  const std::vector<Eigen::Vector3d> source = voxel_downsample(scan_points(caster, a), 0.1);
  const RegistrationResult r = register_scan(source, map, a, 0.5, 0.05);
  ASSERT_FALSE(r.failed);
  EXPECT_TRUE(r.degeneracy.vertical());
  EXPECT_NEAR((r.pose.translation() - a.translation()).norm(), 0.0, 2e-3);
}

TEST(Degeneracy, FarEndWallOfALongCorridorConstrainsItsAxis) {
  // campus's corridors: 60 x 4 m. From 35 m along, the near end wall is
  // 25 m ahead, where the VLP-16's rings are 0.9 m apart: each ring's line
  // alone fits no plane; fitted across rings (LocalMapConfig::
  // far_normal_share) the wall shows where along the axis the sensor is.
  const sim::RayCaster caster = test::box_scene(60, 4, 0.2);
  const Eigen::Isometry3d a = Eigen::Translation3d(35, 2, 0.75) * Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d b = Eigen::Translation3d(0.3, 0, 0) * a;
  const Eigen::Isometry3d predicted = Eigen::Translation3d(0.26, 0, 0) * a;
  const std::vector<Eigen::Vector3d> source = voxel_downsample(scan_points(caster, b), 0.3);
  const auto register_with = [&](double far_normal_share) {
    LocalMapConfig config = test::one_view_map_config();
    config.far_normal_share = far_normal_share;
    LocalMap map(config);
    map.update(voxel_downsample(in_world(a, scan_points(caster, a)), 0.15), a.translation());
    return register_scan(source, map, predicted, 0.5, 0.05);
  };
  const RegistrationResult with_far = register_with(LocalMapConfig{}.far_normal_share);
  ASSERT_FALSE(with_far.failed);
  EXPECT_FALSE(with_far.degeneracy.degenerate()) << with_far.degeneracy.eigenvalues.transpose();
  EXPECT_NEAR(with_far.pose.translation().x() - a.translation().x(), 0.3, 0.01);
  // Without them the axis is free and the prediction stays.
  const RegistrationResult without = register_with(0);
  ASSERT_FALSE(without.failed);
  EXPECT_TRUE(without.degeneracy.degenerate());
  EXPECT_NEAR(without.pose.translation().x() - a.translation().x(), 0.26, 0.005);
}
