#include "munes/odometry/preprocessing.hpp"

#include <algorithm>
#include <cmath>

#include "munes/odometry/voxel_index.hpp"

namespace munes::odometry {

CroppedScan crop_scan(const Scan& scan, const PreprocessingConfig& config) {
  CroppedScan out;
  out.points.reserve(scan.points.size());
  const double min2 = config.min_range * config.min_range;
  const double max2 = config.max_range * config.max_range;
  for (const PointXYZIRT& p : scan.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
        (scan.has_time && !std::isfinite(p.time))) {
      ++out.non_finite;
      continue;
    }
    const double r2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (r2 < min2 || r2 > max2) {
      ++out.out_of_range;
      continue;
    }
    out.points.push_back(p);
  }
  return out;
}

Eigen::Isometry3d scale_motion(const Eigen::Isometry3d& motion, double s) {
  const Eigen::AngleAxisd rotation(motion.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(rotation.angle() * s, rotation.axis()).toRotationMatrix();
  out.translation() = motion.translation() * s;
  return out;
}

std::vector<Eigen::Vector3d> positions(const std::vector<PointXYZIRT>& points) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const PointXYZIRT& p : points) out.emplace_back(p.x, p.y, p.z);
  return out;
}

double sweep_duration(const std::vector<PointXYZIRT>& points) {
  float max_time = 0;
  for (const PointXYZIRT& p : points) max_time = std::max(max_time, p.time);
  return max_time;
}

Deskewer::Deskewer(const Eigen::Isometry3d& motion, double period, double reference_time,
                   double sweep, int bins)
    : bins_(bins) {
  if (!(period > 0) || !(sweep > 0)) return;
  // Pose at t relative to the pose at the reference time, both on the same
  // constant-velocity path from the scan start.
  const Eigen::Isometry3d from_reference = scale_motion(motion, reference_time / period).inverse();
  table_.resize(bins + 1);
  for (int i = 0; i <= bins; ++i)
    table_[i] = from_reference * scale_motion(motion, sweep * i / bins / period);
  to_bin_ = bins / sweep;
}

std::vector<Eigen::Vector3d> deskew(const std::vector<PointXYZIRT>& points,
                                    const Eigen::Isometry3d& motion, double period,
                                    double reference_time, int bins) {
  const Deskewer deskewer(motion, period, reference_time, sweep_duration(points), bins);
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const PointXYZIRT& p : points) out.push_back(deskewer(p));
  return out;
}

std::vector<std::uint32_t> voxel_downsample_indices(const std::vector<Eigen::Vector3d>& points,
                                                    double voxel_size) {
  VoxelIndex seen;
  seen.reserve(points.size() / 2);
  std::vector<std::uint32_t> out;
  out.reserve(points.size() / 2);
  const double inv = 1.0 / voxel_size;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool inserted = false;
    seen.insert(pack_voxel(voxel_of(points[i], inv)), 0, &inserted);
    if (inserted) out.push_back(static_cast<std::uint32_t>(i));
  }
  return out;
}

std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points,
                                              double voxel_size) {
  std::vector<Eigen::Vector3d> out;
  for (const std::uint32_t i : voxel_downsample_indices(points, voxel_size))
    out.push_back(points[i]);
  return out;
}

}  // namespace munes::odometry
