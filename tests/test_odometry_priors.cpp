// What the odometry assumes where the geometry says little: the altitude
// prior (stairs repeat vertically, a closed car does not constrain z) and
// the adaptive threshold's lever arm.
#include <gtest/gtest.h>

#include <cmath>

#include "munes/odometry/adaptive_threshold.hpp"
#include "munes/odometry/lidar_odometry.hpp"
#include "munes/odometry/preprocessing.hpp"
#include "munes/odometry/registration.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/lidar.hpp"
#include "support/box_scene.hpp"
#include "support/one_view_map.hpp"
#include "support/still_scan.hpp"

using namespace munes;
using namespace munes::odometry;

namespace {

/// A closed 1.6 x 1.4 m lift car: from its centre the VLP-16 sees only walls.
sim::RayCaster box_of(double x, double y) { return test::box_scene(x, y, 0.1); }

/// A scan at `stamp` with the default range noise.
Scan still_scan(const sim::RayCaster& caster, const Eigen::Isometry3d& at, double stamp) {
  return test::still_scan(caster, at, sim::Vlp16Config{}.range_noise_sigma, 0.4, 3, stamp);
}

struct CarScene {
  sim::RayCaster caster = box_of(1.8, 1.6);
  Eigen::Isometry3d at = Eigen::Translation3d(0.9, 0.8, 1.4) * Eigen::Isometry3d::Identity();
  LocalMap map{test::one_view_map_config()};
  std::vector<Eigen::Vector3d> source;

  CarScene() {
    const std::vector<Eigen::Vector3d> local =
        positions(crop_scan(test::still_scan(caster, at, 0, 0.4, 3), {}).points);
    std::vector<Eigen::Vector3d> world = local;
    for (Eigen::Vector3d& p : world) p = at * p;
    map.update(voxel_downsample(world, 0.05), at.translation());
    source = voxel_downsample(local, 0.1);
  }
};

}  // namespace

TEST(AltitudePrior, HoldsZWhereTheGeometryDoesNotAndLeavesTheRestToIt) {
  const CarScene scene;
  // Predicted 0.12 m too high and 3 cm off in x.
  const Eigen::Isometry3d predicted = Eigen::Translation3d(0.03, 0, 0.12) * scene.at;
  const RegistrationResult free = register_scan(scene.source, scene.map, predicted, 0.5, 0.05);
  ASSERT_FALSE(free.failed);
  ASSERT_TRUE(free.degeneracy.vertical());
  EXPECT_NEAR(free.pose.translation().z(), predicted.translation().z(), 1e-3);  // kept

  const AltitudePrior prior{scene.at.translation().z(), 0.01};
  const RegistrationResult held =
      register_scan(scene.source, scene.map, predicted, 0.5, 0.05, {}, {.altitude = prior});
  ASSERT_FALSE(held.failed);
  EXPECT_TRUE(held.degeneracy.vertical());  // reported from the scan alone
  EXPECT_NEAR(held.pose.translation().z(), scene.at.translation().z(), 3e-3);  // from 0.12 m
  EXPECT_NEAR(held.pose.translation().x(), scene.at.translation().x(), 2e-3);
}

TEST(AdaptiveThreshold, RotationCountsAsTheChordAtThePointsRange) {
  AdaptiveThresholdConfig config;
  config.min_sigma = 0;
  AdaptiveThreshold threshold(config);
  EXPECT_DOUBLE_EQ(threshold.sigma(), config.initial_sigma);
  const double angle = 2.0 * M_PI / 180;
  Eigen::Isometry3d deviation = Eigen::Isometry3d::Identity();
  deviation.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  deviation.translation() = Eigen::Vector3d(0.03, 0, 0.04);  // 5 cm
  threshold.add_deviation(deviation, 4.0);
  EXPECT_NEAR(threshold.sigma(), 2 * 4.0 * std::sin(angle / 2) + 0.05, 1e-12);
  // RMS over deviations: a second, translation-only one of 0.2 m.
  threshold.add_deviation(Eigen::Isometry3d(Eigen::Translation3d(0.2, 0, 0)), 4.0);
  const double first = 2 * 4.0 * std::sin(angle / 2) + 0.05;
  EXPECT_NEAR(threshold.sigma(), std::sqrt((first * first + 0.04) / 2), 1e-12);
}

TEST(Enclosure, PoseIsHeldInAClosedCarAndTheMapRebuiltWhenItOpensAfterARide) {
  const CarScene car;
  const sim::RayCaster corridor = box_of(12, 2.4);
  LidarOdometry odometry;
  // 6 s in the car (it rides, but the scans cannot tell), then a corridor.
  OdometryStep step;
  for (int i = 0; i <= 60; ++i) {
    step = odometry.process(still_scan(car.caster, car.at, 0.1 * i));
    ASSERT_TRUE(step.accepted);
    EXPECT_TRUE(step.enclosed) << i;
    EXPECT_EQ(step.pose.position, odometry.trajectory().front().position) << i;
  }
  const Eigen::Isometry3d out = Eigen::Translation3d(6, 1.2, 0.75) * Eigen::Isometry3d::Identity();
  step = odometry.process(still_scan(corridor, out, 6.1));
  EXPECT_FALSE(step.enclosed);
  EXPECT_TRUE(step.map_restart);
  EXPECT_EQ(odometry.summary().map_restarts, 1u);
  EXPECT_EQ(odometry.summary().enclosed, 61u);
}

TEST(Enclosure, AShortStayKeepsTheMap) {
  const CarScene car;
  const sim::RayCaster corridor = box_of(12, 2.4);
  const Eigen::Isometry3d out = Eigen::Translation3d(6, 1.2, 0.75) * Eigen::Isometry3d::Identity();
  LidarOdometry odometry;
  odometry.process(still_scan(corridor, out, 0));
  for (int i = 1; i <= 10; ++i)
    EXPECT_TRUE(odometry.process(still_scan(car.caster, car.at, 0.1 * i)).enclosed);
  const OdometryStep step = odometry.process(still_scan(corridor, out, 1.1));
  EXPECT_FALSE(step.enclosed);
  EXPECT_FALSE(step.map_restart);
}
