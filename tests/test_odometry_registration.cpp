// Registration recovers known transforms between two simulated scans, and a
// bare corridor is flagged degenerate along its axis.
#include <gtest/gtest.h>

#include "munes/odometry/lidar_odometry.hpp"
#include "munes/odometry/registration.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/lidar.hpp"
#include "support/one_view_map.hpp"
#include "support/still_scan.hpp"

using namespace munes;
using namespace munes::odometry;

namespace {

Eigen::Isometry3d pose(double x, double y, double z, double yaw_deg, double pitch_deg = 0,
                       double roll_deg = 0) {
  const double d = M_PI / 180;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_deg * d, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_deg * d, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_deg * d, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

std::vector<Eigen::Vector3d> frame_points(const Scan& scan, double voxel) {
  std::vector<Eigen::Vector3d> p;
  for (const PointXYZIRT& q : scan.points) p.emplace_back(q.x, q.y, q.z);
  return voxel_downsample(p, voxel);
}

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
}

}  // namespace

struct KnownMotion {
  Eigen::Isometry3d delta;
  const char* name;
};

class RegistrationRecovers : public ::testing::TestWithParam<KnownMotion> {};

TEST_P(RegistrationRecovers, KnownTransformBetweenTwoScans) {
  const sim::BuildingSpec spec = sim::building_preset("building1");
  const sim::RayCaster caster(sim::build_geometry(spec).solids);
  // In room R02 of building1 (desks, two doors), sensor 0.75 m above floor 1.
  const Eigen::Isometry3d a = pose(19.0, 3.0, spec.floor_z(1) + 0.75, 20);
  const Eigen::Isometry3d b = a * GetParam().delta;
  LocalMap map(test::one_view_map_config());
  std::vector<Eigen::Vector3d> target = frame_points(test::still_scan(caster, a, 0, 0.2, 7), 0.15);
  map.update(target, Eigen::Vector3d::Zero());  // map in a's frame
  const std::vector<Eigen::Vector3d> source =
      frame_points(test::still_scan(caster, b, 0, 0.4, 7), 0.3);
  const RegistrationResult r = register_scan(source, map, Eigen::Isometry3d::Identity(), 1.0, 0.1);
  ASSERT_FALSE(r.failed);
  EXPECT_FALSE(r.degeneracy.degenerate());
  EXPECT_LT((r.pose.translation() - GetParam().delta.translation()).norm(), 0.01)
      << r.pose.translation().transpose();
  EXPECT_LT(rotation_error_deg(r.pose, GetParam().delta), 0.15);
}

INSTANTIATE_TEST_SUITE_P(Motions, RegistrationRecovers,
                         ::testing::Values(KnownMotion{pose(0.3, 0, 0, 0), "forward"},
                                           KnownMotion{pose(0.2, -0.15, 0.05, 4), "diagonal_turn"},
                                           KnownMotion{pose(0, 0, 0, 0, 3, -2), "pitch_roll"},
                                           KnownMotion{pose(-0.25, 0.1, -0.08, -6, 1.5, 1), "all"}),
                         [](const auto& i) { return std::string(i.param.name); });

// A point that moved less than match_reuse_distance since its last plane
// search keeps its plane: the same pose as searching every point every
// round, from fewer look-ups.
TEST(RegistrationMatchReuse, SamePoseFromFewerSearches) {
  const sim::BuildingSpec spec = sim::building_preset("building1");
  const sim::RayCaster caster(sim::build_geometry(spec).solids);
  const Eigen::Isometry3d a = pose(19.0, 3.0, spec.floor_z(1) + 0.75, 20);
  const Eigen::Isometry3d delta = pose(-0.25, 0.1, -0.08, -6, 1.5, 1);
  LocalMap map(test::one_view_map_config());
  map.update(frame_points(test::still_scan(caster, a, 0, 0.2, 7), 0.15), Eigen::Vector3d::Zero());
  const std::vector<Eigen::Vector3d> source =
      frame_points(test::still_scan(caster, a * delta, 0, 0.4, 7), 0.3);
  RegistrationConfig every_round;
  every_round.match_reuse_distance = 0;
  const RegistrationResult full =
      register_scan(source, map, Eigen::Isometry3d::Identity(), 1.0, 0.1, every_round);
  const RegistrationResult reused =
      register_scan(source, map, Eigen::Isometry3d::Identity(), 1.0, 0.1);
  ASSERT_FALSE(full.failed);
  ASSERT_FALSE(reused.failed);
  EXPECT_EQ(full.plane_searches, static_cast<std::size_t>(full.iterations) * source.size());
  EXPECT_LT(reused.plane_searches, full.plane_searches * 7 / 10)
      << reused.plane_searches << " of " << full.plane_searches;
  EXPECT_LT((reused.pose.translation() - full.pose.translation()).norm(), 0.001);
  EXPECT_LT(rotation_error_deg(reused.pose, full.pose), 0.01);
  EXPECT_LT((reused.pose.translation() - delta.translation()).norm(), 0.01);
}
