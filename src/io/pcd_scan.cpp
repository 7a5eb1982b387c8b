// Mapping PCD fields onto munes::PointXYZIRT, under the names LiDAR drivers use.
#include <array>
#include <cmath>
#include <limits>

#include "munes/core/error.hpp"
#include "munes/io/pcd.hpp"

namespace munes::io {

namespace {

std::optional<std::size_t> find_any(const PcdCloud& cloud,
                                    std::initializer_list<std::string_view> names) {
  for (auto name : names)
    if (auto k = cloud.find(name)) return k;
  return std::nullopt;
}

/// Stamps beyond this are absolute (epoch) times, not offsets within a sweep.
constexpr double kAbsoluteStampS = 1e5;

}  // namespace

Scan scan_from_pcd(const PcdCloud& cloud, const PcdScanOptions& options, PcdScanStats* stats) {
  std::array<std::size_t, 3> xyz{};
  for (int a = 0; a < 3; ++a) {
    const char name[2] = {static_cast<char>('x' + a), 0};
    const auto k = cloud.find(name);
    if (!k) throw InputError(std::string("point cloud has no '") + name + "' field");
    xyz[a] = *k;
  }
  const auto intensity = cloud.find("intensity");
  const auto ring = find_any(cloud, {"ring", "channel"});
  const auto time = find_any(cloud, {"time", "t", "timestamp", "time_stamp"});
  const double time_unit = time && cloud.fields()[*time].type != 'F' ? 1e-9 : 1.0;  // ns

  Scan scan;
  scan.has_ring = ring.has_value();
  scan.has_time = time.has_value();
  scan.points.reserve(cloud.size());
  std::vector<double> stamps;  // in double: absolute stamps do not fit a float
  PcdScanStats counted;
  counted.points_in_file = cloud.size();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    PointXYZIRT p;
    p.x = static_cast<float>(cloud.get(i, xyz[0]));
    p.y = static_cast<float>(cloud.get(i, xyz[1]));
    p.z = static_cast<float>(cloud.get(i, xyz[2]));
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++counted.nan_points;
      if (!options.keep_nan) continue;
    }
    if (intensity) p.intensity = static_cast<float>(cloud.get(i, *intensity));
    if (ring) {
      const double r = cloud.get(i, *ring);
      if (!(r >= 0 && r <= std::numeric_limits<std::uint16_t>::max()))
        throw InputError("point " + std::to_string(i) + " has ring " + std::to_string(r) +
                         ", outside 0..65535");
      p.ring = static_cast<std::uint16_t>(r);
    }
    if (time) stamps.push_back(cloud.get(i, *time) * time_unit);
    scan.points.push_back(p);
  }
  if (time && !stamps.empty()) {
    double first = std::numeric_limits<double>::infinity();
    for (double s : stamps)
      if (s < first) first = s;
    const double origin = first > kAbsoluteStampS ? first : 0.0;
    scan.stamp = origin;
    for (std::size_t i = 0; i < stamps.size(); ++i)
      scan.points[i].time = static_cast<float>(stamps[i] - origin);
  }
  if (stats) *stats = counted;
  return scan;
}

Scan read_pcd_scan(const std::string& path, const PcdScanOptions& options, PcdScanStats* stats) {
  const PcdCloud cloud = read_pcd(path);
  try {
    return scan_from_pcd(cloud, options, stats);
  } catch (const InputError& e) {
    throw InputError("PCD '" + path + "': " + e.what());
  }
}

PcdCloud pcd_from_scan(const Scan& scan) {
  PcdCloud cloud;
  const auto x = cloud.add_field("x", 'F', 4);
  cloud.add_field("y", 'F', 4);
  cloud.add_field("z", 'F', 4);
  const auto intensity = cloud.add_field("intensity", 'F', 4);
  const std::size_t ring = scan.has_ring ? cloud.add_field("ring", 'U', 2) : 0;
  const std::size_t time = scan.has_time ? cloud.add_field("time", 'F', 4) : 0;
  cloud.resize(scan.points.size());
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const PointXYZIRT& p = scan.points[i];
    cloud.set(i, x, p.x);
    cloud.set(i, x + 1, p.y);
    cloud.set(i, x + 2, p.z);
    cloud.set(i, intensity, p.intensity);
    if (scan.has_ring) cloud.set(i, ring, p.ring);
    if (scan.has_time) cloud.set(i, time, p.time);
  }
  return cloud;
}

}  // namespace munes::io
