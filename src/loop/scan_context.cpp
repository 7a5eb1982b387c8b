#include "munes/loop/scan_context.hpp"

#include <cmath>

namespace munes::loop {

ScanContext make_scan_context(const std::vector<LevelPoint>& points, double floor_below_m,
                              const ScanContextConfig& c) {
  ScanContext sc;
  sc.cells = Eigen::MatrixXf::Zero(c.rings, c.sectors);
  const float floor = static_cast<float>(floor_below_m);
  for (const LevelPoint& p : points) {
    const float height = p.z() + floor;
    if (!(height > 0)) continue;
    const double r = std::hypot(p.x(), p.y());
    if (r >= c.max_radius_m || r < 1e-3) continue;
    const double azimuth = std::atan2(p.y(), p.x()) + M_PI;  // [0, 2 pi]
    const int ring = std::min(c.rings - 1, static_cast<int>(r / c.max_radius_m * c.rings));
    const int sector = std::min(c.sectors - 1, static_cast<int>(azimuth / (2 * M_PI) * c.sectors));
    float& cell = sc.cells(ring, sector);
    cell = std::max(cell, height);
  }
  sc.ring_key = (sc.cells.array() > 0).cast<float>().rowwise().mean();
  sc.sector_key = sc.cells.colwise().mean().transpose();
  return sc;
}

namespace {

// Column-shift distance at one shift (0..sectors-1): the candidate's column j + shift
// against the query's column j.
double shifted_distance(const ScanContext& q, const ScanContext& c, int shift, int sectors) {
  double sum = 0;
  int shared = 0;
  for (int j = 0; j < sectors; ++j) {
    const int k = (j + shift) % sectors;
    const auto a = q.cells.col(j), b = c.cells.col(k);
    const float na = a.norm(), nb = b.norm();
    if (na <= 0 || nb <= 0) continue;
    sum += a.dot(b) / (na * nb);
    ++shared;
  }
  return shared ? 1.0 - sum / shared : 1.0;
}

}  // namespace

ContextMatch compare(const ScanContext& q, const ScanContext& c, const ScanContextConfig& cfg) {
  const int n = cfg.sectors;
  // The sector keys' best alignment (least squared difference).
  int best_key_shift = 0;
  double best_key = 1e300;
  for (int s = 0; s < n; ++s) {
    double d = 0;
    for (int j = 0; j < n; ++j) {
      const double e = q.sector_key(j) - c.sector_key((j + s) % n);
      d += e * e;
    }
    if (d < best_key) best_key = d, best_key_shift = s;
  }
  ContextMatch best;
  for (int ds = -cfg.shift_search; ds <= cfg.shift_search; ++ds) {
    const int s = ((best_key_shift + ds) % n + n) % n;
    const double d = shifted_distance(q, c, s, n);
    if (d < best.distance) best = {d, s};
  }
  return best;
}

double shift_yaw(int shift, const ScanContextConfig& c) {
  double yaw = 2 * M_PI * shift / c.sectors;
  while (yaw > M_PI) yaw -= 2 * M_PI;
  while (yaw <= -M_PI) yaw += 2 * M_PI;
  return yaw;
}

}  // namespace munes::loop
