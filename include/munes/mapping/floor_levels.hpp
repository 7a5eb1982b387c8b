#pragma once
// The floor changes' height from the barometer, measured on the floors'
// air: every plateau between two changes in one fit with the weather's
// drift (baro/level_fit.hpp), the samples taken in a lift car left out. A
// car's air follows its shaft (the stack effect: about 1 Pa per metre from
// the shaft's neutral plane, 0.1 m of apparent altitude per metre of
// height) whether its doors are open or not, so samples from the car before
// its doors close and after they open put a floor's level off by up to a
// metre and the ride's dz by about a tenth of its height.
#include <optional>
#include <utility>
#include <vector>

#include "munes/baro/altimeter.hpp"
#include "munes/baro/floor_tracker.hpp"
#include "munes/mapping/keyframe_store.hpp"

namespace munes::mapping {

struct FloorLevelParams {
  /// The robot is in the car while its sensor is within this of the car's
  /// footprint (its body reaches past the sensor) [m].
  double car_air_margin_m = 0.3;
  /// A car whose walls no scan saw all round counts as a square this wide
  /// round the robot (a 630-1000 kg passenger car is 1.1-1.6 m a side) [m].
  double unseen_car_side_m = 1.5;
  /// The LiDAR's height change over a flight of stairs, 1-sigma (0.02-0.08 m
  /// a flight); it anchors the weather's drift across the flight [m].
  double lidar_flight_dz_sigma_m = 0.04;
  /// The LiDAR saw the flight when its dz agrees with the barometer's within
  /// max(this, lidar_agreement_fraction * |dz|): the barometer's own error
  /// over a flight is a few tenths of a metre at most, a LiDAR that lost the
  /// climb is off by most of a storey [m].
  double lidar_agreement_m = 0.3;
  double lidar_agreement_fraction = 0.15;
};

/// When the robot was in the car of `ride` [s]: the scans around the ride's
/// core whose sensor (odometry frame) lies in the car's footprint grown by
/// `car_air_margin_m`, contiguous with the core. The footprint is the median
/// of the enclosed scans' (observe_ride); where no scan saw it, a square of
/// `unseen_car_side_m` round the robot's place in the core. Nullopt without
/// a scan in the core.
std::optional<std::pair<double, double>> time_in_car(const baro::Transition& ride,
                                                     const std::vector<ScanRecord>& scans,
                                                     const FloorLevelParams& params);

/// Every transition's dz_m and dz_sigma_m from the level fit of the
/// plateaus between them (baro/level_fit.hpp), each `level_guard_s` clear of
/// its changes and of the time in a car. Stairs take the barometer's fit
/// alone, so that the graph weighs it against the LiDAR's chain as an
/// independent measurement. A ride, where the LiDAR is blind, takes the fit
/// whose drift is anchored by the LiDAR's dz over every flight of stairs the
/// LiDAR saw: the weather's drift across a ride is then interpolated between
/// known points rather than extrapolated from the plateaus' own slopes. A
/// transition keeps the tracker's dz where the fit cannot tell it (a plateau
/// with no samples). Returns how many changed.
std::size_t remeasure_transitions(baro::FloorTrack& track, const std::vector<ScanRecord>& scans,
                                  const std::vector<baro::AltitudeSample>& altitudes,
                                  const baro::FloorTrackerParams& tracker,
                                  const FloorLevelParams& params);

}  // namespace munes::mapping
