#pragma once
// The local map scans are registered to: a voxel hash of points, at most a
// few per voxel, each the mean of the scan points seen near it and each with
// the plane fitted through its neighbourhood.
// Voxels further than `max_distance` from the sensor are forgotten, so the
// map stays small and old drift does not pull on new scans.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "munes/odometry/voxel_index.hpp"

namespace munes::odometry {

struct LocalMapConfig {
  double voxel_size = 0.5;        ///< edge of the local map's voxels [m]
  int max_points_per_voxel = 20;  ///< points a voxel keeps at most (KISS-ICP's default)
  /// Within a voxel [m]: spreads its points; a new point nearer than this
  /// to one is averaged into it (max_observations).
  double min_point_spacing = 0.15;
  double max_distance = 30.0;  ///< voxels further from the sensor are dropped [m]
  /// Neighbourhood of a plane fit [m]: 0.3 spans two steps of a flight, so
  /// the map held slopes through the nosings instead of treads and risers.
  double normal_radius = 0.2;
  /// Where no plane fits at normal_radius, try this many times wider (0: do
  /// not): sparse floors between rings need it.
  double wide_normal_factor = 2.0;
  /// Far away the rings are further apart than the wide neighbourhood (a
  /// VLP-16's 2 deg are 1 m at 30 m): a wall across a long corridor's end
  /// then shows as lines of single rings and never gets a plane, and walking
  /// along the corridor nothing constrains the axis (1.5-2 m lost in 10 m
  /// walked). A point further than wide_normal_factor * normal_radius / this
  /// from the sensor is also fitted at this share of its distance (0: not).
  double far_normal_share = 0.05;
  /// Spread across a far plane [m]: a wall seen head-on shows the 3 cm range
  /// noise (less when oblique), a flight of stairs fitted as one slope 4-5 cm.
  double max_far_plane_rms = 0.035;
  int min_normal_neighbors = 6;       ///< points a plane fit needs at least
  double max_plane_thickness = 0.05;  ///< smallest / middle eigenvalue ratio of a plane
  double max_plane_rms = 0.06;        ///< [m] spread across a plane (3 cm range noise)
  /// Least spread of a plane's points in its second direction, as a share
  /// of the neighbourhood radius (a full disc gives 0.5). One ring's line
  /// on a far floor or wall fits any plane through it: its tilt is noise,
  /// and a scan matched to such "planes" holds still where the geometry
  /// says nothing (in a corridor: 20 m walked, the estimate stood still).
  double min_plane_spread = 0.25;
  /// Cap of the plane look-up's radius [m] (one voxel, as KISS-ICP).
  double max_match_distance = 0.5;
  /// A point is given up on after this many failed plane fits.
  int max_failed_fits = 3;
  /// A new point within min_point_spacing of a map point is averaged into
  /// it, up to this many observations (0: dropped, KISS-ICP's way), and the
  /// point's plane is refitted each time the count doubles. Kept first-come,
  /// each map point carries its one scan's 3 cm range noise (a wall's plane
  /// offsets 9 mm off after 8 views, 1.6 mm averaged). In a stairwell, scans
  /// registered from their true poses to a map built from true poses came
  /// out 2.9 cm rms off in z first-come, 1.7 cm averaged. The mean of the
  /// points of one voxel stays inside it (the look-up's pruning needs that).
  int max_observations = 64;
};

/// A map point and the plane n . x = offset through its neighbourhood; the
/// normal faces the sensor that saw it.
struct MapPoint {
  Eigen::Vector3d position;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double offset = 0;
  bool has_plane = false;
  /// Fits tried without success: a point on an edge or a lone ring's line
  /// never gets a plane, and refitting it each time its voxel gains points
  /// cost a tenth of the odometry's time.
  std::uint8_t failed_fits = 0;
  std::uint16_t observations = 1;  ///< points averaged into `position`
  std::uint16_t fitted_at = 0;     ///< observations at the last plane fit
};

/// The plane a query point is matched to.
struct PlaneMatch {
  Eigen::Vector3d normal;
  double offset = 0;
};

class LocalMap {
 public:
  explicit LocalMap(const LocalMapConfig& config = {});

  /// Adds world points seen from `sensor_position` (voxels that are full or
  /// points too close to one already there are skipped), fits planes for new
  /// points and for older ones that lacked one, and drops far voxels.
  void update(const std::vector<Eigen::Vector3d>& world_points,
              const Eigen::Vector3d& sensor_position);

  /// The plane of the nearest map point within `max_distance` (at most
  /// max_match_distance) whose plane faces `viewpoint`; false when there is none.
  bool match(const Eigen::Vector3d& query, double max_distance, const Eigen::Vector3d& viewpoint,
             PlaneMatch* match) const;

  bool empty() const { return points_ == 0; }
  std::size_t size() const { return points_; }
  std::size_t voxels() const { return voxels_.size(); }
  std::vector<MapPoint> points() const;  ///< a copy, for tests and diagnosis
  /// Calls f(position, normal) for every point that has a plane.
  template <typename F>
  void for_each_plane(F&& f) const {
    for (const Voxel& v : voxels_)
      for (std::size_t i = 0; i < v.planes.size(); ++i) f(v.plane_positions[i], v.planes[i].normal);
  }
  void clear();
  const LocalMapConfig& config() const { return config_; }

 private:
  struct Voxel {
    VoxelCoord coord;
    std::vector<MapPoint> points;
    /// A copy of the points that have a plane, in the order of `points`,
    /// positions apart from planes: match() reads a third of the memory it
    /// would in `points` (most candidates fail on their distance alone).
    /// Rebuilt by fit_planes() for every voxel a scan touched, the only
    /// voxels whose points or planes change.
    std::vector<Eigen::Vector3d> plane_positions;
    std::vector<PlaneMatch> planes;
    void index_planes();
  };
  void fit_planes(const std::vector<std::uint32_t>& touched,
                  const Eigen::Vector3d& sensor_position);
  void fit_plane(MapPoint& point, const Eigen::Vector3d& sensor_position) const;
  bool fit_plane(MapPoint& point, const Eigen::Vector3d& sensor_position, double radius,
                 double max_rms) const;
  void drop_far_voxels(const Eigen::Vector3d& sensor_position);

  LocalMapConfig config_;
  double inverse_voxel_;
  std::vector<Voxel> voxels_;
  VoxelIndex index_;
  std::size_t points_ = 0;
  Eigen::Vector3d last_pruned_at_ = Eigen::Vector3d::Constant(1e300);
};

}  // namespace munes::odometry
