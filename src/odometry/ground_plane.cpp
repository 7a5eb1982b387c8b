#include "munes/odometry/ground_plane.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace munes::odometry {

namespace {

struct Plane {
  Eigen::Vector3d normal, centroid;
  Eigen::Vector3d eigenvalues;  ///< of the covariance, ascending
};

Plane fit(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) covariance += (p - mean) * (p - mean).transpose();
  covariance /= static_cast<double>(points.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  return {eig.eigenvectors().col(0), mean, eig.eigenvalues()};
}

}  // namespace

std::optional<GroundPlane> fit_ground_plane(const std::vector<Eigen::Vector3d>& points,
                                            const Eigen::Matrix3d& attitude,
                                            const GroundPlaneConfig& config) {
  const Eigen::Vector3d down = -(attitude.transpose() * Eigen::Vector3d::UnitZ());
  std::vector<Eigen::Vector3d> candidates;
  std::vector<double> heights;
  const double min2 = config.min_distance * config.min_distance;
  const double max2 = config.max_distance * config.max_distance;
  for (const Eigen::Vector3d& p : points) {
    const double h = p.dot(down);
    if (h < config.min_height || h > config.max_height) continue;
    const double horizontal2 = p.squaredNorm() - h * h;
    if (horizontal2 < min2 || horizontal2 > max2) continue;
    candidates.push_back(p);
    heights.push_back(h);
  }
  if (candidates.size() < config.min_points) return std::nullopt;
  // The floor is the most common height below (a table top is smaller).
  const int bins =
      static_cast<int>(std::ceil((config.max_height - config.min_height) / config.bin)) + 1;
  std::vector<int> histogram(bins, 0);
  for (double h : heights) ++histogram[static_cast<int>((h - config.min_height) / config.bin)];
  const int mode =
      static_cast<int>(std::max_element(histogram.begin(), histogram.end()) - histogram.begin());
  const double floor_height = config.min_height + (mode + 0.5) * config.bin;
  std::vector<Eigen::Vector3d> selected;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (std::abs(heights[i] - floor_height) <= config.band) selected.push_back(candidates[i]);
  if (selected.size() < config.min_points) return std::nullopt;
  Plane plane = fit(selected);
  // Chosen again from all candidates, first a little wider: a predicted
  // tilt leaves the far floor outside the band, and the plane of what is in
  // it leans towards the prediction (2 deg off gave 0.35 deg with one width).
  for (const double inlier :
       {2 * config.inlier, 1.5 * config.inlier, config.inlier, config.inlier}) {
    selected.clear();
    for (const Eigen::Vector3d& p : candidates)
      if (std::abs(plane.normal.dot(p - plane.centroid)) <= inlier) selected.push_back(p);
    if (selected.size() < config.min_points) return std::nullopt;
    plane = fit(selected);
  }
  Eigen::Vector3d up = plane.normal.dot(down) > 0 ? -plane.normal : plane.normal;
  std::size_t below = 0;
  for (const Eigen::Vector3d& p : candidates) below += up.dot(p - plane.centroid) < -config.below;
  const double rms = std::sqrt(std::max(plane.eigenvalues(0), 0.0));
  const double spread = std::sqrt(std::max(plane.eigenvalues(1), 0.0));
  if (rms > config.max_rms || spread < config.min_spread ||
      below > config.max_below_share * candidates.size() ||
      -up.dot(down) < std::cos(config.max_tilt))
    return std::nullopt;
  GroundPlane out;
  out.normal = up;
  out.height = -up.dot(plane.centroid);
  out.rms = rms;
  out.spread = spread;
  out.points = selected.size();
  return out;
}

std::optional<GroundPlane> find_ground_plane(const std::vector<Eigen::Vector3d>& points,
                                             const GroundPlaneConfig& config, double max_tilt_deg,
                                             double step_deg) {
  std::optional<GroundPlane> best = fit_ground_plane(points, Eigen::Matrix3d::Identity(), config);
  if (best || !(step_deg > 0)) return best;
  const int steps = static_cast<int>(std::floor(max_tilt_deg / step_deg));
  for (int i = -steps; i <= steps; ++i)
    for (int j = -steps; j <= steps; ++j) {
      if (i == 0 && j == 0) continue;
      const Eigen::Matrix3d attitude =
          (Eigen::AngleAxisd(i * step_deg * M_PI / 180, Eigen::Vector3d::UnitX()) *
           Eigen::AngleAxisd(j * step_deg * M_PI / 180, Eigen::Vector3d::UnitY()))
              .toRotationMatrix();
      const std::optional<GroundPlane> g = fit_ground_plane(points, attitude, config);
      if (g && (!best || g->points > best->points)) best = g;
    }
  return best;
}

}  // namespace munes::odometry
