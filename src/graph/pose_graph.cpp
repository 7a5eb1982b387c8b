#include "munes/graph/pose_graph.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace munes::graph {
namespace {

Matrix6d sqrt_of(const Matrix6d& information) {
  // Upper factor U with U^T U = information, so that |U r|^2 = r^T I r.
  const Eigen::LLT<Matrix6d> llt(information);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("pose graph: an information matrix is not positive definite");
  return llt.matrixU();
}

// SE(3) error of an estimate against a measurement, both as pose of j in i's
// frame: 2 * vec(dq) (small angles, rad) and the translation difference [m].
template <typename T>
void pose_error(const Eigen::Quaternion<T>& q_est, const Eigen::Matrix<T, 3, 1>& t_est,
                const Eigen::Quaterniond& q_meas, const Eigen::Vector3d& t_meas,
                const Matrix6d& sqrt_information, T* residuals) {
  const Eigen::Quaternion<T> dq = q_meas.template cast<T>().conjugate() * q_est;
  Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residuals);
  r.template head<3>() = T(2.0) * dq.vec();
  r.template tail<3>() = t_est - t_meas.template cast<T>();
  r.applyOnTheLeft(sqrt_information.template cast<T>());
}

struct RelativeError {
  Eigen::Quaterniond q;
  Eigen::Vector3d t;
  Matrix6d sqrt_information;
  template <typename T>
  bool operator()(const T* qi, const T* ti, const T* qj, const T* tj, T* residuals) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Qi(qi), Qj(qj);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> Ti(ti), Tj(tj);
    const Eigen::Quaternion<T> Qi_inv = Qi.conjugate();
    pose_error<T>(Qi_inv * Qj, Qi_inv * (Tj - Ti), q, t, sqrt_information, residuals);
    return true;
  }
};

struct PriorError {
  Eigen::Quaterniond q;
  Eigen::Vector3d t;
  Matrix6d sqrt_information;
  template <typename T>
  bool operator()(const T* qi, const T* ti, T* residuals) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Qi(qi);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> Ti(ti);
    pose_error<T>(Qi, Ti, q, t, sqrt_information, residuals);
    return true;
  }
};

struct OnFloorError {
  double height, sigma;
  template <typename T>
  bool operator()(const T* ti, const T* floor, T* residual) const {
    residual[0] = (ti[2] - T(height) - floor[0]) / T(sigma);
    return true;
  }
};

struct DifferenceError {
  double dz, sigma;
  template <typename T>
  bool operator()(const T* ti, const T* tj, T* residual) const {
    residual[0] = (tj[2] - ti[2] - T(dz)) / T(sigma);
    return true;
  }
};

struct AbsoluteError {
  double z, sigma;
  template <typename T>
  bool operator()(const T* ti, T* residual) const {
    residual[0] = (ti[2] - T(z)) / T(sigma);
    return true;
  }
};

double scalar(double v) { return v; }
template <typename J>
double scalar(const J& jet) {
  return jet.a;
}

struct HeadingError {
  double yaw, sigma;
  template <typename T>
  bool operator()(const T* q, T* residual) const {
    using std::atan2;
    // x y z w: the yaw of the rotated x axis.
    const T heading =
        atan2(T(2) * (q[3] * q[2] + q[0] * q[1]), T(1) - T(2) * (q[1] * q[1] + q[2] * q[2]));
    T d = heading - T(yaw);
    d -= T(2 * M_PI * std::round(scalar(d) / (2 * M_PI)));  // the turn, a constant
    residual[0] = d / T(sigma);
    return true;
  }
};

void check_sigma(double sigma) {
  if (!(sigma > 0) || !std::isfinite(sigma))
    throw std::invalid_argument("pose graph: a sigma must be positive and finite");
}

}  // namespace

void PoseGraph::check_node(std::size_t i) const {
  if (i >= nodes_.size()) throw std::out_of_range("pose graph: no node " + std::to_string(i));
}

std::size_t PoseGraph::add_node(double stamp, const Eigen::Isometry3d& initial) {
  Node n;
  n.stamp = stamp;
  const Eigen::Quaterniond q(initial.linear());
  Eigen::Map<Eigen::Quaterniond>(n.q) = q.normalized();
  Eigen::Map<Eigen::Vector3d>(n.t) = initial.translation();
  nodes_.push_back(n);
  return nodes_.size() - 1;
}

std::size_t PoseGraph::add_floor(double initial_altitude_m) {
  floors_.push_back(initial_altitude_m);
  return floors_.size() - 1;
}

void PoseGraph::add_relative(std::size_t i, std::size_t j, const Eigen::Isometry3d& T_ij,
                             const Matrix6d& information) {
  check_node(i), check_node(j);
  relative_.push_back({i, j, Eigen::Quaterniond(T_ij.linear()).normalized(), T_ij.translation(),
                       sqrt_of(information)});
  ++counts_.relative;
}

void PoseGraph::add_loop(std::size_t i, std::size_t j, const Eigen::Isometry3d& T_ij,
                         const Matrix6d& information) {
  check_node(i), check_node(j);
  relative_.push_back({i, j, Eigen::Quaterniond(T_ij.linear()).normalized(), T_ij.translation(),
                       sqrt_of(information), true});
  ++counts_.loop;
}

void PoseGraph::add_prior(std::size_t i, const Eigen::Isometry3d& pose,
                          const Matrix6d& information) {
  check_node(i);
  priors_.push_back({i, Eigen::Quaterniond(pose.linear()).normalized(), pose.translation(),
                     sqrt_of(information)});
  ++counts_.prior;
}

