// S. Umeyama, "Least-squares estimation of transformation parameters between
// two point patterns", IEEE TPAMI 13(4), 1991: Eqs. 40-42.
#include <Eigen/SVD>
#include <stdexcept>

#include "munes/eval/trajectory_metrics.hpp"

namespace munes::eval {

Alignment umeyama_alignment(const std::vector<Eigen::Vector3d>& from,
                            const std::vector<Eigen::Vector3d>& to, bool with_scale) {
  if (from.size() != to.size() || from.empty())
    throw std::invalid_argument("umeyama_alignment needs two equally long, non-empty point sets");
  const double n = static_cast<double>(from.size());
  Eigen::Vector3d mean_from = Eigen::Vector3d::Zero(), mean_to = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    mean_from += from[i];
    mean_to += to[i];
  }
  mean_from /= n;
  mean_to /= n;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // Sigma_xy, Eq. 38
  double variance_from = 0;                              // sigma_x^2, Eq. 36
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector3d a = from[i] - mean_from;
    covariance += (to[i] - mean_to) * a.transpose();
    variance_from += a.squaredNorm();
  }
  covariance /= n;
  variance_from /= n;

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  // S flips the weakest axis when U V^T would be a reflection (Eq. 39).
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2) = -1;
  Alignment out;
  out.rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();  // Eq. 40
  if (with_scale && variance_from > 0)
    out.scale = svd.singularValues().dot(s) / variance_from;         // Eq. 42
  out.translation = mean_to - out.scale * out.rotation * mean_from;  // Eq. 41
  return out;
}

}  // namespace munes::eval
