// What the odometry assumes where the geometry says little: the altitude
// prior (stairs repeat vertically, a closed car does not constrain z) and
// the adaptive threshold's lever arm.
#include <gtest/gtest.h>

#include <algorithm>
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
  // The doors open: held while the scene changes, the map rebuilt once it is still.
  const Eigen::Isometry3d out = Eigen::Translation3d(6, 1.2, 0.75) * Eigen::Isometry3d::Identity();
  step = odometry.process(still_scan(corridor, out, 6.1));
  EXPECT_TRUE(step.enclosed);
  EXPECT_FALSE(step.map_restart);
  EXPECT_EQ(step.pose.position, odometry.trajectory().front().position);
  step = odometry.process(still_scan(corridor, out, 6.2));
  EXPECT_FALSE(step.enclosed);
  EXPECT_TRUE(step.map_restart);
  EXPECT_EQ(odometry.summary().map_restarts, 1u);
  EXPECT_EQ(odometry.summary().enclosed, 62u);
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

namespace {

/// A room (a 3 x 2.4 m landing by default) seen from 0.7 m above its floor:
/// a map of it from one view, turned `tilt` about x around the sensor (as a
/// drifting estimate would have built it), and a second, noisy scan.
struct TiltedMapScene {
  sim::RayCaster caster;
  Eigen::Isometry3d at;
  Eigen::Isometry3d tilted;
  LocalMap map{test::one_view_map_config()};
  std::vector<Eigen::Vector3d> source;

  explicit TiltedMapScene(double tilt, double x = 3.0, double y = 2.4)
      : caster(box_of(x, y)),
        at(Eigen::Translation3d(x / 2 - 0.1, y / 2 - 0.1, 0.7) * Eigen::Isometry3d::Identity()) {
    const Eigen::Isometry3d turn = Eigen::Translation3d(at.translation()) *
                                   Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()) *
                                   Eigen::Translation3d(-at.translation());
    tilted = turn * at;
    std::vector<Eigen::Vector3d> world =
        positions(crop_scan(test::still_scan(caster, at, 0.01, 0.4, 3), {}).points);
    for (Eigen::Vector3d& p : world) p = tilted * p;
    map.update(voxel_downsample(world, 0.05), at.translation());
    source = voxel_downsample(positions(crop_scan(still_scan(caster, at, 0), {}).points), 0.1);
  }

  RegistrationResult register_from(const Eigen::Isometry3d& start, double level_weight,
                                   double plumb_weight) const {
    RegistrationPriors priors;
    priors.upright.level_weight = level_weight;
    priors.upright.plumb_weight = plumb_weight;
    return register_scan(source, map, start, 0.5, 0.05, {}, priors);
  }
};

double tilt_deg(const Eigen::Isometry3d& pose) {
  return std::acos(std::clamp(pose.linear()(2, 2), -1.0, 1.0)) * 180 / M_PI;
}

}  // namespace

TEST(UprightSurfacesPrior, HoldsTheScanToGravityWhereTheMapTilts) {
  const TiltedMapScene landing(2.0 * M_PI / 180);
  const RegistrationResult free = landing.register_from(landing.tilted, 0, 0);
  ASSERT_FALSE(free.failed);
  EXPECT_GT(tilt_deg(free.pose), 1.5);  // the map's tilt
  // The landing's floor is nearer than the lowest ring reaches (2.6 m):
  // its walls alone hold the scan.
  const RegistrationResult plumb = landing.register_from(landing.tilted, 0, 1e4);
  ASSERT_FALSE(plumb.failed);
  EXPECT_LT(tilt_deg(plumb.pose), 0.2);
  EXPECT_NEAR(tilt_deg(landing.register_from(landing.tilted, 1e4, 0).pose), tilt_deg(free.pose),
              1e-9);  // no level surface in view
  // In a 6 x 5 m room the floor is seen, and alone holds the scan too.
  const TiltedMapScene room(2.0 * M_PI / 180, 6.0, 5.0);
  EXPECT_GT(tilt_deg(room.register_from(room.tilted, 0, 0).pose), 1.5);
  EXPECT_LT(tilt_deg(room.register_from(room.tilted, 1e4, 0).pose), 0.2);
}

TEST(UprightSurfacesPrior, LeavesAnUprightMapUpright) {
  // The kernel's weights are not used in the groups: they would pick the
  // points whose noise leans a wall with a tilted map (and held this scan at
  // -1 deg against the 2 deg map). With an upright map, the answer keeps
  // its position and is no more tilted than without the prior.
  const TiltedMapScene landing(0.0);
  const RegistrationResult free = landing.register_from(landing.at, 0, 0);
  const RegistrationResult held = landing.register_from(landing.at, 10, 10);
  ASSERT_FALSE(free.failed);
  ASSERT_FALSE(held.failed);
  EXPECT_LT(tilt_deg(held.pose), std::max(0.15, tilt_deg(free.pose)));
  EXPECT_LT((held.pose.translation() - free.pose.translation()).norm(), 5e-3);
}
