#include "munes/odometry/registration.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

namespace munes::odometry {

namespace {

/// Normal equations of one Gauss-Newton step, summed over correspondences.
struct NormalEquations {
  Matrix6d hessian = Matrix6d::Zero();
  Vector6d gradient = Vector6d::Zero();
  double weight_sum = 0;
  double weighted_squares = 0;  ///< sum w r^2
  double lever_squares = 0;     ///< sum w |p - sensor|^2
  std::size_t count = 0;
  std::size_t inliers = 0;  ///< |r| within twice the kernel scale

  NormalEquations& operator+=(const NormalEquations& o) {
    hessian += o.hessian;
    gradient += o.gradient;
    weight_sum += o.weight_sum;
    weighted_squares += o.weighted_squares;
    lever_squares += o.lever_squares;
    count += o.count;
    inliers += o.inliers;
    return *this;
  }
};

/// A source point and the map plane it was matched to.
struct Correspondence {
  Eigen::Vector3d source;
  PlaneMatch plane;
};

std::vector<Correspondence> find_correspondences(const std::vector<Eigen::Vector3d>& source,
                                                 const LocalMap& map, const Eigen::Isometry3d& pose,
                                                 double max_distance) {
  const Eigen::Vector3d sensor = pose.translation();
  std::vector<char> matched(source.size(), 0);
  std::vector<PlaneMatch> planes(source.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, source.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        const Eigen::Vector3d p = pose * source[i];
                        if (!map.match(p, max_distance, sensor, &planes[i])) continue;
                        matched[i] =
                            std::abs(planes[i].normal.dot(p) - planes[i].offset) <= max_distance;
                      }
                    });
  std::vector<Correspondence> out;
  out.reserve(source.size());
  for (std::size_t i = 0; i < source.size(); ++i)
    if (matched[i]) out.push_back({source[i], planes[i]});
  return out;
}

NormalEquations build_normal_equations(const std::vector<Correspondence>& matches,
                                       const Eigen::Isometry3d& pose, double kernel_scale) {
  const Eigen::Vector3d sensor = pose.translation();
  const double k2 = kernel_scale * kernel_scale;
  NormalEquations eq;
  for (const Correspondence& c : matches) {
    const Eigen::Vector3d p = pose * c.source;
    const double r = c.plane.normal.dot(p) - c.plane.offset;
    // d r / d [t; theta] for p' = sensor + dt + (I + [theta]x)(p - sensor).
    const Eigen::Vector3d lever = p - sensor;
    Vector6d J;
    J << c.plane.normal, lever.cross(c.plane.normal);
    // Geman-McClure rho(r) = k^2 r^2 / (2 (k^2 + r^2)): IRLS weight rho'(r) / r, scaled to 1 at 0.
    const double w = k2 * k2 / ((k2 + r * r) * (k2 + r * r));
    eq.hessian.noalias() += w * J * J.transpose();
    eq.gradient.noalias() += w * r * J;
    eq.weight_sum += w;
    eq.weighted_squares += w * r * r;
    eq.lever_squares += w * lever.squaredNorm();
    ++eq.count;
    eq.inliers += r * r <= 4 * k2;
  }
  return eq;
}

Eigen::Isometry3d apply_increment(const Eigen::Isometry3d& pose, const Vector6d& x) {
  Eigen::Isometry3d out = pose;
  const Eigen::Vector3d theta = x.tail<3>();
  const double angle = theta.norm();
  const Eigen::Matrix3d dR = angle > 0 ? Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix()
                                       : Eigen::Matrix3d::Identity();
  out.linear() = dR * pose.linear();
  out.translation() = pose.translation() + x.head<3>();
  // Re-orthonormalise: many small products drift off SO(3).
  out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
  return out;
}

