#include <gtest/gtest.h>

#include <cmath>

#include "munes/core/error.hpp"
#include "munes/eval/trajectory_metrics.hpp"

using namespace munes;
using namespace munes::eval;

namespace {

StampedPose pose(double stamp, const Eigen::Vector3d& position, double yaw = 0) {
  StampedPose p;
  p.stamp = stamp;
  p.position = position;
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

/// A 3D helix, so that no alignment axis is left undetermined.
Trajectory helix(int n) {
  std::vector<StampedPose> poses;
  for (int i = 0; i < n; ++i) {
    const double a = 0.1 * i;
    poses.push_back(pose(0.1 * i, {4 * std::cos(a), 4 * std::sin(a), 0.05 * i}, a + M_PI / 2));
  }
  return Trajectory(poses);
}

/// Straight along x, `spacing` metres a pose, one pose a second.
std::vector<StampedPose> straight_line(int n, double spacing) {
  std::vector<StampedPose> poses;
  for (int i = 0; i < n; ++i) poses.push_back(pose(i, {spacing * i, 0, 0}));
  return poses;
}

std::vector<PosePair> pairs_of(const std::vector<StampedPose>& gt,
                               const std::vector<StampedPose>& est) {
  std::vector<PosePair> pairs;
  for (std::size_t i = 0; i < gt.size(); ++i)
    pairs.push_back({gt[i].stamp, gt[i].isometry(), est[i].isometry()});
  return pairs;
}

Eigen::Isometry3d some_rigid_motion() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(100, -7, 3.5);
  return t;
}

}  // namespace

TEST(Umeyama, RecoversAKnownSimilarityFromCoplanarPoints) {
  const std::vector<Eigen::Vector3d> from = {
      {0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {3, 1, 0}, {-1, 4, 0}};
  const Eigen::Isometry3d motion = some_rigid_motion();
  std::vector<Eigen::Vector3d> to;
  for (const auto& p : from) to.push_back(motion * (2.5 * p));
  const Alignment a = umeyama_alignment(from, to, true);
  EXPECT_NEAR(a.scale, 2.5, 1e-12);
  EXPECT_NEAR((a.rotation - motion.linear()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a.translation - motion.translation()).norm(), 0.0, 1e-11);
  EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-12);  // a rotation, never a reflection
}

TEST(TrajectoryMetrics, RigidlyMovedCopyHasZeroAteAndRpe) {
  const Trajectory gt = helix(200);
  const Eigen::Isometry3d motion = some_rigid_motion();
  std::vector<StampedPose> est;
  for (const StampedPose& p : gt.poses()) {
    const Eigen::Isometry3d moved = motion * p.isometry();
    StampedPose q = p;
    q.position = moved.translation();
    q.orientation = Eigen::Quaterniond(moved.linear());
    est.push_back(q);
  }
  const TrajectoryMetrics m = evaluate_trajectory(gt, Trajectory(est));
  EXPECT_EQ(m.ate.pairs, 200u);
  EXPECT_NEAR(m.ate.rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(m.ate.max_m, 0.0, 1e-9);
  EXPECT_GT(m.rpe.segments, 100u);
  EXPECT_NEAR(m.rpe.translation_percent, 0.0, 1e-9);
  EXPECT_NEAR(m.rpe.rotation_deg_per_m, 0.0, 1e-6);
}

TEST(TrajectoryMetrics, ScaledCircleHasAteOfTheRadiusDifference) {
  // Umeyama's rigid fit of a circle scaled by 1.1 about its centre keeps it
  // centred: every point is off by 0.1 * radius.
  std::vector<StampedPose> gt, est;
  const double radius = 5;
  const Eigen::Isometry3d motion = some_rigid_motion();
  for (int k = 0; k < 40; ++k) {
    const double a = 2 * M_PI * k / 40;
    const Eigen::Vector3d p(radius * std::cos(a), radius * std::sin(a), 0);
    gt.push_back(pose(k, p));
    est.push_back(pose(k, motion * (1.1 * p)));
  }
  const AteResult ate = absolute_trajectory_error(pairs_of(gt, est));
  EXPECT_NEAR(ate.rmse_m, 0.5, 1e-9);
  EXPECT_NEAR(ate.mean_m, 0.5, 1e-9);
  EXPECT_NEAR(ate.median_m, 0.5, 1e-9);
  EXPECT_NEAR(ate.max_m, 0.5, 1e-9);
  const AteResult with_scale = absolute_trajectory_error(pairs_of(gt, est), true);
  EXPECT_NEAR(with_scale.rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(with_scale.alignment.scale, 1 / 1.1, 1e-12);
}

TEST(TrajectoryMetrics, ScaleErrorGivesKittiTranslationPercent) {
  // Poses 0.5 m apart: a 10 m segment ends at the first pose beyond 10 m,
  // 21 poses on (10.5 m). The estimate is 10 % long, so |error| = 1.05 m,
  // which KITTI divides by the nominal 10 m: 10.5 %.
  const auto gt = straight_line(60, 0.5);
  auto est = gt;
  for (auto& p : est) p.position *= 1.1;
  const RpeResult rpe = relative_pose_error(pairs_of(gt, est));
  EXPECT_EQ(rpe.segments, 39u);  // first poses 0..38
  EXPECT_NEAR(rpe.translation_percent, 10.5, 1e-9);
  EXPECT_NEAR(rpe.rotation_deg_per_m, 0.0, 1e-12);
  EXPECT_NEAR(rpe.path_length_m, 29.5, 1e-12);
}

TEST(TrajectoryMetrics, SidewaysDriftAndYawDriftGiveComputableRpe) {
  const auto gt = straight_line(60, 0.5);
  auto drifting = gt;
  for (auto& p : drifting) p.position.y() = 0.02 * p.position.x();  // 2 cm a metre
  EXPECT_NEAR(relative_pose_error(pairs_of(gt, drifting)).translation_percent,
              100 * 0.02 * 10.5 / 10, 1e-9);

  // Heading error growing by 0.01 rad a metre: a segment's rotation error is
  // 0.01 * 10.5 rad, per nominal metre 0.0105 rad = 0.6016 deg.
  auto turning = gt;
  for (auto& p : turning)
    p.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * p.position.x(), Eigen::Vector3d::UnitZ()));
  const RpeResult rpe = relative_pose_error(pairs_of(gt, turning));
  EXPECT_NEAR(rpe.rotation_deg_per_m, 0.0105 * 180 / M_PI, 1e-9);

  RpeOptions two_lengths;
  two_lengths.segment_lengths_m = {5.0, 10.0};
  two_lengths.start_step = 10;
  const RpeResult both = relative_pose_error(pairs_of(gt, turning), two_lengths);
  // 5 m: firsts 0,10,..,40 end 11 poses on (5.5 m); 10 m: firsts 0..30.
  EXPECT_EQ(both.segments, 5u + 4u);
  EXPECT_NEAR(both.rotation_deg_per_m, (5 * 0.011 + 4 * 0.0105) / 9 * 180 / M_PI, 1e-9);
}

