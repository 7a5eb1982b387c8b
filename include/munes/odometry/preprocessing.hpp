#pragma once
// Scan preprocessing: drop invalid returns and crop by range, undo the motion
// during the sweep (deskewing), thin out by voxels.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::odometry {

struct PreprocessingConfig {
  double min_range = 0.5;   ///< [m] the robot itself and the VLP-16 blind zone
  double max_range = 60.0;  ///< [m] indoors almost nothing useful lies further
};

/// The returns of one scan that are finite and inside the range crop.
struct CroppedScan {
  std::vector<PointXYZIRT> points;
  std::size_t non_finite = 0;    ///< NaN or inf coordinates (or time)
  std::size_t out_of_range = 0;  ///< closer than min_range or beyond max_range
};

CroppedScan crop_scan(const Scan& scan, const PreprocessingConfig& config);

/// Moves every point from the sensor frame at its own firing time to the
/// frame at `reference_time` (seconds after the scan start), assuming
/// constant velocity: `motion` is the sensor's motion over `period` seconds.
/// The path is M(s) = fraction s of `motion` (rotation angle and translation
/// scaled); a point at time t is mapped by M(ref / period)^-1 M(t / period). Times are looked up in
/// a table of `bins` poses, which keeps the cost one matrix product a point.
///
/// Why the middle of the sweep is the better reference: an error e in the
/// velocity shifts points deskewed to the start by e/2 on average, the
/// registered pose by -e/2, and the next velocity estimate by as much again;
/// that loop oscillates. Deskewed to the middle the shift averages out.
std::vector<Eigen::Vector3d> deskew(const std::vector<PointXYZIRT>& points,
                                    const Eigen::Isometry3d& motion, double period,
                                    double reference_time, int bins = 1024);

/// deskew() one point at a time: the same table, so a point comes out the
/// same as in the whole scan's deskew(). `sweep` is the whole scan's
/// sweep_duration(), which a subset of its points would not give.
class Deskewer {
 public:
  Deskewer(const Eigen::Isometry3d& motion, double period, double reference_time, double sweep,
           int bins = 1024);
  Eigen::Vector3d operator()(const PointXYZIRT& p) const {  // inline: once a point
    const Eigen::Vector3d v(p.x, p.y, p.z);
    if (table_.empty()) return v;
    const int bin = std::clamp(static_cast<int>(std::lround(p.time * to_bin_)), 0, bins_);
    return table_[bin] * v;
  }

 private:
  std::vector<Eigen::Isometry3d> table_;  ///< empty: points are taken as they are
  double to_bin_ = 0;
  int bins_;
};

/// Latest point time of a scan [s]; 0 when empty.
double sweep_duration(const std::vector<PointXYZIRT>& points);

/// The points as they are, without deskewing.
std::vector<Eigen::Vector3d> positions(const std::vector<PointXYZIRT>& points);

/// The fraction s of a motion: rotation angle and translation scaled by s.
Eigen::Isometry3d scale_motion(const Eigen::Isometry3d& motion, double s);

/// One point a voxel (the first that falls into it, so output points are
/// measured ones, not averages that would smear corners).
std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points,
                                              double voxel_size);

/// voxel_downsample() as the indices of the points it keeps, in order.
std::vector<std::uint32_t> voxel_downsample_indices(const std::vector<Eigen::Vector3d>& points,
                                                    double voxel_size);

}  // namespace munes::odometry
