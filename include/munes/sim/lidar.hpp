#pragma once
// Velodyne VLP-16 model: 16 lasers at -15..+15 deg in the real firing order,
// rotating clockwise at `rate_hz`; every point is measured at its own firing
// time from the sensor pose at that time (motion distortion is real).
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>

#include "munes/core/types.hpp"
#include "munes/sim/raycast.hpp"

namespace munes::sim {

struct Vlp16Config {
  double rate_hz = 10.0;            ///< rotation rate
  double azimuth_step_deg = 0.2;    ///< between firing sequences (0.2 deg at 10 Hz)
  double min_range = 0.4;           ///< [m]
  double max_range = 100.0;         ///< [m]
  double range_noise_sigma = 0.03;  ///< [m], datasheet +-3 cm
  double dropout = 0.0;             ///< probability a return is lost anyway
  /// Field of view [deg] centred on the sensor's +x: a LiDAR blocked by the
  /// robot's own body or a cover sees only this sector (360: all round).
  double fov_deg = 360.0;
};

/// Elevation [deg] of each laser in firing order (laser id 0..15).
inline constexpr std::array<double, 16> kVlp16Elevations = {-15, 1, -13, 3,  -11, 5,  -9, 7,
                                                            -7,  9, -5,  11, -3,  13, -1, 15};
/// Time between two lasers of one firing sequence [s] (VLP-16 manual).
inline constexpr double kVlp16LaserInterval = 2.304e-6;

/// Ring index of a laser: 0 = lowest beam.
inline std::uint16_t vlp16_ring(int laser_id) {
  return static_cast<std::uint16_t>((kVlp16Elevations[laser_id] + 15) / 2);
}

/// World pose of the sensor at an absolute time.
using PoseAt = std::function<Eigen::Isometry3d(double)>;
/// Moving boxes at an absolute time (may return an empty set).
using DynamicAt = std::function<void(double, DynamicBoxes&)>;

struct ScanStats {
  std::uint64_t beams = 0;
  std::uint64_t returns = 0;
};

/// Number of firing sequences in one revolution.
int vlp16_sequences(const Vlp16Config& config);
/// Firing time of (sequence, laser) relative to the scan start [s].
double vlp16_firing_time(const Vlp16Config& config, int sequence, int laser);
/// Azimuth [rad, counter-clockwise from +x of the sensor] at a relative time.
double vlp16_azimuth(const Vlp16Config& config, double t_rel);

/// Simulates one sweep starting at t0. Points keep firing order; `seed`
/// makes noise reproducible independent of threading.
Scan simulate_vlp16_scan(const RayCaster& caster, const Vlp16Config& config, double t0,
                         const PoseAt& pose_at, const DynamicAt& dynamic_at, std::uint64_t seed,
                         ScanStats* stats = nullptr);

}  // namespace munes::sim
