#include "munes/sim/lidar.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace munes::sim {

int vlp16_sequences(const Vlp16Config& c) {
  return std::max(1, static_cast<int>(std::floor(360.0 / c.azimuth_step_deg + 1e-9)));
}

double vlp16_firing_time(const Vlp16Config& c, int sequence, int laser) {
  const double sequence_interval = c.azimuth_step_deg / (360.0 * c.rate_hz);
  return sequence * sequence_interval + laser * kVlp16LaserInterval;
}

double vlp16_azimuth(const Vlp16Config& c, double t_rel) {
  // The head turns clockwise seen from above; the sweep starts facing back.
  return M_PI - 2 * M_PI * c.rate_hz * t_rel;
}

Scan simulate_vlp16_scan(const RayCaster& caster, const Vlp16Config& c, double t0,
                         const PoseAt& pose_at, const DynamicAt& dynamic_at, std::uint64_t seed,
                         ScanStats* stats) {
  const int sequences = vlp16_sequences(c);
  constexpr int kBlock = 64;  // sequences per task; also the unit of RNG seeding
  const int blocks = (sequences + kBlock - 1) / kBlock;
  std::vector<std::vector<PointXYZIRT>> parts(blocks);
  std::array<double, 16> sin_el{}, cos_el{};
  for (int l = 0; l < 16; ++l) {
    sin_el[l] = std::sin(kVlp16Elevations[l] * M_PI / 180);
    cos_el[l] = std::cos(kVlp16Elevations[l] * M_PI / 180);
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, blocks), [&](const tbb::blocked_range<int>& r) {
    DynamicBoxes dyn;
    for (int b = r.begin(); b < r.end(); ++b) {
      std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(b) * 7919u + 1);
      std::normal_distribution<double> noise(0.0, c.range_noise_sigma);
      std::uniform_real_distribution<double> uni(0.0, 1.0);
      auto& out = parts[b];
      out.reserve(kBlock * 16);
      const int s_end = std::min(sequences, (b + 1) * kBlock);
      for (int s = b * kBlock; s < s_end; ++s) {
        const double ts = vlp16_firing_time(c, s, 0);
        // One pose and one elevator state per firing sequence (55 us): the
        // sensor moves well under a millimetre within it.
        const Eigen::Isometry3d T = pose_at(t0 + ts + 8 * kVlp16LaserInterval);
        dyn.boxes.clear();
        if (dynamic_at) {
          dynamic_at(t0 + ts, dyn);
          dyn.finish();
        }
        const Eigen::Vector3d origin = T.translation();
        for (int l = 0; l < 16; ++l) {
          const double t = vlp16_firing_time(c, s, l);
          const double az = vlp16_azimuth(c, t);
          if (c.fov_deg < 360 &&
              std::abs(std::remainder(az, 2 * M_PI)) > 0.5 * c.fov_deg * M_PI / 180)
            continue;
          const Eigen::Vector3d d_local{cos_el[l] * std::cos(az), cos_el[l] * std::sin(az),
                                        sin_el[l]};
          const Eigen::Vector3d d = T.linear() * d_local;
          RayHit hit;
          if (!caster.cast(origin, d, c.max_range, &hit, &dyn)) continue;
          const double range = hit.distance + noise(rng);
          if (range < c.min_range || range > c.max_range) continue;
          if (c.dropout > 0 && uni(rng) < c.dropout) continue;
          const double cos_inc = std::abs(hit.normal.dot(d));
          PointXYZIRT p;
          p.x = static_cast<float>(d_local.x() * range);
          p.y = static_cast<float>(d_local.y() * range);
          p.z = static_cast<float>(d_local.z() * range);
          p.intensity = static_cast<float>(std::clamp(
              std::round(255.0 * hit.reflectivity * (0.25 + 0.75 * cos_inc)), 0.0, 255.0));
          p.ring = vlp16_ring(l);
          p.time = static_cast<float>(t);
          out.push_back(p);
        }
      }
    }
  });
  Scan scan;
  scan.stamp = t0;
  scan.frame_id = "velodyne";
  size_t n = 0;
  for (const auto& p : parts) n += p.size();
  scan.points.reserve(n);
  for (const auto& p : parts) scan.points.insert(scan.points.end(), p.begin(), p.end());
  if (stats) {
    stats->beams += static_cast<std::uint64_t>(sequences) * 16;
    stats->returns += n;
  }
  return scan;
}

}  // namespace munes::sim