/// Residual: the horizontal components of the floor normal in the world,
/// n = R n_s; a rotation increment theta (world frame) changes it by
/// theta x n = -[n]x theta.
void add_level_prior(const LevelPrior& level, const Eigen::Isometry3d& pose, double weight,
                     NormalEquations& eq) {
  const Eigen::Vector3d n = pose.linear() * level.normal;
  Eigen::Matrix<double, 2, 3> J;
  J << 0, n.z(), -n.y(), -n.z(), 0, n.x();
  const Eigen::Vector2d r(n.x(), n.y());
  eq.hessian.bottomRightCorner<3, 3>().noalias() += weight * J.transpose() * J;
  eq.gradient.tail<3>().noalias() += weight * J.transpose() * r;
}

void add_priors(const RegistrationPriors& priors, const Eigen::Isometry3d& pose, double weight_sum,
                double lever, NormalEquations& eq) {
  const Eigen::Vector3d t = pose.translation();
  const double altitude = priors.altitude.weight * weight_sum;
  eq.hessian(2, 2) += altitude;
  eq.gradient(2) += altitude * (t.z() - priors.altitude.altitude);
  const double position = priors.position.weight * weight_sum;
  eq.hessian.topLeftCorner<3, 3>().diagonal().array() += position;
  eq.gradient.head<3>() += position * (t - priors.position.position);
  if (priors.level.weight > 0)
    add_level_prior(priors.level, pose, priors.level.weight * weight_sum * lever * lever, eq);
}

}  // namespace

RegistrationResult register_scan(const std::vector<Eigen::Vector3d>& source, const LocalMap& map,
                                 const Eigen::Isometry3d& initial,
                                 double max_correspondence_distance, double kernel_scale,
                                 const RegistrationConfig& config,
                                 const RegistrationPriors& priors) {
  RegistrationResult result;
  result.pose = initial;
  result.source_points = source.size();
  if (source.empty() || map.empty()) {
    result.failed = true;
    return result;
  }
  // Outer loop: match at the current pose; inner loop: Gauss-Newton on the
  // fixed matches (nearly linear, so a few steps suffice), which is far
  // cheaper than searching the map again every step.
  for (int outer = 0; outer < config.max_iterations; ++outer) {
    const std::vector<Correspondence> matches =
        find_correspondences(source, map, result.pose, max_correspondence_distance);
    result.correspondences = matches.size();
    if (matches.size() < config.min_correspondences) {
      result.failed = true;
      result.pose = initial;
      return result;
    }
    const Eigen::Isometry3d before = result.pose;
    for (int inner = 0; inner < config.inner_iterations; ++inner) {
      NormalEquations eq = build_normal_equations(matches, result.pose, kernel_scale);
      const double lever = std::sqrt(eq.lever_squares / eq.weight_sum);
      // Degeneracy is the scan's own (what the geometry constrains); the
      // step is solved with the altitude prior added.
      result.degeneracy =
          analyze_degeneracy(eq.hessian, eq.weight_sum, lever, config.degeneracy_threshold)
              .degeneracy;
      result.rms_residual = std::sqrt(eq.weighted_squares / eq.weight_sum);
      result.translation_information = eq.hessian.topLeftCorner<3, 3>() / eq.weight_sum;
      result.inliers = eq.inliers;
      add_priors(priors, result.pose, eq.weight_sum, lever, eq);
      const DegeneracyAnalysis analysis =
          analyze_degeneracy(eq.hessian, eq.weight_sum, lever, config.degeneracy_threshold);
      const Vector6d x = -analysis.constrained_inverse * eq.gradient;
      result.pose = apply_increment(result.pose, x);
      if (x.head<3>().norm() < config.convergence_translation / 10 &&
          x.tail<3>().norm() < config.convergence_rotation / 10)
        break;
    }
    result.iterations = outer + 1;
    const Eigen::Isometry3d change = before.inverse() * result.pose;
    if (change.translation().norm() < config.convergence_translation &&
        Eigen::AngleAxisd(change.linear()).angle() < config.convergence_rotation) {
      result.converged = true;
      break;
    }
  }
  return result;
}

}  // namespace munes::odometry
