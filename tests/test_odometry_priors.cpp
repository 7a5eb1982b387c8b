// What the odometry assumes where the geometry says little: the altitude
// prior (stairs repeat vertically, a closed car does not constrain z) and
// the adaptive threshold's lever arm.
#include <gtest/gtest.h>

#include <cmath>

#include "munes/odometry/adaptive_threshold.hpp"
#include "munes/odometry/preprocessing.hpp"
#include "munes/odometry/registration.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/lidar.hpp"

using namespace munes;
using namespace munes::odometry;

namespace {

/// A closed 1.6 x 1.4 m lift car: from its centre the VLP-16 sees only walls.
struct CarScene {
  sim::RayCaster caster{sim::build_geometry(sim::parse_building_yaml(R"(
name: car
floors: {count: 1, lowest: 0, height: 3.0, slab_thickness: 0.2}
footprint: [0, 0, 1.8, 1.6]
wall_thickness: 0.1
)",
                                                                     "car test"))
                            .solids};
  Eigen::Isometry3d at = Eigen::Translation3d(0.9, 0.8, 1.4) * Eigen::Isometry3d::Identity();
  LocalMap map;
  std::vector<Eigen::Vector3d> source;

  CarScene() {
    sim::Vlp16Config c;
    c.azimuth_step_deg = 0.4;
    c.range_noise_sigma = 0;
    const Scan s = sim::simulate_vlp16_scan(
        caster, c, 0, [&](double) { return at; }, [](double, sim::DynamicBoxes&) {}, 3);
    const std::vector<Eigen::Vector3d> local = positions(crop_scan(s, {}).points);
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
      register_scan(scene.source, scene.map, predicted, 0.5, 0.05, {}, prior);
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
