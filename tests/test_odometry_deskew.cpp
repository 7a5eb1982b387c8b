// Deskewing removes the distortion of a sweep taken while moving fast: every
// deskewed point, seen from the pose at the scan start, lies exactly where a
// ray from that pose hits the building.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "munes/odometry/preprocessing.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/lidar.hpp"

using namespace munes;
using namespace munes::odometry;

namespace {

/// |range along the ray from `origin` through p| - |p|, for each point p.
std::vector<double> range_errors(const sim::RayCaster& caster, const Eigen::Isometry3d& origin,
                                 const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> errors;
  for (const Eigen::Vector3d& p : points) {
    sim::RayHit hit;
    const Eigen::Vector3d dir = origin.linear() * p.normalized();
    if (!caster.cast(origin.translation(), dir, 200, &hit)) continue;
    errors.push_back(std::abs(hit.distance - p.norm()));
  }
  std::sort(errors.begin(), errors.end());
  return errors;
}

}  // namespace

TEST(Deskew, FastMotionDistortionIsRemoved) {
  const sim::BuildingSpec spec = sim::building_preset("building1");
  const sim::RayCaster caster(sim::build_geometry(spec).solids);
  const Eigen::Isometry3d start =
      Eigen::Translation3d(19.0, 8.0, spec.floor_z(1) + 0.75) * Eigen::Isometry3d::Identity();
  // 2 m/s forward, 0.3 m/s up, 1.5 rad/s of yaw: 0.2 m and 8.6 deg in one sweep.
  const double period = 0.1;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.translation() = Eigen::Vector3d(0.2, 0, 0.03);
  motion.linear() = Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sim::Vlp16Config c;
  c.azimuth_step_deg = 0.8;
  c.range_noise_sigma = 0;
  const Scan scan = sim::simulate_vlp16_scan(
      caster, c, 0, [&](double t) { return start * scale_motion(motion, t / period); },
      [](double, sim::DynamicBoxes&) {}, 1);
  ASSERT_GT(scan.points.size(), 1000u);

  const std::vector<double> raw = range_errors(caster, start, positions(scan.points));
  const std::vector<double> fixed =
      range_errors(caster, start, deskew(scan.points, motion, period, 0.0, 16384));
  ASSERT_GT(fixed.size(), 1000u);
  // Without deskewing, the later half of the sweep is off by decimetres.
  EXPECT_GT(raw[raw.size() * 3 / 4], 0.05);
  // Deskewed: exact up to the time table (16384 bins here) and floats.
  EXPECT_LT(fixed[fixed.size() * 99 / 100], 0.002);
}

TEST(Deskew, ReferenceTimeShiftsTheTargetFrame) {
  // Deskewing to the middle of the sweep equals deskewing to the start and
  // then moving into the frame at the middle.
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.translation() = Eigen::Vector3d(0.1, 0.02, 0);
  motion.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<PointXYZIRT> pts;
  for (int i = 0; i <= 100; ++i) {
    PointXYZIRT p;
    p.x = 3 + 0.01f * i;
    p.y = -1;
    p.z = 0.5f;
    p.time = 0.001f * i;
    pts.push_back(p);
  }
  const std::vector<Eigen::Vector3d> at_start = deskew(pts, motion, 0.1, 0.0, 100);
  const std::vector<Eigen::Vector3d> at_mid = deskew(pts, motion, 0.1, 0.05, 100);
  const Eigen::Isometry3d mid_from_start = scale_motion(motion, 0.5).inverse();
  for (std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_LT((mid_from_start * at_start[i] - at_mid[i]).norm(), 1e-9) << i;
}

TEST(Downsample, OnePointPerVoxel) {
  const std::vector<Eigen::Vector3d> pts = {
      {0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, {0.6, 0.1, 0.1}, {-0.1, 0.1, 0.1}, {0.6, 0.4, 0.4}};
  const std::vector<Eigen::Vector3d> out = voxel_downsample(pts, 0.5);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], pts[0]);  // the first of a voxel is kept
  EXPECT_EQ(out[1], pts[2]);
  EXPECT_EQ(out[2], pts[3]);
}

TEST(Downsample, IndicesNameTheKeptPoints) {
  const std::vector<Eigen::Vector3d> pts = {
      {0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, {0.6, 0.1, 0.1}, {-0.1, 0.1, 0.1}, {0.6, 0.4, 0.4}};
  EXPECT_EQ(voxel_downsample_indices(pts, 0.5), (std::vector<std::uint32_t>{0, 2, 3}));
  EXPECT_TRUE(voxel_downsample_indices({}, 0.5).empty());
}

TEST(Deskew, APointAloneComesOutAsInTheWholeSweep) {
  // The odometry deskews a scan's kept points again with a better motion;
  // each must come out bit for bit as deskew() of the whole sweep would
  // give it, although the subset's own last point time is earlier.
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.translation() = Eigen::Vector3d(0.12, -0.03, 0.04);
  motion.linear() =
      Eigen::AngleAxisd(0.08, Eigen::Vector3d(0.1, 0.2, 1).normalized()).toRotationMatrix();
  std::vector<PointXYZIRT> pts;
  for (int i = 0; i <= 300; ++i) {
    PointXYZIRT p;
    p.x = 4 * std::cos(0.02 * i);
    p.y = 4 * std::sin(0.02 * i);
    p.z = 0.3f - 0.001f * i;
    p.time = 0.1f * i / 300;
    pts.push_back(p);
  }
  const double sweep = sweep_duration(pts);
  const std::vector<Eigen::Vector3d> whole = deskew(pts, motion, 0.1, sweep / 2);
  const Deskewer one(motion, 0.1, sweep / 2, sweep);
  for (std::size_t i = 0; i < pts.size(); i += 7) EXPECT_EQ(one(pts[i]), whole[i]) << i;
  // The latest point moves by the most: the motion was really applied.
  EXPECT_GT((whole.back() - positions(pts).back()).norm(), 0.03);
  // No motion period: the points as they are.
  const Deskewer none(motion, 0.0, 0.0, sweep);
  EXPECT_EQ(none(pts[5]), positions(pts)[5]);
}
