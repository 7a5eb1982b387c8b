#pragma once
// Scan Context (Kim and Kim, IROS 2018), our implementation: a keyframe's
// surroundings as a polar grid round the sensor, each cell holding the
// highest return in it, so that a place seen again from the same spot
// gives the same grid up to a rotation (a column shift). Indoors the grid
// is 20 m across at most; the walls' layout decides the pattern.
#include <Eigen/Core>
#include <vector>

namespace munes::loop {

struct ScanContextConfig {
  int rings = 20;              ///< radial bins (paper)
  int sectors = 60;            ///< azimuth bins, 6 deg each (paper)
  double max_radius_m = 20.0;  ///< indoors: a building's rooms and corridors (paper)
  /// Sectors either side of the sector key's alignment searched with the
  /// full column-shift distance (a key aligns to a sector or two).
  int shift_search = 3;
  bool operator==(const ScanContextConfig&) const = default;
};

/// A point in the keyframe's levelled sensor frame (z up, x the sensor's
/// heading) [m].
using LevelPoint = Eigen::Vector3f;

struct ScanContext {
  /// rings x sectors: per cell, the highest return's height above the floor
  /// under the sensor [m]; 0 where the cell holds no return. Height above
  /// the floor rather than the sensor keeps every cell positive, so an empty
  /// cell and a low one differ.
  Eigen::MatrixXf cells;
  /// Per ring, the share of its sectors that hold a return: invariant to
  /// the heading, the look-up key.
  Eigen::VectorXf ring_key;
  /// Per sector, the mean of its cells: aligns two grids before the full
  /// comparison.
  Eigen::VectorXf sector_key;
  /// `cells` with each column scaled to unit length (empty columns 0): the
  /// column-shift distance is then dot products alone.
  Eigen::MatrixXf unit_columns;
  Eigen::Matrix<bool, 1, Eigen::Dynamic> occupied;  ///< per sector: any return
};

/// The grid of `points`; `floor_below_m` is the floor's depth below the
/// sensor (points below the floor are not counted).
ScanContext make_scan_context(const std::vector<LevelPoint>& points, double floor_below_m,
                              const ScanContextConfig& config = {});

struct ContextMatch {
  /// 1 - mean cosine similarity of the columns both grids hold, 0 (same)
  /// to 1; 1 when no column is shared.
  double distance = 1.0;
  /// `candidate`'s columns shifted by this many sectors match the query's:
  /// the query's heading is the candidate's plus shift * 360 / sectors deg.
  int shift = 0;
};

/// The column-shift distance of Scan Context, searched around the shift
/// that aligns the sector keys best.
ContextMatch compare(const ScanContext& query, const ScanContext& candidate,
                     const ScanContextConfig& config = {});

/// The yaw of `shift` [rad], in (-pi, pi].
double shift_yaw(int shift, const ScanContextConfig& config = {});

}  // namespace munes::loop
