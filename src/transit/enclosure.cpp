#include "munes/transit/enclosure.hpp"

#include <cmath>
#include <limits>

namespace munes::transit {

double mean_squared_distance(const Scan& scan, const EnclosureConfig& c) {
  double sum = 0;
  std::size_t n = 0;
  const double max2 = c.max_range_m * c.max_range_m;
  for (const PointXYZIRT& p : scan.points) {
    const double d2 = static_cast<double>(p.x) * p.x + static_cast<double>(p.y) * p.y +
                      static_cast<double>(p.z) * p.z;
    if (!std::isfinite(d2) || d2 <= 0 || d2 > max2) continue;
    sum += d2;
    ++n;
  }
  return n >= c.min_points ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

bool EnclosureDetector::add(double stamp, double msd) {
  last_ = stamp;
  if (std::isnan(msd)) return inside_;  // not judged: keep the state
  if (!inside_) {
    if (msd < cfg_.enter_threshold_m2) {
      if (!candidate_) {
        candidate_ = true;
        start_ = stamp;
        sum_ = 0;
        n_ = 0;
      }
      sum_ += msd;
      ++n_;
      if (stamp - start_ >= cfg_.min_duration_s) inside_ = true;
    } else {
      candidate_ = false;
    }
    above_since_ = -1;
    return inside_;
  }
  if (msd > cfg_.exit_threshold_m2) {
    if (above_since_ < 0) above_since_ = stamp;
    if (stamp - above_since_ >= cfg_.exit_hold_s) {
      intervals_.push_back({start_, above_since_, n_ ? sum_ / n_ : msd});
      inside_ = candidate_ = false;
      above_since_ = -1;
    }
  } else {
    above_since_ = -1;
    sum_ += msd;
    ++n_;
  }
  return inside_;
}

void EnclosureDetector::finish() {
  if (inside_)
    intervals_.push_back({start_, above_since_ >= 0 ? above_since_ : last_, n_ ? sum_ / n_ : 0});
  inside_ = candidate_ = false;
}

}  // namespace munes::transit
