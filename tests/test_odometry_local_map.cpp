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
