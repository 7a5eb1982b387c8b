#pragma once
// Occupancy grid of one floor at standing height, inflated by the robot
// radius, with an 8-connected A* and line-of-sight shortcutting. The
// simulator uses it to walk between goals without touching walls.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "munes/sim/geometry.hpp"

namespace munes::sim {

class FloorGrid {
 public:
  FloorGrid(const BuildingSpec& spec, const BuildingGeometry& geometry, int floor,
            double resolution = 0.1, double robot_radius = 0.35);

  bool free(const Eigen::Vector2d& p) const;
  /// Straight segment entirely in free cells.
  bool line_free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// Shortest 8-connected path, shortcut to a few waypoints; nullopt if none.
  std::optional<std::vector<Eigen::Vector2d>> plan(const Eigen::Vector2d& from,
                                                   const Eigen::Vector2d& to) const;
  /// Nearest free cell centre within max_distance.
  std::optional<Eigen::Vector2d> nearest_free(const Eigen::Vector2d& p,
                                              double max_distance = 2.0) const;
  int floor() const { return floor_; }

 private:
  int index(int ix, int iy) const { return iy * nx_ + ix; }
  bool cell_of(const Eigen::Vector2d& p, int& ix, int& iy) const;
  Eigen::Vector2d center(int ix, int iy) const;

  int floor_;
  double res_;
  Eigen::Vector2d origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<unsigned char> occupied_;
};

}  // namespace munes::sim
