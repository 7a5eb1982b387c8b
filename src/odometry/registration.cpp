#include "munes/odometry/registration.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <atomic>
#include <cmath>

#include "munes/odometry/voxel_index.hpp"

namespace munes::odometry {

namespace {

/// Normal equations of one Gauss-Newton step, summed over correspondences.
struct NormalEquations {
  Matrix6d hessian = Matrix6d::Zero();
  Vector6d gradient = Vector6d::Zero();
  double weight_sum = 0;
  double weighted_squares = 0;  ///< sum w r^2
  double lever_squares = 0;     ///< sum w |p - sensor|^2
  /// The upright-surfaces term (UprightSurfacesPrior), rotation block,
  /// weighted: its part of `hessian` and `gradient` after add_priors().
  Eigen::Matrix3d upright_hessian = Eigen::Matrix3d::Zero();
  Eigen::Vector3d upright_gradient = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  std::size_t inliers = 0;  ///< |r| within twice the kernel scale

  NormalEquations& operator+=(const NormalEquations& o) {
    hessian += o.hessian;
    gradient += o.gradient;
    weight_sum += o.weight_sum;
    weighted_squares += o.weighted_squares;
    lever_squares += o.lever_squares;
    count += o.count;
    inliers += o.inliers;
    return *this;
  }
};

/// A source point and the map plane it was matched to.
struct Correspondence {
  Eigen::Vector3d source;
  PlaneMatch plane;
  int upright_group = -1;  ///< upright surface it lies on (UprightSurfacesPrior), or -1
};

/// -[n]x: theta x n = -[n]x theta, how a small rotation theta moves the
/// direction n (the level prior and the upright-surfaces term both need it).
Eigen::Matrix3d minus_cross_matrix(const Eigen::Vector3d& n) {
  Eigen::Matrix3d m;
  m << 0, n.z(), -n.y(), -n.z(), 0, n.x(), n.y(), -n.x(), 0;
  return m;
}

/// Sums over one upright group's points (sensor origin, world axes).
struct UprightGroup {
  bool level = true;  ///< a level surface; else a plumb one
  std::size_t count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d squares = Eigen::Matrix3d::Zero();
};

std::int64_t upright_bin(double v, double side) {
  return static_cast<std::int64_t>(std::floor(v / side)) & 0xFFFFF;
}

/// A wall's facing bin, upright_bin(atan2(y, x) + pi, width), mostly without
/// std::atan2 (half the grouping's time, every outer iteration): a
/// polynomial atan, within 2.1e-4 rad (checked on [0, 1] in 2e8 steps),
/// gives the same bin for a facing more than 1e-3 rad from a bin's border,
/// and std::atan2 gives it nearer (some 0.4 % of walls at 12 bins), or for
/// a zero or NaN (every comparison false).
std::int64_t facing_bin(double y, double x, double width) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double a = std::min(ax, ay) / std::max(ax, ay), s = a * a;
  double angle = a + a * s * (-0.327622764 + s * (0.15931422 - 0.0464964749 * s));
  if (ay > ax) angle = M_PI_2 - angle;
  if (x < 0) angle = M_PI - angle;
  if (y < 0) angle = -angle;
  const double q = (angle + M_PI) / width, f = q - std::floor(q);
  constexpr double kMargin = 1e-3;  // rad
  if (f * width > kMargin && (1 - f) * width > kMargin)
    return static_cast<std::int64_t>(std::floor(q)) & 0xFFFFF;
  return upright_bin(std::atan2(y, x) + M_PI, width);
}

/// Groups the matches on near-level and near-plumb map planes by surface:
/// the cell of the matched point and the plane's height (level) or facing
/// (plumb), taken at the point's foot on the plane, so a group does not cut
/// off the point's noise across it. Returns the groups, empty, numbered in
/// the order the matches first reach them. This ran every outer iteration on
/// some 4,000 matches with a std::unordered_map (a node allocated a group, a
/// 64-bit division a look-up); `ids`, the flat table of the voxel index,
/// kept by the caller across iterations, numbers the groups the same.
std::vector<UprightGroup> assign_upright_groups(std::vector<Correspondence>& matches,
                                                const Eigen::Isometry3d& pose,
                                                const UprightSurfacesPrior& prior,
                                                VoxelIndex& ids) {
  std::vector<UprightGroup> groups;
  if (!prior.active()) return groups;
  const double min_level_nz = std::cos(prior.max_tilt), max_plumb_nz = std::sin(prior.max_tilt);
  ids.clear();
  for (Correspondence& c : matches) {
    const Eigen::Vector3d& n = c.plane.normal;
    const bool level = std::abs(n.z()) >= min_level_nz;
    if (level ? prior.level_weight <= 0 : std::abs(n.z()) > max_plumb_nz || prior.plumb_weight <= 0)
      continue;
    // The point's foot on the plane: a cell border along a wall would
    // otherwise split its points by their own noise across it, and each
    // half would lean less than the wall (towards the pose's tilt).
    const Eigen::Vector3d q = pose * c.source;
    const Eigen::Vector3d p = q - (n.dot(q) - c.plane.offset) * n;
    // Level: the plane's height; plumb: its facing.
    const std::int64_t third = level ? upright_bin(p.z(), prior.height_bin)
                                     : facing_bin(n.y(), n.x(), 2 * M_PI / prior.facing_bins);
    const std::int64_t key = (upright_bin(p.x(), prior.cell) << 42) |
                             (upright_bin(p.y(), prior.cell) << 22) | (third << 2) |
                             (level ? 1 : 0);
    // 62 bits: never the table's empty key.
    bool added = false;
    const std::uint32_t id = ids.insert(static_cast<std::uint64_t>(key),
                                        static_cast<std::uint32_t>(groups.size()), &added);
    if (added) groups.push_back({level});
    c.upright_group = static_cast<int>(id);
  }
  return groups;
}

/// The map planes the source points were matched to, kept across the outer
/// rounds of one registration with where each point was when it was
/// searched for: a point that has moved less than `reuse_distance` since
/// keeps its plane (its nearest map point can only have changed to one
/// within twice that distance of it, nearly always on the same surface), and
/// only the others are searched again.
struct MatchCache {
  std::vector<Eigen::Vector3d> searched_at;  ///< world position at the last search
  std::vector<PlaneMatch> planes;
  std::vector<char> found;
  std::vector<char> matched;  ///< this round's, kept for its memory
};

/// Fills `out` with the matched points. `out` and the cache are kept across
/// rounds: a fresh 300 kB buffer a round had its pages faulted in again.
void find_correspondences(const std::vector<Eigen::Vector3d>& source, const LocalMap& map,
                          const Eigen::Isometry3d& pose, double max_distance, double reuse_distance,
                          MatchCache& cache, std::size_t* searches,
                          std::vector<Correspondence>& out) {
  const Eigen::Vector3d sensor = pose.translation();
  const double reuse2 = reuse_distance * reuse_distance;
  // Empty before a registration's first round: every point is searched.
  const bool first_round = cache.searched_at.empty();
  if (first_round) {
    cache.searched_at.resize(source.size());
    cache.planes.resize(source.size());
    cache.found.resize(source.size());
  }
  std::vector<char>& matched = cache.matched;
  matched.assign(source.size(), 0);
  std::atomic<std::size_t> searched{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, source.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::size_t n = 0;
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        const Eigen::Vector3d p = pose * source[i];
                        if (first_round || (p - cache.searched_at[i]).squaredNorm() > reuse2) {
                          cache.searched_at[i] = p;
                          cache.found[i] = map.match(p, max_distance, sensor, &cache.planes[i]);
                          ++n;
                        }
                        const PlaneMatch& plane = cache.planes[i];
                        matched[i] = cache.found[i] &&
                                     std::abs(plane.normal.dot(p) - plane.offset) <= max_distance;
                      }
                      searched += n;
                    });
  *searches += searched;
  out.clear();
  for (std::size_t i = 0; i < source.size(); ++i)
    if (matched[i]) out.push_back({source[i], cache.planes[i]});
}

