#pragma once
// The pose graph of a multifloor map: keyframe poses (SE(3)) and floor
// altitudes as variables; odometry, priors and the barometer's knowledge as
// factors. Ceres stays inside the .cpp. Frame: the map frame of the first
// keyframe's prior, z up.
//
// What each kind of altitude factor is for (issue 22's design):
// - on_floor: a floor is flat, so every keyframe on one floor's plateau has
//   one sensor altitude, the floor's own plus the sensor's height: floors stay
//   parallel and revisits consistent without loop closure;
// - altitude_difference: a lift ride's height change, from the barometer's
//   settled plateaus before and after it, between the keyframes either side
//   (the LiDAR is blind in a closed car); added once per ride;
// - altitude: a weak absolute term, only where it helps.
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace munes::graph {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// The share of each translation direction that a registration's normalised
/// information `I` (the mean squared residual change for 1 m along it)
/// constrains, against `floor`: near 1 where the clouds pin it, near 0 along
/// a corridor. Factors weigh their translation by it.
inline Eigen::Matrix3d constrained_share(const Eigen::Matrix3d& I, double floor) {
  return I * (I + floor * Eigen::Matrix3d::Identity()).inverse();
}

/// How many factors of each kind the graph holds.
struct FactorCounts {
  std::size_t relative = 0, prior = 0, on_floor = 0, altitude_difference = 0, altitude = 0;
  std::size_t heading = 0, loop = 0;
};

struct OptimizeReport {
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;
  bool converged = false;
};

class PoseGraph {
 public:
  /// A keyframe at `stamp` [s], starting from `initial` (map frame).
  std::size_t add_node(double stamp, const Eigen::Isometry3d& initial);
  /// A floor's altitude variable [m], the sensor-independent ground z.
  std::size_t add_floor(double initial_altitude_m);

  /// T_ij: node j's pose in node i's frame, as the odometry measured it.
  /// `information` is in (rotation [rad], translation [m]) order, in i's frame;
  /// weak rows for degenerate directions.
  void add_relative(std::size_t i, std::size_t j, const Eigen::Isometry3d& T_ij,
                    const Matrix6d& information);
  /// A loop closure: as add_relative, with a Cauchy kernel beyond 3 sigma
  /// (whitened), so that one wrong loop cannot fold the map.
  void add_loop(std::size_t i, std::size_t j, const Eigen::Isometry3d& T_ij,
                const Matrix6d& information);
  void add_prior(std::size_t i, const Eigen::Isometry3d& pose, const Matrix6d& information);
  /// Node i's sensor stands `sensor_height_m` above floor `floor`'s ground;
  /// `robust`: Huber beyond 2 sigma (a keyframe wrongly taken to be on it).
  void add_on_floor(std::size_t i, std::size_t floor, double sensor_height_m, double sigma_m,
                    bool robust = false);
  /// z_j - z_i = dz_m.
  void add_altitude_difference(std::size_t i, std::size_t j, double dz_m, double sigma_m);
  void add_altitude(std::size_t i, double z_m, double sigma_m);
  /// Node i's heading (the yaw of its x axis) is `yaw_rad`; Huber beyond 2
  /// sigma (the walls around it may not be the building's).
  void add_heading(std::size_t i, double yaw_rad, double sigma_rad);

  /// Levenberg-Marquardt over the whole graph, from the current estimate.
  OptimizeReport optimize(int max_iterations = 50);

  std::size_t nodes() const { return nodes_.size(); }
  double stamp(std::size_t i) const { return nodes_.at(i).stamp; }
  Eigen::Isometry3d pose(std::size_t i) const;
  double floor_altitude(std::size_t floor) const { return floors_.at(floor); }
  const FactorCounts& counts() const { return counts_; }

 private:
  struct Node {
    double stamp = 0;
    double q[4] = {0, 0, 0, 1};  ///< x y z w (Eigen's order)
    double t[3] = {0, 0, 0};
  };
  struct Relative {
    std::size_t i = 0, j = 0;
    Eigen::Quaterniond q;
    Eigen::Vector3d t;
    Matrix6d sqrt_information;
    bool robust = false;
  };
  struct Prior {
    std::size_t i = 0;
    Eigen::Quaterniond q;
    Eigen::Vector3d t;
    Matrix6d sqrt_information;
  };
  struct OnFloor {
    std::size_t i = 0, floor = 0;
    double height = 0, sigma = 0;
    bool robust = false;
  };
  struct Difference {
    std::size_t i = 0, j = 0;
    double dz = 0, sigma = 0;
  };
  struct Absolute {
    std::size_t i = 0;
    double z = 0, sigma = 0;
  };
  struct Heading {
    std::size_t i = 0;
    double yaw = 0, sigma = 0;
  };
  void check_node(std::size_t i) const;

  std::vector<Node> nodes_;
  std::vector<double> floors_;
  std::vector<Relative> relative_;
  std::vector<Prior> priors_;
  std::vector<OnFloor> on_floor_;
  std::vector<Difference> differences_;
  std::vector<Absolute> absolute_;
  std::vector<Heading> headings_;
  FactorCounts counts_;
};

/// Every scan's pose corrected by the keyframes' optimisation: the world-frame
/// correction optimised * odometry^-1 of the keyframes either side of a scan,
/// interpolated in time (slerp and lerp), applied to the scan's odometry pose;
/// before the first and after the last keyframe the nearest one's correction.
/// `keyframe_stamps` sorted; the three keyframe vectors of equal length.
std::vector<Eigen::Isometry3d> corrected_poses(
    const std::vector<double>& scan_stamps, const std::vector<Eigen::Isometry3d>& scan_odometry,
    const std::vector<double>& keyframe_stamps,
    const std::vector<Eigen::Isometry3d>& keyframe_odometry,
    const std::vector<Eigen::Isometry3d>& keyframe_optimised);

}  // namespace munes::graph
