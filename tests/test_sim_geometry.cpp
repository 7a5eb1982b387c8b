// Ray casts against walls and slabs at analytic distances, and the layout of
// a simulated VLP-16 scan (rings, azimuth, firing times, motion distortion).
#include <gtest/gtest.h>

#include <cmath>

#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/lidar.hpp"
#include "munes/sim/raycast.hpp"

using namespace munes;
using namespace munes::sim;

namespace {

// One empty storey: footprint 20 x 10, walls 0.2 thick, slab 0.2, height 3.
BuildingSpec box_room() {
  return parse_building_yaml(
      "name: box\nfloors: {count: 1, height: 3.0, slab_thickness: 0.2}\n"
      "footprint: [0, 0, 20, 10]\nwall_thickness: 0.2\n",
      "test");
}

/// Distance from p to the nearest surface of the room (walls at 0.2/19.8 and
/// 0.2/9.8, floor at 0, ceiling at 2.8).
double distance_to_room_surface(const Eigen::Vector3d& p) {
  return std::min({std::abs(p.x() - 0.2), std::abs(p.x() - 19.8), std::abs(p.y() - 0.2),
                   std::abs(p.y() - 9.8), std::abs(p.z()), std::abs(p.z() - 2.8)});
}

}  // namespace

TEST(RayCast, WallsAndSlabsAtAnalyticDistances) {
  const BuildingSpec spec = box_room();
  const BuildingGeometry g = build_geometry(spec);
  RayCaster rc(g.solids);
  RayHit hit;
  const Eigen::Vector3d o{5, 5, 1};
  ASSERT_TRUE(rc.cast(o, {1, 0, 0}, 100, &hit));
  EXPECT_NEAR(hit.distance, 14.8, 1e-5);
  EXPECT_NEAR(std::abs(hit.normal.x()), 1.0, 1e-6);
  ASSERT_TRUE(rc.cast(o, {-1, 0, 0}, 100, &hit));
  EXPECT_NEAR(hit.distance, 4.8, 1e-5);
  ASSERT_TRUE(rc.cast(o, {0, 0, -1}, 100, &hit));
  EXPECT_NEAR(hit.distance, 1.0, 1e-5);
  ASSERT_TRUE(rc.cast(o, {0, 0, 1}, 100, &hit));
  EXPECT_NEAR(hit.distance, 1.8, 1e-5);
  const Eigen::Vector3d diag = Eigen::Vector3d(1, 1, 0).normalized();
  ASSERT_TRUE(rc.cast(o, diag, 100, &hit));
  EXPECT_NEAR(hit.distance, 4.8 * std::sqrt(2.0), 1e-5);  // y wall at 9.8 first
  EXPECT_FALSE(rc.cast(o, {1, 0, 0}, 10.0, &hit));        // beyond max range
}

TEST(RayCast, DynamicBoxesOccludeStaticGeometry) {
  const BuildingGeometry g = build_geometry(box_room());
  RayCaster rc(g.solids);
  DynamicBoxes dyn;
  Box b;
  b.lo = {8, 4, 0};
  b.hi = {9, 6, 2};
  dyn.boxes.push_back(b);
  dyn.finish();
  RayHit hit;
  ASSERT_TRUE(rc.cast({5, 5, 1}, {1, 0, 0}, 100, &hit, &dyn));
  EXPECT_NEAR(hit.distance, 3.0, 1e-9);
}

TEST(RayCast, StairStepsAndSlabHoles) {
  const BuildingSpec spec = building_preset("building1");
  const BuildingGeometry g = build_geometry(spec);
  RayCaster rc(g.solids);
  const StairwellLayout& s = g.stairwells[0];
  RayHit hit;
  // Straight down onto the k-th tread of flight A from 3 m above floor 1.
  for (int k = 1; k < s.risers_per_flight; ++k) {
    const Eigen::Vector2d xy = s.world(s.floor_landing + (k - 0.5) * s.tread, s.flight_width / 2);
    const double top = spec.floor_z(1) + k * s.rise;
    ASSERT_TRUE(rc.cast({xy.x(), xy.y(), spec.floor_z(1) + 3.0}, {0, 0, -1}, 10, &hit));
    EXPECT_NEAR(hit.distance, spec.floor_z(1) + 3.0 - top, 1e-4) << "step " << k;
  }
  // The elevator shaft has no slab at floor 2: looking down the empty shaft
  // (no car in the static scene) reaches floor 1's slab.
  const Eigen::Vector2d c = g.elevators[0].car.center();
  ASSERT_TRUE(rc.cast({c.x(), c.y(), spec.floor_z(2) + 1.0}, {0, 0, -1}, 20, &hit));
  EXPECT_NEAR(hit.distance, spec.floor_height + 1.0, 1e-4);
}