/// The upright-surfaces term: each group's points q_i (q = p - sensor) about
/// their mean c, residual r_i = n . (q_i - c) for the group's upright normal
/// n (the vertical, or the horizontal facing that fits best). A rotation
/// increment theta moves q by theta x q, so d r_i / d theta = (q_i - c) x n =
/// B (q_i - c) with B = -[n]x; summed over a group with scatter S,
/// H = B S B^T and g = B S n. Only roll and pitch are kept (yaw is the map's).
void add_upright_groups(const std::vector<UprightGroup>& groups, const UprightSurfacesPrior& prior,
                        NormalEquations& eq) {
  for (const UprightGroup& g : groups) {
    if (g.count < prior.min_points) continue;
    const Eigen::Vector3d mean = g.sum / static_cast<double>(g.count);
    const Eigen::Matrix3d scatter = g.squares - g.sum * mean.transpose();
    Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
    if (!g.level) {
      // The facing across which the points spread least.
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter.topLeftCorner<2, 2>());
      n << eig.eigenvectors().col(0), 0;
    }
    const double max_rms = g.level ? prior.max_level_rms : prior.max_plumb_rms;
    if (n.dot(scatter * n) > max_rms * max_rms * static_cast<double>(g.count)) continue;
    const Eigen::Matrix3d B = minus_cross_matrix(n);
    Eigen::Matrix3d H = B * scatter * B.transpose();
    Eigen::Vector3d grad = B * (scatter * n);
    H.row(2).setZero();
    H.col(2).setZero();
    grad(2) = 0;
    const double weight = g.level ? prior.level_weight : prior.plumb_weight;
    eq.upright_hessian.noalias() += weight * H;
    eq.upright_gradient.noalias() += weight * grad;
  }
}

