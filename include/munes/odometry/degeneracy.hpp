#pragma once
// Degeneracy of a registration problem (after Zhang, Kaess and Singh, ICRA
// 2016): eigen-decompose the Gauss-Newton Hessian; a direction whose
// eigenvalue is small is one the geometry does not constrain (along a bare
// corridor, up and down inside a lift car). The update is then solved only
// in the constrained subspace and the prediction is kept in the others.
#include <Eigen/Core>
#include <vector>

namespace munes::odometry {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// A motion increment [translation (m); rotation (rad)], both in the world
/// frame, rotation about the sensor centre.
struct Degeneracy {
  /// Eigenvalues of the Hessian normalised by the sum of weights, with the
  /// rotation scaled by the mean lever arm: each is the mean squared residual
  /// change for one metre along that direction, between 0 and about 1.
  Vector6d eigenvalues = Vector6d::Zero();
  /// Unit directions [t; lever * theta] of the eigenvalues below the threshold.
  std::vector<Vector6d> directions;
  bool degenerate() const { return !directions.empty(); }
  /// True when an unconstrained direction is mostly vertical translation.
  bool vertical() const;
  /// Smallest normalised eigenvalue.
  double weakest() const { return eigenvalues.minCoeff(); }
};

struct DegeneracyAnalysis {
  Degeneracy degeneracy;
  /// Solves the normal equations H x = -g in the constrained subspace only.
  Matrix6d constrained_inverse = Matrix6d::Zero();
};

/// `weight_sum` normalises, `lever_arm` [m] puts rotation and translation in
/// the same unit.
DegeneracyAnalysis analyze_degeneracy(const Matrix6d& hessian, double weight_sum, double lever_arm,
                                      double threshold);

}  // namespace munes::odometry
