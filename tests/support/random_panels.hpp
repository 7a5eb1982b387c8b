#pragma once
// Synthetic places for the loop tests: vertical wall panels of random
// place, facing, length and height round an origin, as points on a 0.1 m
// grid. One seed, one place.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace munes::test {

struct PanelRanges {
  int count = 12;
  double r_min = 2, r_span = 13;           ///< panel centres' distance from the origin [m]
  double half_min = 0.5, half_span = 2.5;  ///< half their length [m]
  double height_min = 0.5, height_span = 2.5;
};

inline std::vector<Eigen::Vector3f> random_panels(std::uint64_t seed, const PanelRanges& p = {}) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3f> pts;
  for (int w = 0; w < p.count; ++w) {
    const double r = p.r_min + p.r_span * u(rng), a = 2 * M_PI * u(rng), facing = 2 * M_PI * u(rng);
    const double half = p.half_min + p.half_span * u(rng);
    const double height = p.height_min + p.height_span * u(rng);
    const Eigen::Vector2d c(r * std::cos(a), r * std::sin(a)),
        d(std::cos(facing), std::sin(facing));
    for (double s = -half; s <= half; s += 0.1)
      for (double h = 0; h <= height; h += 0.1) {
        const Eigen::Vector2d q = c + s * d;
        pts.emplace_back(q.x(), q.y(), h);
      }
  }
  return pts;
}

}  // namespace munes::test
