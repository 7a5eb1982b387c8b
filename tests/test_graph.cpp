// The pose graph (munes::graph) on graphs small enough to know the answer.
#include <gtest/gtest.h>

#include <cmath>

#include "munes/graph/pose_graph.hpp"

using namespace munes::graph;

namespace {

Eigen::Isometry3d pose(double x, double y, double z, double yaw, double pitch = 0,
                       double roll = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

Matrix6d information(double rotation, double translation) {
  Matrix6d I = Matrix6d::Zero();
  I.diagonal() << rotation, rotation, rotation, translation, translation, translation;
  return I;
}

double angle_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

}  // namespace

TEST(PoseGraph, RelativeFactorsRecoverTheTruthFromAPerturbedStart) {
  const std::vector<Eigen::Isometry3d> truth{pose(0, 0, 0.75, 0), pose(1, 0.2, 0.8, 0.3, 0.05),
                                             pose(1.8, 1.0, 0.9, 1.2, -0.02, 0.03)};
  PoseGraph g;
  for (std::size_t i = 0; i < truth.size(); ++i)
    g.add_node(i, truth[i] * pose(0.1, -0.05, 0.08, 0.05, 0.02, -0.03));
  g.add_prior(0, truth[0], information(1e6, 1e6));
  for (std::size_t i = 0; i + 1 < truth.size(); ++i)
    g.add_relative(i, i + 1, truth[i].inverse() * truth[i + 1], information(1e4, 1e4));
  g.add_relative(0, 2, truth[0].inverse() * truth[2], information(1e4, 1e4));
  const OptimizeReport r = g.optimize();
  EXPECT_TRUE(r.converged);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_LT((g.pose(i).translation() - truth[i].translation()).norm(), 1e-6) << i;
    EXPECT_LT(angle_between(g.pose(i), truth[i]), 1e-6) << i;
  }
}

// Each altitude factor acts on z alone: with priors that hold the rest, x, y
// and the attitude do not move at all, and z goes where the weights put it.
TEST(PoseGraph, TheAltitudeInformationMovesZAndNothingElse) {
  const Eigen::Isometry3d a = pose(2, 3, 1.0, 0.4, 0.1, -0.05), b = pose(5, -1, 1.2, 2.0, -0.1);
  Matrix6d weak_z = information(1e4, 1e4);
  weak_z(5, 5) = 1.0;  // z: sigma 1 m
  PoseGraph g;
  g.add_node(0, a);
  g.add_node(1, b);
  g.add_prior(0, a, weak_z);
  g.add_prior(1, b, weak_z);
  const std::size_t floor = g.add_floor(0.0);
  g.add_on_floor(0, floor, 0.75, 1.0);
  g.add_on_floor(1, floor, 0.75, 1.0);
  g.add_altitude_difference(0, 1, 0.0, 1.0);
  g.add_altitude(0, 0.9, 1.0);
  g.optimize();
  for (std::size_t i = 0; i < 2; ++i) {
    const Eigen::Isometry3d before = i == 0 ? a : b;
    EXPECT_NEAR(g.pose(i).translation().x(), before.translation().x(), 1e-9);
    EXPECT_NEAR(g.pose(i).translation().y(), before.translation().y(), 1e-9);
    EXPECT_LT(angle_between(g.pose(i), before), 1e-9);
  }
  // Quadratic in (z0, z1, floor): its minimum, solved by hand.
  Eigen::Matrix3d A;
  Eigen::Vector3d rhs;
  A << 1 + 1 + 1 + 1, -1, -1,  //
      -1, 1 + 1 + 1, -1,       //
      -1, -1, 2;
  rhs << 1.0 + 0.75 + 0.9, 1.2 + 0.75, -1.5;
  const Eigen::Vector3d z = A.ldlt().solve(rhs);
  EXPECT_NEAR(g.pose(0).translation().z(), z(0), 1e-6);
  EXPECT_NEAR(g.pose(1).translation().z(), z(1), 1e-6);
  EXPECT_NEAR(g.floor_altitude(floor), z(2), 1e-6);
}

// A ride's height change is one factor, whatever how often the graph is optimised.
TEST(PoseGraph, ARideHeightChangeCountsOnceAcrossOptimisations) {
  PoseGraph g;
  g.add_node(0, pose(0, 0, 0, 0));
  g.add_node(1, pose(0, 0, 0, 0));
  Matrix6d weak_z = information(1e4, 1e4);
  weak_z(5, 5) = 1.0;
  g.add_prior(0, pose(0, 0, 0, 0), weak_z);
  g.add_prior(1, pose(0, 0, 0, 0), weak_z);
  g.add_altitude_difference(0, 1, 3.0, 1.0);
  // Minimum of z0^2 + z1^2 + (z1 - z0 - 3)^2: z1 - z0 = 2.
  for (int round = 0; round < 3; ++round) {
    g.optimize();
    EXPECT_NEAR(g.pose(1).translation().z() - g.pose(0).translation().z(), 2.0, 1e-6) << round;
  }
  EXPECT_EQ(g.counts().altitude_difference, 1u);
}

