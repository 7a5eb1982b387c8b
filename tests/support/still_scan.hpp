#pragma once
// One simulated VLP-16 sweep taken standing still at a pose (no motion
// distortion, nothing moving): the odometry tests' scans.
#include <cstdint>

#include "munes/sim/lidar.hpp"

namespace munes::test {

inline Scan still_scan(const sim::RayCaster& caster, const Eigen::Isometry3d& at, double noise,
                       double azimuth_step_deg, std::uint64_t seed, double stamp = 0) {
  sim::Vlp16Config c;
  c.azimuth_step_deg = azimuth_step_deg;
  c.range_noise_sigma = noise;
  return sim::simulate_vlp16_scan(
      caster, c, stamp, [&](double) { return at; }, [](double, sim::DynamicBoxes&) {}, seed);
}

}  // namespace munes::test
