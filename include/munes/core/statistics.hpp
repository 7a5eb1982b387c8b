#pragma once
// Small robust statistics shared by the mapping and voxel stages.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

namespace munes {

/// The median (the upper one of an even count); NaN for an empty list.
inline double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// The level most values lie at: the densest bin of width `bin_m`, refined as
/// the mean of the values within `refine_m` of its centre (noise spreads a
/// flat floor over a few bins). Ties go to the lowest bin. NaN when empty.
template <typename T>
double densest_level(const std::vector<T>& values, double bin_m, double refine_m) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::map<long, int> bins;
  for (T v : values) ++bins[std::lround(v / bin_m)];
  const auto best = std::max_element(
      bins.begin(), bins.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  const double centre = best->first * bin_m;
  double sum = 0;
  int n = 0;
  for (T v : values)
    if (std::abs(v - centre) <= refine_m) sum += v, ++n;
  return sum / n;
}

/// The heading of a pose: the angle of its x axis in the parent's xy plane.
inline double yaw_of(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d x = pose.linear().col(0);
  return std::atan2(x.y(), x.x());
}

}  // namespace munes
