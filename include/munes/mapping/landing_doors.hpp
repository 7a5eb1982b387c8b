#pragma once
// The floors a lift serves, beyond those it was ridden between: a robot
// that maps a building rides each lift once or twice, yet it sees the
// landing doors of other floors as it walks by. A stop has doors in the
// shaft's door-side wall at that floor's height: the leaf is set back from
// the wall's face (it slides in a track behind the frame) or, open, shows
// the car or the shaft behind. Where the shaft passes a floor without a stop
// (an express lift) that wall is one flat face across the car's width.
#include <Eigen/Core>
#include <map>
#include <vector>

#include "munes/io/map_folder.hpp"

namespace munes::mapping {

struct LandingDoorRule {
  /// The wall's band looked at, above the floor's ground: over skirting and
  /// thresholds, under the door head [m].
  double band_low_m = 0.3, band_high_m = 1.9;
  /// How far beyond the car's side the wall is looked at [m]: the car's
  /// wall, the clearance and the shaft's wall with the door's frame.
  double depth_m = 1.2;
  /// Along the wall: the car's width and this much either side [m].
  double margin_m = 0.5;
  double bin_m = 0.1;  ///< width of one column of the wall profile [m]
  int min_points_per_bin = 3;
  /// Share of the columns that must show the wall for the floor to be seen.
  double min_seen_share = 0.5;
  /// A door: a run of columns whose surface lies this far behind the wall's
  /// face [m] (a leaf in its track, or an opening) ...
  double recess_m = 0.05;
  /// ... at least this wide: the narrowest door a robot passes [m].
  double min_door_width_m = 0.6;
};

/// What the wall on the door side `door` (unit, map frame, from the car
/// centre out) of `elevator` shows at ground height `ground_z`: "doors",
/// "no_doors" or "not_seen". `points` are the map's, in the map frame.
std::string landing_evidence(const io::MapElevator& elevator, const Eigen::Vector2d& door,
                             double ground_z, const std::vector<io::MapPoint>& points,
                             const LandingDoorRule& rule = {});

/// Fills elevator.floors for every floor of `ground_z`: "ride" where a ride
/// began or ended, else what the door sides (elevator.door_yaw_deg) show,
/// "doors" when one shows doors; then floors_served, floor_z, z_min and
/// z_max from the floors served.
void find_floors_served(io::MapElevator& elevator, const std::map<int, double>& ground_z,
                        const std::vector<io::MapPoint>& points, const LandingDoorRule& rule = {});

}  // namespace munes::mapping
