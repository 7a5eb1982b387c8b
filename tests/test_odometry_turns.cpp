// A turn the constant-rate prediction does not see coming: a walked path's
// rounded corner, where the yaw rate steps from none to 50 deg/s, in a hall
// whose rows of pillars make a wrong yaw fit nearly as well as the right one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "munes/odometry/lidar_odometry.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/lidar.hpp"

using namespace munes;
using namespace munes::odometry;

namespace {

/// Walks along x at `speed`, then round a corner of `radius` (the
/// simulator's rounding, sim/motion.cpp) by `turn`, then straight on.
struct CornerWalk {
  Eigen::Vector2d corner{12.0, 4.0};
  double speed = 0.6, radius = 0.6, turn = -1.0, corner_at = 3.0;

  double arc_time() const { return std::abs(turn) * radius / speed; }
  Eigen::Isometry3d pose(double t) const {
    const double rate = speed / radius, sign = turn < 0 ? -1 : 1;
    Eigen::Vector2d xy = corner + Eigen::Vector2d(speed * (std::min(t, corner_at) - corner_at), 0);
    double yaw = 0;
    if (t > corner_at) {
      const double a = std::min(t - corner_at, arc_time()) * rate;
      xy += radius * Eigen::Vector2d(std::sin(a), sign * (1 - std::cos(a)));
      yaw = sign * a;
    }
    if (t > corner_at + arc_time())
      xy += speed * (t - corner_at - arc_time()) * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    return Eigen::Translation3d(xy.x(), xy.y(), 0.7) *
           Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::Isometry3d::Identity();
  }
};

/// A 30 x 8 m hall with two rows of pillars 2 m apart along x.
sim::RayCaster pillared_hall() {
  std::string yaml =
      "name: hall\nfloors: {count: 1, lowest: 0, height: 3.0, slab_thickness: 0.2}\n"
      "footprint: [0, 0, 30, 8]\nwall_thickness: 0.1\nclutter:\n";
  for (double x = 1.0; x < 29; x += 2.0)
    for (double y : {2.0, 6.0})
      yaml += "  - {rect: [" + std::to_string(x) + ", " + std::to_string(y) + ", " +
              std::to_string(x + 0.3) + ", " + std::to_string(y + 0.3) + "], height: 2.8}\n";
  return sim::RayCaster(sim::build_geometry(sim::parse_building_yaml(yaml, "hall")).solids);
}

double yaw_of(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

/// Yaw error [deg] a second after the corner.
double yaw_error_after_corner(const OdometryConfig& config) {
  static const sim::RayCaster hall = pillared_hall();
  const CornerWalk walk;
  LidarOdometry odometry(config);
  for (int i = 0; 0.1 * i < walk.corner_at + walk.arc_time() + 1.0; ++i) {
    const Scan scan = sim::simulate_vlp16_scan(
        hall, sim::Vlp16Config{}, 0.1 * i, [&](double t) { return walk.pose(t); },
        [](double, sim::DynamicBoxes&) {}, 7 + i);
    EXPECT_TRUE(odometry.process(scan).accepted) << i;
  }
  const Eigen::Matrix3d first = odometry.trajectory().front().isometry().linear();
  const Eigen::Matrix3d last = odometry.trajectory().back().isometry().linear();
  return std::abs(yaw_of(first.transpose() * last) - walk.turn) * 180 / M_PI;
}

}  // namespace

TEST(CornerTurn, IsLostWithoutAYawProbe) {
  OdometryConfig config;
  config.turn_probe_drop = 0;
  config.turn_probe_deviation = 0;
  EXPECT_GT(yaw_error_after_corner(config), 5.0);
}

TEST(CornerTurn, IsFollowedWithTheProbe) { EXPECT_LT(yaw_error_after_corner({}), 0.3); }

TEST(CornerTurn, IsFollowedWhenTheMatchedShareFalls) {
  OdometryConfig config;
  config.turn_probe_deviation = 0;
  EXPECT_LT(yaw_error_after_corner(config), 0.3);
}

// Alone, either test misses some corners (the yaw one, with pillars 2.5 m
// apart: 56 deg lost); together they followed every variant tried.
TEST(CornerTurn, IsFollowedWhenTheYawLeavesThePrediction) {
  OdometryConfig config;
  config.turn_probe_drop = 0;
  EXPECT_LT(yaw_error_after_corner(config), 0.3);
}
