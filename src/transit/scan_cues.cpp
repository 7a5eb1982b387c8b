#include "munes/transit/scan_cues.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace munes::transit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kRings = 16;
// Deciles 0.1 .. 0.9 of each ring's ranges: unchanged when the robot turns
// (the same walls, seen at other azimuths), changed when it moves.
constexpr int kQuantiles = 9;

bool valid_range(double r2, const EnclosureConfig& c) {
  return std::isfinite(r2) && r2 > 0 && r2 <= c.max_range_m * c.max_range_m;
}

double median(std::vector<float>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::vector<float> ring_quantiles(const Scan& scan, const ScanCueConfig& cfg) {
  std::vector<std::vector<float>> ranges(kRings);
  for (const PointXYZIRT& p : scan.points) {
    const double r2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (p.ring < kRings && valid_range(r2, cfg.enclosure))
      ranges[p.ring].push_back(static_cast<float>(std::sqrt(r2)));
  }
  std::vector<float> out(kRings * kQuantiles, std::numeric_limits<float>::quiet_NaN());
  for (int r = 0; r < kRings; ++r) {
    std::vector<float>& v = ranges[r];
    if (v.size() < cfg.min_ring_points) continue;
    // Order statistics in turn, each search on what lies above the last
    // (a tenth of a full sort's work; the same values).
    auto from = v.begin();
    for (int q = 0; q < kQuantiles; ++q) {
      const auto at =
          v.begin() + static_cast<std::ptrdiff_t>((q + 1) * (v.size() - 1) / (kQuantiles + 1));
      std::nth_element(from, at, v.end());
      out[r * kQuantiles + q] = *at;
      from = at;
    }
  }
  return out;
}

// atan2 within 1e-5 rad (a minimax polynomial on [0, 1] and the octants):
// a sector's median does not need more, and a scan has 30,000 points.
double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay), lo = std::min(ax, ay);
  if (hi == 0) return 0;
  const double a = lo / hi, a2 = a * a;
  double r =
      ((((-0.0117212 * a2 + 0.05265332) * a2 - 0.11643287) * a2 + 0.19354346) * a2 - 0.33262347) *
          a2 +
      0.99997726;
  r *= a;
  if (ay > ax) r = M_PI / 2 - r;
  if (x < 0) r = M_PI - r;
  return y < 0 ? -r : r;
}

double mean_abs_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) sum += std::abs(a[i] - b[i]), ++n;
  return n > 0 ? sum / n : kNaN;
}

}  // namespace

double enclosure_extent(const Scan& scan, const ScanCueConfig& cfg) {
  const int n = std::max(cfg.sectors, 1);
  std::vector<std::vector<float>> horizontal(n);
  for (const PointXYZIRT& p : scan.points) {
    const double r2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (!valid_range(r2, cfg.enclosure)) continue;
    const double az = fast_atan2(p.y, p.x) + M_PI;  // 0 .. 2 pi
    const int s = std::clamp(static_cast<int>(az / (2 * M_PI) * n), 0, n - 1);
    horizontal[s].push_back(std::sqrt(float(p.x) * p.x + float(p.y) * p.y));
  }
  double extent = 0;
  int counted = 0;
  for (std::vector<float>& v : horizontal) {
    if (v.size() < cfg.min_sector_points) continue;
    extent = std::max(extent, median(v));
    ++counted;
  }
  return 2 * counted >= n ? extent : kNaN;
}

const ScanCue& ScanCueTracker::add(const Scan& scan) {
  ScanCue cue;
  cue.stamp = scan.stamp;
  cue.msd_m2 = mean_squared_distance(scan, cfg_.enclosure);
  cue.extent_m = enclosure_extent(scan, cfg_);
  Signature sig{scan.stamp, ring_quantiles(scan, cfg_)};
  // The newest earlier scan at least change_lag_s old; older ones are not needed.
  while (recent_.size() > 1 && scan.stamp - recent_[1].stamp >= cfg_.change_lag_s)
    recent_.pop_front();
  cue.change_m = !recent_.empty() && scan.stamp - recent_.front().stamp >= cfg_.change_lag_s
                     ? mean_abs_difference(sig.quantiles, recent_.front().quantiles)
                     : kNaN;
  recent_.push_back(std::move(sig));
  cues_.push_back(cue);
  return cues_.back();
}

}  // namespace munes::transit