/// `empty_groups` come from assign_upright_groups() and are summed here in
/// `groups`, a buffer the caller keeps across calls (no allocation a step).
NormalEquations build_normal_equations(const std::vector<Correspondence>& matches,
                                       const Eigen::Isometry3d& pose, double kernel_scale,
                                       const std::vector<UprightGroup>& empty_groups,
                                       std::vector<UprightGroup>& groups,
                                       const UprightSurfacesPrior& upright) {
  groups = empty_groups;
  const Eigen::Vector3d sensor = pose.translation();
  const double k2 = kernel_scale * kernel_scale;
  NormalEquations eq;
  for (const Correspondence& c : matches) {
    const Eigen::Vector3d p = pose * c.source;
    const double r = c.plane.normal.dot(p) - c.plane.offset;
    // d r / d [t; theta] for p' = sensor + dt + (I + [theta]x)(p - sensor).
    const Eigen::Vector3d lever = p - sensor;
    Vector6d J;
    J << c.plane.normal, lever.cross(c.plane.normal);
    // Geman-McClure rho(r) = k^2 r^2 / (2 (k^2 + r^2)): IRLS weight rho'(r) / r, scaled to 1 at 0.
    const double w = k2 * k2 / ((k2 + r * r) * (k2 + r * r));
    eq.hessian.noalias() += w * J * J.transpose();
    eq.gradient.noalias() += w * r * J;
    eq.weight_sum += w;
    eq.weighted_squares += w * r * r;
    eq.lever_squares += w * lever.squaredNorm();
    ++eq.count;
    eq.inliers += r * r <= 4 * k2;
    // Unweighted: the kernel's weight depends on the point's noise across
    // the map's plane, and where the map leans the weights would pick the
    // points whose noise leans the group with it (a 2 deg map held a scan
    // at -1 deg instead of 0).
    if (c.upright_group >= 0) {
      UprightGroup& g = groups[c.upright_group];
      ++g.count;
      g.sum.noalias() += lever;
      g.squares.noalias() += lever * lever.transpose();
    }
  }
  if (!groups.empty()) add_upright_groups(groups, upright, eq);
  return eq;
}

Eigen::Isometry3d apply_increment(const Eigen::Isometry3d& pose, const Vector6d& x) {
  Eigen::Isometry3d out = pose;
  const Eigen::Vector3d theta = x.tail<3>();
  const double angle = theta.norm();
  const Eigen::Matrix3d dR = angle > 0 ? Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix()
                                       : Eigen::Matrix3d::Identity();
  out.linear() = dR * pose.linear();
  out.translation() = pose.translation() + x.head<3>();
  // Re-orthonormalise: many small products drift off SO(3).
  out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
  return out;
}