void PoseGraph::add_on_floor(std::size_t i, std::size_t floor, double sensor_height_m,
                             double sigma_m, bool robust) {
  check_node(i), check_sigma(sigma_m);
  if (floor >= floors_.size()) throw std::out_of_range("pose graph: no floor variable");
  on_floor_.push_back({i, floor, sensor_height_m, sigma_m, robust});
  ++counts_.on_floor;
}

void PoseGraph::add_altitude_difference(std::size_t i, std::size_t j, double dz_m, double sigma_m) {
  check_node(i), check_node(j), check_sigma(sigma_m);
  differences_.push_back({i, j, dz_m, sigma_m});
  ++counts_.altitude_difference;
}

void PoseGraph::add_altitude(std::size_t i, double z_m, double sigma_m) {
  check_node(i), check_sigma(sigma_m);
  absolute_.push_back({i, z_m, sigma_m});
  ++counts_.altitude;
}

void PoseGraph::add_heading(std::size_t i, double yaw_rad, double sigma_rad) {
  check_node(i), check_sigma(sigma_rad);
  if (!std::isfinite(yaw_rad)) throw std::invalid_argument("pose graph: a heading must be finite");
  headings_.push_back({i, yaw_rad, sigma_rad});
  ++counts_.heading;
}

OptimizeReport PoseGraph::optimize(int max_iterations) {
  // The problem is built anew from the stored factors: nodes may have been
  // added since the last call, and no factor is ever added twice.
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::EigenQuaternionManifold quaternion;
  for (Node& n : nodes_) {
    problem.AddParameterBlock(n.q, 4, &quaternion);
    problem.AddParameterBlock(n.t, 3);
  }
  for (double& f : floors_) problem.AddParameterBlock(&f, 1);
  for (const Relative& r : relative_)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativeError, 6, 4, 3, 4, 3>(
                                 new RelativeError{r.q, r.t, r.sqrt_information}),
                             r.robust ? new ceres::CauchyLoss(3.0) : nullptr, nodes_[r.i].q,
                             nodes_[r.i].t, nodes_[r.j].q, nodes_[r.j].t);
  for (const Prior& p : priors_)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorError, 6, 4, 3>(
                                 new PriorError{p.q, p.t, p.sqrt_information}),
                             nullptr, nodes_[p.i].q, nodes_[p.i].t);
  for (const OnFloor& o : on_floor_)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<OnFloorError, 1, 3, 1>(new OnFloorError{o.height, o.sigma}),
        o.robust ? new ceres::HuberLoss(2.0) : nullptr, nodes_[o.i].t, &floors_[o.floor]);
  for (const Difference& d : differences_)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DifferenceError, 1, 3, 3>(
                                 new DifferenceError{d.dz, d.sigma}),
                             nullptr, nodes_[d.i].t, nodes_[d.j].t);
  for (const Absolute& a : absolute_)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<AbsoluteError, 1, 3>(new AbsoluteError{a.z, a.sigma}),
        nullptr, nodes_[a.i].t);

  for (const Heading& h : headings_)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<HeadingError, 1, 4>(new HeadingError{h.yaw, h.sigma}),
        new ceres::HuberLoss(2.0), nodes_[h.i].q);

  ceres::Solver::Options options;
  options.max_num_iterations = max_iterations;
  // Ceres' default tolerances (1e-6 relative) stop centimetres short on graphs
  // whose factors span metres; the iteration cap bounds the cost instead.
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE))
    options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  OptimizeReport report;
  report.iterations = static_cast<int>(summary.iterations.size());
  report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  return report;
}

Eigen::Isometry3d PoseGraph::pose(std::size_t i) const {
  check_node(i);
  const Node& n = nodes_[i];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Map<const Eigen::Quaterniond>(n.q).normalized().toRotationMatrix();
  T.translation() = Eigen::Map<const Eigen::Vector3d>(n.t);
  return T;
}

std::vector<Eigen::Isometry3d> corrected_poses(
    const std::vector<double>& scan_stamps, const std::vector<Eigen::Isometry3d>& scan_odometry,
    const std::vector<double>& keyframe_stamps,
    const std::vector<Eigen::Isometry3d>& keyframe_odometry,
    const std::vector<Eigen::Isometry3d>& keyframe_optimised) {
  const std::size_t k = keyframe_stamps.size();
  if (keyframe_odometry.size() != k || keyframe_optimised.size() != k ||
      scan_stamps.size() != scan_odometry.size())
    throw std::invalid_argument("corrected_poses: sizes differ");
  if (k == 0) return scan_odometry;
  std::vector<Eigen::Isometry3d> correction(k);
  for (std::size_t i = 0; i < k; ++i)
    correction[i] = keyframe_optimised[i] * keyframe_odometry[i].inverse();
  std::vector<Eigen::Isometry3d> out(scan_stamps.size());
  for (std::size_t s = 0; s < scan_stamps.size(); ++s) {
    const auto next = static_cast<std::size_t>(
        std::lower_bound(keyframe_stamps.begin(), keyframe_stamps.end(), scan_stamps[s]) -
        keyframe_stamps.begin());
    Eigen::Isometry3d c;
    if (next == 0) {
      c = correction.front();
    } else if (next == k) {
      c = correction.back();
    } else {
      const double t0 = keyframe_stamps[next - 1], t1 = keyframe_stamps[next];
      const double a = t1 > t0 ? (scan_stamps[s] - t0) / (t1 - t0) : 0.0;
      const Eigen::Quaterniond q0(correction[next - 1].linear()), q1(correction[next].linear());
      c = Eigen::Isometry3d::Identity();
      c.linear() = q0.slerp(a, q1).toRotationMatrix();
      c.translation() =
          (1 - a) * correction[next - 1].translation() + a * correction[next].translation();
    }
    out[s] = c * scan_odometry[s];
  }
  return out;
}

}  // namespace munes::graph