TEST(TrajectoryMetrics, PathShorterThanSegmentHasNoSegments) {
  const auto gt = straight_line(10, 0.5);
  const RpeResult rpe = relative_pose_error(pairs_of(gt, gt));
  EXPECT_EQ(rpe.segments, 0u);
  EXPECT_TRUE(std::isnan(rpe.translation_percent));
}

TEST(TrajectoryMetrics, AssociationInterpolatesAndSkipsGapsAndOutsideStamps) {
  // Ground truth at 10 Hz, moving at (1, 2, 0) m/s, with a 1 s hole after 2 s.
  std::vector<StampedPose> gt;
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.1 * i;
    if (t > 2.05 && t < 2.95) continue;
    gt.push_back(pose(t, {t, 2 * t, 0}, 0.1 * t));
  }
  std::vector<StampedPose> est;
  for (int i = -3; i < 53; ++i) est.push_back(pose(0.1 * i + 0.05, Eigen::Vector3d::Zero()));
  const auto pairs = associate(Trajectory(gt), Trajectory(est));
  // Kept: 0.05..1.95 (20), 3.05..4.95 (20). Dropped: before 0, in the hole, after 5.
  ASSERT_EQ(pairs.size(), 40u);
  for (const PosePair& p : pairs) {
    EXPECT_TRUE(p.stamp < 2.0 || p.stamp > 3.0);
    EXPECT_NEAR((p.ground_truth.translation() - Eigen::Vector3d(p.stamp, 2 * p.stamp, 0)).norm(),
                0.0, 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(p.ground_truth.linear()).angle(), 0.1 * p.stamp, 1e-12);
  }
  AssociationOptions lenient;
  lenient.max_gap_s = 2;
  EXPECT_EQ(associate(Trajectory(gt), Trajectory(est), lenient).size(), 50u);
}

TEST(TrajectoryMetrics, NoOverlapOrEmptyInputIsAnInputError) {
  const Trajectory gt(straight_line(10, 1.0));  // stamps 0..9
  std::vector<StampedPose> late = straight_line(10, 1.0);
  for (auto& p : late) p.stamp += 100;
  try {
    evaluate_trajectory(gt, Trajectory(late));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no time overlap"), std::string::npos);
  }
  EXPECT_THROW(evaluate_trajectory(Trajectory(), gt), InputError);
  EXPECT_THROW(evaluate_trajectory(gt, Trajectory()), InputError);
}
