#pragma once
// Where two keyframes stand relative to each other, from their walls: a
// top view of each keyframe's returns at wall height (above the floor,
// below a door's top) on a coarse grid, correlated over translations once
// the Scan Context yaw has turned one onto the other. Scan Context matches
// a corridor seen from anywhere along it (its rings barely change when the
// sensor moves along the walls); the walls' top view places the sensor
// along the corridor by the doors, corners and ends it sees, and says when
// nothing does (a ridge, not a peak).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "munes/loop/scan_context.hpp"

namespace munes::loop {

struct WallImageConfig {
  static constexpr int kCells = 64;  ///< grid side, one 64-bit word a row
  double cell_m = 0.5;               ///< 64 cells span 32 m, past Scan Context's 20 m radius
  /// Wall height above the floor: over the floor's clutter, under a door's
  /// top and so under any ceiling [m].
  double min_height_m = 0.5, max_height_m = 2.0;
  /// Translations searched either way [m]: a loop's keyframes stand within
  /// 2 m, and twice that shows whether the fit is a peak or a ridge.
  double search_m = 4.0;
  /// The query's points are also tried turned by this either side of the
  /// descriptor's yaw: Scan Context's sectors are 6 deg, which moves a wall
  /// 16 m away by 0.8 m, more than a cell [rad].
  double yaw_step_rad = 3.0 * 3.14159265358979 / 180;
  /// The runner-up is the best translation at least this far from the best
  /// one: farther than the dilation and the yaw steps spread one peak [m].
  double peak_exclusion_m = 2.0;
  bool operator==(const WallImageConfig&) const = default;
};

struct WallImage {
  /// Occupied cells, row y, bit x, centred on the sensor, dilated by one
  /// cell (so that a wall a cell off still counts).
  std::array<std::uint64_t, WallImageConfig::kCells> dilated{};
  /// One point per occupied cell of a grid of half the cell (turned and
  /// gridded again when this keyframe is the query) [m].
  std::vector<Eigen::Vector2f> points;
};

/// The wall image of a keyframe's levelled points (LevelPoint: z up from the
/// sensor); `floor_below_m`: the floor's depth under the sensor.
WallImage make_wall_image(const std::vector<LevelPoint>& points, double floor_below_m,
                          const WallImageConfig& config = {});

struct PlaceOffset {
  /// The query's position in the candidate's levelled frame [m].
  Eigen::Vector2f offset = Eigen::Vector2f::Zero();
  double yaw_rad = 0;  ///< the yaw the best match took (descriptor's plus a step or none)
  /// Share of the query's wall cells on the candidate's walls at `offset`,
  /// and the best share at least `peak_exclusion_m` away from it: near
  /// `overlap` when the walls fit as well anywhere along a ridge.
  double overlap = 0, runner_up = 0;
  /// The walls fit at one place: no translation `peak_exclusion_m` away fits
  /// `max_runner_up` times as well or better (else a ridge, a corridor).
  bool peaked(double max_runner_up) const { return runner_up <= max_runner_up * overlap; }
};

/// The translation that lays `query`'s walls turned by `yaw_rad` (the query's
/// heading minus the candidate's) best on `candidate`'s.
PlaceOffset place_offset(const WallImage& query, const WallImage& candidate, double yaw_rad,
                         const WallImageConfig& config = {});

}  // namespace munes::loop
