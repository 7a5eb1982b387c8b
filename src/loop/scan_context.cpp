#include "munes/loop/scan_context.hpp"

#include <cmath>
#include <limits>

namespace munes::loop {
namespace {

// atan2 to within 0.004 rad (a sector is 0.1 rad), in a few multiplies:
// atan(u) ~ u (pi/4 + 0.273 (1 - |u|)) on [-1, 1], folded by octant.
float fast_atan2(float y, float x) {
  constexpr float kPi = 3.14159265f;
  const float ax = std::abs(x), ay = std::abs(y);
  const bool steep = ay > ax;
  const float u = steep ? ax / ay : ay / ax;
  float a = u * (kPi / 4 + 0.273f * (1 - u));
  if (steep) a = kPi / 2 - a;
  if (x < 0) a = kPi - a;
  return y < 0 ? -a : a;
}

}  // namespace

ScanContext make_scan_context(const std::vector<LevelPoint>& points, double floor_below_m,
                              const ScanContextConfig& c) {
  ScanContext sc;
  sc.cells = Eigen::MatrixXf::Zero(c.rings, c.sectors);
  const float floor = static_cast<float>(floor_below_m);
  const float max_r2 = static_cast<float>(c.max_radius_m * c.max_radius_m);
  const float ring_scale = static_cast<float>(c.rings / c.max_radius_m);
  const float sector_scale = static_cast<float>(c.sectors / (2 * M_PI));
  for (const LevelPoint& p : points) {
    const float height = p.z() + floor;
    const float r2 = p.x() * p.x() + p.y() * p.y();
    if (!(height > 0) || r2 >= max_r2 || r2 < 1e-6f) continue;
    const float azimuth = fast_atan2(p.y(), p.x()) + static_cast<float>(M_PI);  // [0, 2 pi]
    const int ring = std::min(c.rings - 1, static_cast<int>(std::sqrt(r2) * ring_scale));
    const int sector = std::min(c.sectors - 1, static_cast<int>(azimuth * sector_scale));
    float& cell = sc.cells(ring, sector);
    cell = std::max(cell, height);
  }
  sc.ring_key = (sc.cells.array() > 0).cast<float>().rowwise().mean();
  sc.sector_key = sc.cells.colwise().mean().transpose();
  sc.unit_columns = sc.cells;
  sc.occupied.resize(c.sectors);
  for (int j = 0; j < c.sectors; ++j) {
    const float n = sc.cells.col(j).norm();
    sc.occupied(j) = n > 0;
    if (n > 0) sc.unit_columns.col(j) /= n;
  }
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
    if (!q.occupied(j) || !c.occupied(k)) continue;
    sum += q.unit_columns.col(j).dot(c.unit_columns.col(k));
    ++shared;
  }
  return shared ? 1.0 - sum / shared : 1.0;
}

}  // namespace

ContextMatch compare(const ScanContext& q, const ScanContext& c, const ScanContextConfig& cfg) {
  const int n = cfg.sectors;
  // The sector keys' best alignment (least squared difference).
  Eigen::VectorXf twice(2 * n);
  twice << c.sector_key, c.sector_key;
  int best_key_shift = 0;
  float best_key = std::numeric_limits<float>::max();
  for (int s = 0; s < n; ++s) {
    const float d = (q.sector_key - twice.segment(s, n)).squaredNorm();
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
