#include "munes/odometry/degeneracy.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace munes::odometry {

bool Degeneracy::vertical() const {
  for (const Vector6d& d : directions)
    if (std::abs(d(2)) > 0.7) return true;
  return false;
}

DegeneracyAnalysis analyze_degeneracy(const Matrix6d& hessian, double weight_sum, double lever_arm,
                                      double threshold) {
  DegeneracyAnalysis out;
  if (!(weight_sum > 0) || !(lever_arm > 0)) {
    out.degeneracy.directions.assign(6, Vector6d::Zero());
    for (int i = 0; i < 6; ++i) out.degeneracy.directions[i](i) = 1;
    return out;
  }
  // Scaled unknowns y = S^-1 x with x = S y, S = diag(1, 1, 1, 1/L, 1/L, 1/L).
  Vector6d s;
  s << 1, 1, 1, 1 / lever_arm, 1 / lever_arm, 1 / lever_arm;
  const Matrix6d scaled = s.asDiagonal() * hessian * s.asDiagonal() / weight_sum;
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(scaled);
  out.degeneracy.eigenvalues = eig.eigenvalues();
  Matrix6d inverse = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    const Vector6d v = eig.eigenvectors().col(i);
    const double lambda = eig.eigenvalues()(i);
    if (lambda < threshold)
      out.degeneracy.directions.push_back(v);
    else
      inverse += v * v.transpose() / lambda;
  }
  // x = S y, y = -(scaled)^+ (S g) / W  =>  x = -S (scaled)^+ S g / W.
  out.constrained_inverse = s.asDiagonal() * inverse * s.asDiagonal() / weight_sum;
  return out;
}

}  // namespace munes::odometry
