#include "munes/mapping/wall_direction.hpp"

#include <array>
#include <cmath>
#include <vector>

namespace munes::mapping {
namespace {

constexpr double kQuarter = M_PI / 2;
constexpr int kBins = 180;  // 0.5 deg

double quarter_of(double angle) { return angle - kQuarter * std::floor(angle / kQuarter); }

}  // namespace

double quarter_turn_difference(double a, double b) {
  return quarter_of(a - b + kQuarter / 2) - kQuarter / 2;
}

WallDirection wall_direction(const odometry::LocalMap& map, const Eigen::Vector3d& sensor,
                             const WallDirectionConfig& c) {
  std::array<int, kBins> bins{};
  std::vector<double> angles;
  map.for_each_plane([&](const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    if (std::abs(n.z()) > c.max_normal_z || std::abs(p.z() - sensor.z()) > c.band_m) return;
    if ((p - sensor).head<2>().squaredNorm() > c.max_range_m * c.max_range_m) return;
    const double angle = quarter_of(std::atan2(n.y(), n.x()));
    ++bins[std::min(kBins - 1, static_cast<int>(angle / kQuarter * kBins))];
    angles.push_back(angle);
  });
  WallDirection out;
  if (angles.empty()) return out;
  // The peak of the bins summed over the window (circularly).
  const int half = std::max(1, static_cast<int>(std::lround(c.window_deg / 90.0 * kBins)));
  int best = 0, best_mass = -1;
  for (int b = 0; b < kBins; ++b) {
    int mass = 0;
    for (int k = -half; k <= half; ++k) mass += bins[(b + k + kBins) % kBins];
    if (mass > best_mass) best_mass = mass, best = b;
  }
  const double centre = (best + 0.5) * kQuarter / kBins;
  // The circular mean (period 90 deg: angles times 4) of the normals in the window.
  double s = 0, co = 0;
  int support = 0;
  for (double angle : angles) {
    if (std::abs(quarter_turn_difference(angle, centre)) > c.window_deg * M_PI / 180) continue;
    s += std::sin(4 * angle), co += std::cos(4 * angle);
    ++support;
  }
  out.support = support;
  out.strength = static_cast<double>(support) / angles.size();
  out.angle_rad = quarter_of(std::atan2(s, co) / 4);
  out.valid = support >= c.min_support && out.strength >= c.min_strength;
  return out;
}

}  // namespace munes::mapping
