// The local map's plane look-up is the nearest map point with a plane
// facing the viewpoint: checked against a search over every point.
#include <gtest/gtest.h>

#include <random>

#include "munes/odometry/local_map.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/lidar.hpp"
#include "support/still_scan.hpp"

using namespace munes;
using namespace munes::odometry;

namespace {

/// The nearest point with a plane within `radius` (capped at max_match_distance,
/// as the map promises) whose plane faces the viewpoint, by trying them all.
const MapPoint* brute_force_match(const std::vector<MapPoint>& points, const Eigen::Vector3d& q,
                                  double radius, const Eigen::Vector3d& viewpoint) {
  const MapPoint* best = nullptr;
  double best2 = radius * radius;
  for (const MapPoint& p : points) {
    const double d2 = (p.position - q).squaredNorm();
    if (p.has_plane && d2 < best2 && p.normal.dot(viewpoint - q) > 0) {
      best2 = d2;
      best = &p;
    }
  }
  return best;
}

}  // namespace

TEST(LocalMap, MatchIsTheNearestFacingPlanePoint) {
  const sim::BuildingSpec spec = sim::building_preset("building1");
  const sim::RayCaster caster(sim::build_geometry(spec).solids);
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(19.0, 3.0, spec.floor_z(1) + 0.75);  // room R02
  const Scan scan = test::still_scan(caster, at, 0.03, 0.2, 3);
  std::vector<Eigen::Vector3d> world;
  for (const PointXYZIRT& p : scan.points) world.push_back(at * Eigen::Vector3d(p.x, p.y, p.z));

  LocalMap map;
  map.update(world, at.translation());
  // A second view moves the points it is averaged into and refits planes.
  world.clear();
  for (const PointXYZIRT& p : test::still_scan(caster, at, 0.03, 0.2, 4).points)
    world.push_back(at * Eigen::Vector3d(p.x, p.y, p.z));
  map.update(world, at.translation());
  const std::vector<MapPoint> points = map.points();
  ASSERT_EQ(points.size(), map.size());
  ASSERT_GT(
      std::count_if(points.begin(), points.end(), [](const MapPoint& p) { return p.has_plane; }),
      1000);

  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  std::uniform_real_distribution<double> offset(-0.4, 0.4);
  int found = 0, compared = 0;
  for (const double radius : {0.05, 0.15, 0.3, 1.0}) {
    const double capped = std::min(radius, map.config().max_match_distance);
    for (int i = 0; i < 3000; ++i) {
      const Eigen::Vector3d q =
          points[pick(rng)].position + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
      PlaneMatch m;
      const bool hit = map.match(q, radius, at.translation(), &m);
      const MapPoint* expected = brute_force_match(points, q, capped, at.translation());
      ++compared;
      ASSERT_EQ(hit, expected != nullptr) << "query " << q.transpose() << " radius " << radius;
      if (!hit) continue;
      ++found;
      EXPECT_EQ(m.normal, expected->normal) << "query " << q.transpose() << " radius " << radius;
      EXPECT_EQ(m.offset, expected->offset);
    }
  }
  // Both outcomes are exercised.
  EXPECT_GT(found, compared / 4);
  EXPECT_LT(found, compared);
}

namespace {

/// Mean distance from the true wall of the planes the map fitted on room
/// R02's south wall (a 0.12 m wall on the room's edge y = 0.2: inner face
/// y = 0.26 m, 2.7 m from the sensor), after
/// `scans` still scans with 3 cm range noise.
double wall_plane_error(int max_observations, int scans) {
  const sim::BuildingSpec spec = sim::building_preset("building1");
  const sim::RayCaster caster(sim::build_geometry(spec).solids);
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(19.0, 3.0, spec.floor_z(1) + 0.75);  // room R02
  constexpr double kWallY = 0.26;
  LocalMapConfig config;
  config.max_observations = max_observations;
  LocalMap map(config);
  for (int i = 0; i < scans; ++i) {
    const Scan scan = test::still_scan(caster, at, 0.03, 0.4, 100 + i);
    std::vector<Eigen::Vector3d> world;
    for (const PointXYZIRT& p : scan.points) world.push_back(at * Eigen::Vector3d(p.x, p.y, p.z));
    map.update(world, at.translation());
  }
  double sum = 0;
  int n = 0;
  for (const MapPoint& p : map.points())
    if (p.has_plane && p.normal.y() > 0.99 && std::abs(p.position.y() - kWallY) < 0.2) {
      // The plane's y where it passes the point.
      const double y =
          (p.offset - p.normal.x() * p.position.x() - p.normal.z() * p.position.z()) / p.normal.y();
      sum += std::abs(y - kWallY);
      ++n;
    }
  EXPECT_GT(n, 100);
  return n ? sum / n : 1e9;
}

}  // namespace

TEST(LocalMap, AveragingRepeatedViewsDenoisesThePlanes) {
  // Kept first-come, each map point carries one scan's noise.
  const double first_come = wall_plane_error(0, 8);
  const double averaged = wall_plane_error(64, 8);
  EXPECT_GT(first_come, 0.005);         // 3 cm noise over a few dozen points: 9 mm
  EXPECT_LT(averaged, first_come / 3);  // 1.6 mm
}
