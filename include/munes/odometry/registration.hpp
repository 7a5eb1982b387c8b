#pragma once
// Point-to-plane registration of a scan to the local map: Gauss-Newton on
// SE(3) with a Geman-McClure kernel, solved in the subspace the geometry
// constrains.
#include <Eigen/Geometry>
#include <vector>

#include "munes/odometry/degeneracy.hpp"
#include "munes/odometry/local_map.hpp"

namespace munes::odometry {

struct RegistrationConfig {
  int max_iterations = 15;                ///< correspondence searches
  int inner_iterations = 3;               ///< Gauss-Newton steps on fixed matches
  double convergence_translation = 5e-4;  ///< [m] stop when a search round moves less
  double convergence_rotation = 5e-5;     ///< [rad] ... or turns less
  /// Normalised eigenvalue below which a direction counts as unconstrained.
  /// Measured: rooms give >= 0.006 (roll and pitch: the floor is seen only
  /// beyond 2.8 m); a bare corridor along its axis < 0.002 at the full 60 m
  /// range once one ring's line gets no plane (it was 0.0065 when such
  /// lines got planes of random tilt).
  double degeneracy_threshold = 0.002;
  std::size_t min_correspondences = 30;
  /// A point moved less than this since its last plane search keeps its
  /// plane in the next round [m] (0: search every point every round).
  double match_reuse_distance = 0.01;
};

/// A soft pull of the sensor's world z towards `altitude`, weighted as a
/// share of the correspondences' total weight (0: none).
struct AltitudePrior {
  double altitude = 0;
  double weight = 0;
};

/// A soft pull of the floor seen under the sensor (its normal in the
/// sensor frame, see ground_plane.hpp) towards the world's vertical: holds
/// roll and pitch where the local map, tilting with them, cannot. Weighted
/// as a share of the correspondences' total weight at their mean lever arm
/// (0: none).
struct LevelPrior {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double weight = 0;
};

/// A soft pull of the sensor's position towards `position` on all three
/// axes, weighted as a share of the correspondences' total weight (0: none).
struct PositionPrior {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double weight = 0;
};

/// Buildings are upright: floors, landings and treads are level and walls
/// plumb. The scan points matched to near-horizontal or near-vertical map
/// planes are grouped by surface (a horizontal cell, the plane's height or
/// facing), and each group is pulled onto a plane through its own mean whose
/// normal is the world's vertical (level) or horizontal (plumb, facing
/// fitted). Only the groups' shapes count, not where the map puts them, so
/// this holds roll and pitch to gravity where the map, built from the
/// drifting estimate, tilts with it (a stairwell, where no floor patch is
/// wide enough for LevelPrior). Weighted per point relative to a map
/// correspondence (0: off); it acts on roll and pitch only.
struct UprightSurfacesPrior {
  double level_weight = 0;
  double plumb_weight = 0;
  double max_tilt = 10.0 * 3.14159265358979 / 180;  ///< of a map plane from upright [rad]
  double cell = 1.0;                                ///< horizontal side of a group [m]
  double height_bin = 0.1;                          ///< of a level plane's height [m]
  int facing_bins = 12;                             ///< of a wall's facing
  /// A group more spread across its upright plane is not one surface (a
  /// step's edge, a ramp) [m]: floors are seen at grazing angles, walls
  /// head-on with the full 3 cm range noise.
  double max_level_rms = 0.03;
  double max_plumb_rms = 0.05;
  std::size_t min_points = 4;
  bool active() const { return level_weight > 0 || plumb_weight > 0; }
};

struct RegistrationPriors {
  AltitudePrior altitude;
  LevelPrior level;
  PositionPrior position;
  UprightSurfacesPrior upright;
};

struct RegistrationResult {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< sensor in the map frame
  int iterations = 0;                                      ///< correspondence searches
  bool converged = false;
  std::size_t correspondences = 0;  ///< source points matched to a plane
  std::size_t source_points = 0;
  std::size_t plane_searches = 0;  ///< map look-ups, over all rounds
  double rms_residual = 0;         ///< point-to-plane, weighted [m]
  /// Correspondences within twice the kernel scale (at the last step): how
  /// well two candidate poses fit, compared.
  std::size_t inliers = 0;
  Degeneracy degeneracy;
  /// Translation block of the Hessian (without priors) over the sum of
  /// weights: u^T I u is the mean squared residual change for 1 m along u.
  Eigen::Matrix3d translation_information = Eigen::Matrix3d::Zero();
  /// Fewer than min_correspondences matches: the pose is the initial guess.
  bool failed = false;
};

/// Registers `source` (sensor frame) to `map` starting from `initial`.
/// Correspondences farther than `max_correspondence_distance` are ignored;
/// `kernel_scale` is the Geman-McClure scale of the residual [m].
RegistrationResult register_scan(const std::vector<Eigen::Vector3d>& source, const LocalMap& map,
                                 const Eigen::Isometry3d& initial,
                                 double max_correspondence_distance, double kernel_scale,
                                 const RegistrationConfig& config = {},
                                 const RegistrationPriors& priors = {});

}  // namespace munes::odometry