TEST(Vlp16, RingAzimuthAndTimeLayout) {
  const BuildingGeometry g = build_geometry(box_room());
  RayCaster rc(g.solids);
  Vlp16Config cfg;
  cfg.azimuth_step_deg = 1.0;
  cfg.range_noise_sigma = 0.0;
  const Eigen::Isometry3d T = Eigen::Translation3d(6, 4, 1.0) * Eigen::Isometry3d::Identity();
  const Scan scan = simulate_vlp16_scan(
      rc, cfg, 0.0, [&](double) { return T; }, nullptr, 7);
  ASSERT_EQ(scan.points.size(), 360u * 16u);  // closed room: every beam returns
  float last_time = -1;
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const PointXYZIRT& p = scan.points[i];
    ASSERT_LT(p.ring, 16);
    const double el = std::atan2(p.z, std::hypot(p.x, p.y)) * 180 / M_PI;
    EXPECT_NEAR(el, -15.0 + 2.0 * p.ring, 1e-3);
    EXPECT_GE(p.time, last_time);  // firing order
    last_time = p.time;
    EXPECT_LT(p.time, 0.1f);
    // Clockwise from the back: azimuth = pi - 2 pi f t.
    const double az = std::atan2(p.y, p.x);
    const double expect = vlp16_azimuth(cfg, p.time);
    EXPECT_NEAR(std::remainder(az - expect, 2 * M_PI), 0.0, 1e-4);
    // The real firing order: laser i of a sequence fires 2.304 us after i-1.
    const int laser = static_cast<int>(i % 16);
    EXPECT_EQ(p.ring, vlp16_ring(laser));
    EXPECT_NEAR(p.time, vlp16_firing_time(cfg, static_cast<int>(i / 16), laser), 1e-7);
    const Eigen::Vector3d w = T * Eigen::Vector3d(p.x, p.y, p.z);
    EXPECT_LT(distance_to_room_surface(w), 1e-3);
  }
  EXPECT_EQ(vlp16_ring(0), 0);    // -15 deg
  EXPECT_EQ(vlp16_ring(1), 8);    // +1 deg
  EXPECT_EQ(vlp16_ring(15), 15);  // +15 deg
  Vlp16Config full;
  EXPECT_EQ(vlp16_sequences(full) * 16, 28800);
}

TEST(Vlp16, MotionDistortionIsReal) {
  const BuildingGeometry g = build_geometry(box_room());
  RayCaster rc(g.solids);
  Vlp16Config cfg;
  cfg.azimuth_step_deg = 1.0;
  cfg.range_noise_sigma = 0.0;
  // 2 m/s along x and 1 rad/s of yaw during the sweep.
  auto pose = [](double t) {
    return Eigen::Isometry3d(Eigen::Translation3d(6 + 2.0 * t, 4, 1.0) *
                             Eigen::AngleAxisd(1.0 * t, Eigen::Vector3d::UnitZ()));
  };
  const Scan scan = simulate_vlp16_scan(rc, cfg, 0.0, pose, nullptr, 3);
  double worst_true = 0, worst_start = 0;
  for (const PointXYZIRT& p : scan.points) {
    const Eigen::Vector3d local(p.x, p.y, p.z);
    worst_true = std::max(worst_true, distance_to_room_surface(pose(p.time) * local));
    worst_start = std::max(worst_start, distance_to_room_surface(pose(0.0) * local));
  }
  EXPECT_LT(worst_true, 2e-3);   // each point at its own firing pose
  EXPECT_GT(worst_start, 0.15);  // one pose for the whole sweep is wrong
}