TEST(PoseGraph, BadFactorsAreRefused) {
  PoseGraph g;
  g.add_node(0, pose(0, 0, 0, 0));
  EXPECT_THROW(g.add_relative(0, 1, pose(1, 0, 0, 0), information(1, 1)), std::out_of_range);
  EXPECT_THROW(g.add_prior(0, pose(0, 0, 0, 0), Matrix6d::Zero()), std::invalid_argument);
  EXPECT_THROW(g.add_altitude(0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(g.add_on_floor(0, 0, 0.75, 0.1), std::out_of_range);
}

TEST(CorrectedPoses, KeyframeCorrectionsAreInterpolatedBetweenAndHeldOutside) {
  const std::vector<double> kf_stamps{0.0, 2.0};
  const std::vector<Eigen::Isometry3d> kf_odometry{pose(0, 0, 0, 0), pose(2, 0, 0, 0)};
  // The optimisation lifted the second keyframe by 0.2 m and turned it by 0.2 rad.
  const std::vector<Eigen::Isometry3d> kf_optimised{pose(0, 0, 0, 0),
                                                    pose(0, 0, 0.2, 0.2) * pose(2, 0, 0, 0)};
  const std::vector<double> scans{-1.0, 1.0, 3.0};
  const std::vector<Eigen::Isometry3d> odometry{pose(-1, 0, 0, 0), pose(1, 0, 0, 0),
                                                pose(3, 0, 0, 0)};
  const auto out = corrected_poses(scans, odometry, kf_stamps, kf_odometry, kf_optimised);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_LT((out[0].translation() - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  const Eigen::Isometry3d mid = pose(0, 0, 0.1, 0.1) * pose(1, 0, 0, 0);
  EXPECT_LT((out[1].translation() - mid.translation()).norm(), 1e-12);
  EXPECT_LT(angle_between(out[1], mid), 1e-12);
  const Eigen::Isometry3d after = pose(0, 0, 0.2, 0.2) * pose(3, 0, 0, 0);
  EXPECT_LT((out[2].translation() - after.translation()).norm(), 1e-12);
}

TEST(PoseGraph, AHeadingFactorTurnsTheYawAndNothingElse) {
  // A node whose odometry prior says yaw 0.40 rad and the walls 0.41 rad:
  // the heading ends between them by their weights, roll, pitch and the
  // position unchanged.
  const Eigen::Isometry3d a = pose(2, 3, 1.0, 0.40, 0.02, -0.01);
  PoseGraph g;
  g.add_node(0, a);
  const double prior_sigma = 0.01, heading_sigma = 0.01;
  g.add_prior(0, a, information(1 / (prior_sigma * prior_sigma), 1e6));
  g.add_heading(0, 0.41 + 2 * M_PI, heading_sigma);  // a whole turn apart is the same heading
  EXPECT_EQ(g.counts().heading, 1u);
  g.optimize();
  const Eigen::Isometry3d b = g.pose(0);
  const Eigen::Vector3d x = b.linear().col(0);
  EXPECT_NEAR(std::atan2(x.y(), x.x()), 0.405, 2e-4);
  EXPECT_LT((b.translation() - a.translation()).norm(), 1e-9);
  // Roll and pitch: the z axis tilts as before.
  EXPECT_LT((b.linear().col(2) - a.linear().col(2)).norm(), 2e-4);
  EXPECT_THROW(g.add_heading(0, std::nan(""), 0.01), std::invalid_argument);
  EXPECT_THROW(g.add_heading(3, 0.0, 0.01), std::out_of_range);
}

namespace {

// A square walk of 40 keyframes 1 m apart (10 a side) back to the start,
// odometry that turns 0.5 deg too far at every step: the chain's end lands
// metres from its start.
struct DriftingSquare {
  std::vector<Eigen::Isometry3d> truth;
  PoseGraph graph;
  DriftingSquare() {
    for (int k = 0; k <= 40; ++k) {
      const int side = std::min(k / 10, 3), step = k - 10 * side;
      const double yaw = side * M_PI / 2;
      const Eigen::Vector2d corner[4] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
      const Eigen::Vector2d p = corner[side] + step * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
      truth.push_back(pose(p.x(), p.y(), 0.75, k == 40 ? 3 * M_PI / 2 : yaw));
    }
    Eigen::Isometry3d estimate = truth[0];
    graph.add_node(0, estimate);
    graph.add_prior(0, truth[0], information(1e8, 1e8));
    const Eigen::Isometry3d bias = pose(0, 0, 0, 0.5 * M_PI / 180);
    for (std::size_t k = 1; k < truth.size(); ++k) {
      const Eigen::Isometry3d step = truth[k - 1].inverse() * truth[k] * bias;
      estimate = estimate * step;
      graph.add_node(k, estimate);
      graph.add_relative(k - 1, k, step, information(1e4, 1e2));
    }
  }
  double end_error() const {
    return (graph.pose(40).translation() - truth[40].translation()).norm();
  }
};

}  // namespace

TEST(PoseGraph, OneLoopClosesAKnownDrift) {
  DriftingSquare s;
  ASSERT_GT(s.end_error(), 1.0);  // the drift the loop must close
  s.graph.add_loop(0, 40, s.truth[0].inverse() * s.truth[40], information(1e4, 1e4));
  s.graph.optimize();
  EXPECT_LT(s.end_error(), 0.05);
  EXPECT_EQ(s.graph.counts().loop, 1u);
}

TEST(PoseGraph, AWrongLoopDoesNotFoldTheMap) {
  DriftingSquare s;
  // The true loop, and a wrong one that says keyframe 20 stands on keyframe 5.
  s.graph.add_loop(0, 40, s.truth[0].inverse() * s.truth[40], information(1e4, 1e4));
  s.graph.add_loop(5, 20, Eigen::Isometry3d::Identity(), information(1e4, 1e4));
  s.graph.optimize();
  EXPECT_LT(s.end_error(), 0.3);
  // Keyframe 20 stays near its place, far from keyframe 5 (~11 m apart).
  EXPECT_LT((s.graph.pose(20).translation() - s.truth[20].translation()).norm(), 1.0);
}
