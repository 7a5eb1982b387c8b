#include "munes/baro/plateau_levels.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace munes::baro {

std::pair<double, double> fit_plateau_levels(const LevelSamples& before, const LevelSamples& after,
                                             double t_mid, const FloorTrackerParams& p) {
  auto sample_weight = [&](const LevelSamples& pts) {
    if (pts.size() < 2) return 1.0;
    const double dt = (pts.back().first - pts.front().first) / (pts.size() - 1);
    return std::min(1.0, dt / p.noise_correlation_s);
  };
  const double cb = sample_weight(before), ca = sample_weight(after);
  const double prior = std::pow(p.level_noise_m / p.drift_prior_mps, 2);
  Eigen::Vector3d x(0, 0, 0);  // level before at t_mid, slope, dz
  std::vector<double> w(before.size() + after.size(), 1.0);
  for (int iter = 0; iter < 4; ++iter) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    std::size_t i = 0;
    auto add = [&](const LevelSamples& pts, double is_after, double c) {
      for (const auto& [t, z] : pts) {
        const Eigen::Vector3d j(1.0, t - t_mid, is_after);
        A += c * w[i] * j * j.transpose();
        rhs += c * w[i] * j * z;
        ++i;
      }
    };
    add(before, 0.0, cb);
    add(after, 1.0, ca);
    A(1, 1) += prior;
    x = A.ldlt().solve(rhs);
    x(1) = std::clamp(x(1), -p.max_drift_mps, p.max_drift_mps);
    i = 0;
    auto reweight = [&](const LevelSamples& pts, double is_after) {
      for (const auto& [t, z] : pts) {
        const double r = std::abs(z - (x(0) + x(1) * (t - t_mid) + is_after * x(2)));
        w[i++] = r <= p.level_huber_m ? 1.0 : p.level_huber_m / r;
      }
    };
    reweight(before, 0.0);
    reweight(after, 1.0);
  }
  return {x(0), x(0) + x(2)};
}

}  // namespace munes::baro
