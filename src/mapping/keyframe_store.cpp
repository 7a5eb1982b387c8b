#include "munes/mapping/keyframe_store.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "munes/core/statistics.hpp"
#include "munes/core/voxel_key.hpp"

namespace munes::mapping {

std::vector<LocalPoint> downsample(const Scan& scan, double voxel_m) {
  std::vector<LocalPoint> out;
  std::unordered_set<std::uint64_t> taken;
  taken.reserve(scan.points.size());
  for (const PointXYZIRT& p : scan.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (taken.insert(voxel_key(p.x, p.y, p.z, voxel_m)).second)
      out.push_back({p.x, p.y, p.z, p.intensity, p.ring});
  }
  return out;
}

double floor_below(const Scan& scan, const Eigen::Matrix3d& attitude, int max_ground_ring,
                   double radius_m) {
  std::vector<double> zs;
  for (const PointXYZIRT& p : scan.points) {
    if (p.ring > max_ground_ring) continue;
    const Eigen::Vector3d q = attitude * Eigen::Vector3d(p.x, p.y, p.z);
    if (!std::isfinite(q.z()) || q.z() >= 0 || q.head<2>().squaredNorm() > radius_m * radius_m)
      continue;
    zs.push_back(q.z());
  }
  if (zs.size() < 50) return std::numeric_limits<double>::quiet_NaN();
  return -densest_level(zs, 0.02, 0.03);
}

bool car_footprint(const Scan& scan, double max_range_m, CarFootprint* out) {
  // Walls around the sensor's height: the car's floor and ceiling say nothing of its footprint.
  std::vector<Eigen::Vector2d> xy;
  for (const PointXYZIRT& p : scan.points) {
    const double r = std::hypot(p.x, p.y);
    if (std::isfinite(r) && r > 0.1 && r <= max_range_m && std::abs(p.z) < 1.0)
      xy.emplace_back(p.x, p.y);
  }
  constexpr std::size_t kMinPoints = 200, kMaxPoints = 1500;
  if (xy.size() < kMinPoints) return false;
  if (xy.size() > kMaxPoints) {  // an even subsample: the quantiles need no more
    std::vector<Eigen::Vector2d> kept;
    const double step = static_cast<double>(xy.size()) / kMaxPoints;
    for (std::size_t i = 0; i < kMaxPoints; ++i)
      kept.push_back(xy[static_cast<std::size_t>(i * step)]);
    xy.swap(kept);
  }
  std::vector<double> u(xy.size()), v(xy.size());
  auto quantile = [](std::vector<double>& a, double q) {
    const std::size_t k = static_cast<std::size_t>(q * (a.size() - 1));
    std::nth_element(a.begin(), a.begin() + k, a.end());
    return a[k];
  };
  double best_area = 1e300;
  for (int deg = 0; deg < 90; ++deg) {
    const double yaw = deg * M_PI / 180, c = std::cos(yaw), s = std::sin(yaw);
    for (std::size_t i = 0; i < xy.size(); ++i) {
      u[i] = c * xy[i].x() + s * xy[i].y();
      v[i] = -s * xy[i].x() + c * xy[i].y();
    }
    const double u0 = quantile(u, 0.02), u1 = quantile(u, 0.98);
    const double v0 = quantile(v, 0.02), v1 = quantile(v, 0.98);
    const double area = (u1 - u0) * (v1 - v0);
    if (area < best_area) {
      best_area = area;
      const Eigen::Vector2d mid((u0 + u1) / 2, (v0 + v1) / 2);
      out->centre = {c * mid.x() - s * mid.y(), s * mid.x() + c * mid.y()};
      out->yaw = yaw;
      out->width_m = u1 - u0;
      out->depth_m = v1 - v0;
    }
  }
  return true;
}

}  // namespace munes::mapping