/// Residual: the horizontal components of the floor normal in the world,
/// n = R n_s; a rotation increment theta (world frame) changes it by
/// theta x n = -[n]x theta.
void add_level_prior(const LevelPrior& level, const Eigen::Isometry3d& pose, double weight,
                     NormalEquations& eq) {
  const Eigen::Vector3d n = pose.linear() * level.normal;
  const Eigen::Matrix<double, 2, 3> J = minus_cross_matrix(n).topRows<2>();
  const Eigen::Vector2d r(n.x(), n.y());
  eq.hessian.bottomRightCorner<3, 3>().noalias() += weight * J.transpose() * J;
  eq.gradient.tail<3>().noalias() += weight * J.transpose() * r;
}

void add_priors(const RegistrationPriors& priors, const Eigen::Isometry3d& pose, double weight_sum,
                double lever, NormalEquations& eq) {
  const Eigen::Vector3d t = pose.translation();
  const double altitude = priors.altitude.weight * weight_sum;
  eq.hessian(2, 2) += altitude;
  eq.gradient(2) += altitude * (t.z() - priors.altitude.altitude);
  const double position = priors.position.weight * weight_sum;
  eq.hessian.topLeftCorner<3, 3>().diagonal().array() += position;
  eq.gradient.head<3>() += position * (t - priors.position.position);
  if (priors.level.weight > 0)
    add_level_prior(priors.level, pose, priors.level.weight * weight_sum * lever * lever, eq);
  eq.hessian.bottomRightCorner<3, 3>() += eq.upright_hessian;
  eq.gradient.tail<3>() += eq.upright_gradient;
}

}  // namespace

RegistrationResult register_scan(const std::vector<Eigen::Vector3d>& source, const LocalMap& map,
                                 const Eigen::Isometry3d& initial,
                                 double max_correspondence_distance, double kernel_scale,
                                 const RegistrationConfig& config,
                                 const RegistrationPriors& priors) {
  RegistrationResult result;
  result.pose = initial;
  result.source_points = source.size();
  if (source.empty() || map.empty()) {
    result.failed = true;
    return result;
  }
  // Outer loop: match at the current pose; inner loop: Gauss-Newton on the
  // fixed matches (nearly linear, so a few steps suffice), which is far
  // cheaper than searching the map again every step.
  VoxelIndex group_ids;
  std::vector<UprightGroup> group_sums;
  MatchCache match_cache;
  std::vector<Correspondence> matches;
  matches.reserve(source.size());
  for (int outer = 0; outer < config.max_iterations; ++outer) {
    find_correspondences(source, map, result.pose, max_correspondence_distance,
                         config.match_reuse_distance, match_cache, &result.plane_searches, matches);
    const std::vector<UprightGroup> groups =
        assign_upright_groups(matches, result.pose, priors.upright, group_ids);
    result.correspondences = matches.size();
    if (matches.size() < config.min_correspondences) {
      result.failed = true;
      result.pose = initial;
      return result;
    }
    const Eigen::Isometry3d before = result.pose;
    for (int inner = 0; inner < config.inner_iterations; ++inner) {
      NormalEquations eq = build_normal_equations(matches, result.pose, kernel_scale, groups,
                                                  group_sums, priors.upright);
      const double lever = std::sqrt(eq.lever_squares / eq.weight_sum);
      // Degeneracy is the scan's own (what the geometry constrains); the
      // step is solved with the altitude prior added.
      result.degeneracy =
          analyze_degeneracy(eq.hessian, eq.weight_sum, lever, config.degeneracy_threshold)
              .degeneracy;
      result.rms_residual = std::sqrt(eq.weighted_squares / eq.weight_sum);
      result.translation_information = eq.hessian.topLeftCorner<3, 3>() / eq.weight_sum;
      result.inliers = eq.inliers;
      add_priors(priors, result.pose, eq.weight_sum, lever, eq);
      const DegeneracyAnalysis analysis =
          analyze_degeneracy(eq.hessian, eq.weight_sum, lever, config.degeneracy_threshold);
      const Vector6d x = -analysis.constrained_inverse * eq.gradient;
      result.pose = apply_increment(result.pose, x);
      if (x.head<3>().norm() < config.convergence_translation / 10 &&
          x.tail<3>().norm() < config.convergence_rotation / 10)
        break;
    }
    result.iterations = outer + 1;
    const Eigen::Isometry3d change = before.inverse() * result.pose;
    if (change.translation().norm() < config.convergence_translation &&
        Eigen::AngleAxisd(change.linear()).angle() < config.convergence_rotation) {
      result.converged = true;
      break;
    }
  }
  return result;
}

}  // namespace munes::odometry
