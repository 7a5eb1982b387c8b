#include "munes/odometry/local_map.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace munes::odometry {

namespace {

/// Distance along each axis from a point to the near face of the voxel a
/// given number of cells away (0 for the point's own voxel): a voxel whose
/// box is further than a radius holds no point within it.
class VoxelGaps {
 public:
  VoxelGaps(const Eigen::Vector3d& point, const VoxelCoord& home, double inverse_voxel,
            double voxel_size)
      : inside_(point * inverse_voxel - home.cast<double>()), voxel_size_(voxel_size) {}
  double operator()(int axis, int offset) const {
    if (offset == 0) return 0.0;
    const double cells = offset > 0 ? offset - inside_(axis) : inside_(axis) - offset - 1.0;
    return cells * voxel_size_;
  }

 private:
  Eigen::Vector3d inside_;  ///< the point's place in its voxel, in [0, 1)
  double voxel_size_;
};

/// Voxel offsets along one axis, within [lo, hi], in the order of their
/// gap from the point: 0 first, then whichever side is nearer next.
class AxisWalk {
 public:
  AxisWalk(const VoxelGaps& gaps, int axis, int lo, int hi)
      : gaps_(gaps), axis_(axis), lo_(lo), hi_(hi) {}
  bool next() {
    if (started_) {
      const bool below = -below_ >= lo_, above = above_ <= hi_;
      if (!below && !above) return false;
      const double gap_below = below ? gaps_(axis_, -below_) : 0;
      const double gap_above = above ? gaps_(axis_, above_) : 0;
      if (below && (!above || gap_below <= gap_above)) {
        offset_ = -below_++;
        gap_ = gap_below;
      } else {
        offset_ = above_++;
        gap_ = gap_above;
      }
    }
    started_ = true;
    return true;
  }
  int offset() const { return offset_; }
  double gap() const { return gap_; }

 private:
  const VoxelGaps& gaps_;
  int axis_, lo_, hi_;
  bool started_ = false;
  int below_ = 1, above_ = 1;  ///< next offsets on either side
  int offset_ = 0;
  double gap_ = 0;
};

}  // namespace

LocalMap::LocalMap(const LocalMapConfig& config)
    : config_(config), inverse_voxel_(1.0 / config.voxel_size) {}

void LocalMap::clear() {
  voxels_.clear();
  index_.clear();
  points_ = 0;
  last_pruned_at_ = Eigen::Vector3d::Constant(1e300);
}

std::vector<MapPoint> LocalMap::points() const {
  std::vector<MapPoint> out;
  out.reserve(points_);
  for (const Voxel& v : voxels_) out.insert(out.end(), v.points.begin(), v.points.end());
  return out;
}

void LocalMap::update(const std::vector<Eigen::Vector3d>& world_points,
                      const Eigen::Vector3d& sensor_position) {
  const double spacing2 = config_.min_point_spacing * config_.min_point_spacing;
  const auto capacity = static_cast<std::size_t>(config_.max_points_per_voxel);
  const int max_observations = std::min(config_.max_observations, 65535);  // MapPoint's counter
  std::vector<std::uint32_t> touched;
  std::vector<char> is_touched(voxels_.size(), 0);
  for (const Eigen::Vector3d& p : world_points) {
    const VoxelCoord c = voxel_of(p, inverse_voxel_);
    bool inserted = false;
    const std::uint32_t slot =
        index_.insert(pack_voxel(c), static_cast<std::uint32_t>(voxels_.size()), &inserted);
    if (inserted) {
      voxels_.emplace_back();
      voxels_.back().coord = c;
      voxels_.back().points.reserve(capacity);
      is_touched.push_back(0);
    }
    std::vector<MapPoint>& pts = voxels_[slot].points;
    MapPoint* near = nullptr;
    double near2 = spacing2;
    for (MapPoint& q : pts) {
      const double d2 = (q.position - p).squaredNorm();
      if (d2 < near2) {
        near2 = d2;
        near = &q;
      }
    }
    if (near) {
      if (near->observations >= max_observations) continue;
      ++near->observations;
      near->position += (p - near->position) / near->observations;
    } else {
      if (pts.size() >= capacity) continue;
      pts.push_back({p});
      ++points_;
    }
    if (!is_touched[slot]) {
      is_touched[slot] = 1;
      touched.push_back(slot);
    }
  }
  fit_planes(touched, sensor_position);
  drop_far_voxels(sensor_position);
}

void LocalMap::fit_planes(const std::vector<std::uint32_t>& touched,
                          const Eigen::Vector3d& sensor_position) {
  // Every point of a voxel that gained points is refitted if it has no plane
  // yet (early, sparse views leave points without one) or if it has averaged
  // twice as many points as at its last fit.
  tbb::parallel_for(std::size_t{0}, touched.size(), [&](std::size_t i) {
    for (MapPoint& p : voxels_[touched[i]].points) {
      const bool refit = config_.max_observations > 0 && p.observations >= 2 * p.fitted_at;
      if ((!p.has_plane || refit) && p.failed_fits < config_.max_failed_fits) {
        p.has_plane = false;
        p.fitted_at = p.observations;
        fit_plane(p, sensor_position);
        if (!p.has_plane) ++p.failed_fits;
      }
    }
    voxels_[touched[i]].index_planes();
  });
}

void LocalMap::Voxel::index_planes() {
  plane_positions.clear();
  planes.clear();
  for (const MapPoint& p : points)
    if (p.has_plane) {
      plane_positions.push_back(p.position);
      planes.push_back({p.normal, p.offset});
    }
}

void LocalMap::fit_plane(MapPoint& point, const Eigen::Vector3d& sensor_position) const {
  // A small neighbourhood keeps planes next to corners (a lift car is all
  // corners); a twice larger one catches sparse floors between rings; far
  // away, one that grows with the distance spans the rings of a wall.
  const double rms = config_.max_plane_rms;
  if (fit_plane(point, sensor_position, config_.normal_radius, rms)) return;
  const double wide = config_.wide_normal_factor * config_.normal_radius;
  if (config_.wide_normal_factor > 0 && fit_plane(point, sensor_position, wide, rms)) return;
  const double far = config_.far_normal_share * (point.position - sensor_position).norm();
  if (far > std::max(wide, config_.normal_radius))
    fit_plane(point, sensor_position, far, config_.max_far_plane_rms);
}

bool LocalMap::fit_plane(MapPoint& point, const Eigen::Vector3d& sensor_position, double radius,
                         double max_rms) const {
  const double r2 = radius * radius;
  const double spread2 = config_.min_plane_spread * config_.min_plane_spread;
  const int reach = static_cast<int>(std::ceil(radius * inverse_voxel_));
  const VoxelCoord c = voxel_of(point.position, inverse_voxel_);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  int n = 0;
  // Only the voxels whose box comes within the radius (a tenth of the 27 at
  // 0.2 m in 0.5 m voxels); the rest hold no point that would count, so the
  // sums, and the plane, are the same. The margin covers rounding.
  const VoxelGaps gap(point.position, c, inverse_voxel_, config_.voxel_size);
  const double reach2 = r2 * (1 + 1e-9);
  for (int dx = -reach; dx <= reach; ++dx) {
    const double gx = gap(0, dx), gx2 = gx * gx;
    if (gx2 > reach2) continue;
    for (int dy = -reach; dy <= reach; ++dy) {
      const double gy = gap(1, dy), gxy2 = gx2 + gy * gy;
      if (gxy2 > reach2) continue;
      for (int dz = -reach; dz <= reach; ++dz) {
        const double gz = gap(2, dz);
        if (gxy2 + gz * gz > reach2) continue;
        const std::uint32_t slot = index_.find(pack_voxel(c + VoxelCoord(dx, dy, dz)));
        if (slot == VoxelIndex::kNone) continue;
        for (const MapPoint& q : voxels_[slot].points) {
          const Eigen::Vector3d d = q.position - point.position;  // centred: no cancellation
          if (d.squaredNorm() > r2) continue;
          sum += d;
          outer += d * d.transpose();
          ++n;
        }
      }
    }
  }
  if (n < config_.min_normal_neighbors) return false;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d covariance = outer / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(covariance);
  const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
  // A plane: thin across, spread in two directions (not a line of one ring).
  if (!(lambda(1) > 0) || lambda(0) > config_.max_plane_thickness * lambda(1) ||
      lambda(0) > max_rms * max_rms || lambda(1) < 0.05 * lambda(2) || lambda(1) < spread2 * r2)
    return false;
  Eigen::Vector3d normal = eig.eigenvectors().col(0);
  if (normal.dot(sensor_position - point.position) < 0) normal = -normal;
  point.normal = normal;
  point.offset = normal.dot(point.position + mean);
  point.has_plane = true;
  return true;
}

void LocalMap::drop_far_voxels(const Eigen::Vector3d& sensor_position) {
  // Checking every voxel is cheap, rebuilding the index is not: only after
  // the sensor has moved a voxel's size.
  if ((sensor_position - last_pruned_at_).norm() < config_.voxel_size) return;
  last_pruned_at_ = sensor_position;
  const double max2 = config_.max_distance * config_.max_distance;
  const auto far = [&](const Voxel& v) {
    const Eigen::Vector3d centre = (v.coord.cast<double>().array() + 0.5) * config_.voxel_size;
    return (centre - sensor_position).squaredNorm() > max2;
  };
  if (std::none_of(voxels_.begin(), voxels_.end(), far)) return;
  std::vector<Voxel> kept;
  kept.reserve(voxels_.size());
  points_ = 0;
  for (Voxel& v : voxels_)
    if (!far(v)) {
      points_ += v.points.size();
      kept.push_back(std::move(v));
    }
  voxels_ = std::move(kept);
  index_.clear();
  for (std::size_t i = 0; i < voxels_.size(); ++i)
    index_.insert(pack_voxel(voxels_[i].coord), static_cast<std::uint32_t>(i));
}

bool LocalMap::match(const Eigen::Vector3d& query, double max_distance,
                     const Eigen::Vector3d& viewpoint, PlaneMatch* match) const {
  // The nearest point with a plane facing the viewpoint. Voxels are visited
  // nearest first along each axis (the query's own, then the near side,
  // then the far one), so the best distance shrinks early and the search
  // stops at the first voxel whose box is further: most queries look at
  // a few voxels of the up to 27 (this search is most of the odometry's time).
  const double radius = std::min(max_distance, config_.max_match_distance);
  const VoxelCoord home = voxel_of(query, inverse_voxel_);
  const VoxelCoord lo = voxel_of(query - Eigen::Vector3d::Constant(radius), inverse_voxel_) - home;
  const VoxelCoord hi = voxel_of(query + Eigen::Vector3d::Constant(radius), inverse_voxel_) - home;
  const PlaneMatch* best = nullptr;
  double best2 = radius * radius;
  const Eigen::Vector3d view = viewpoint - query;
  const auto search = [&](const VoxelCoord& c) {
    const std::uint32_t slot = index_.find(pack_voxel(c));
    if (slot == VoxelIndex::kNone) return;
    const Voxel& v = voxels_[slot];
    for (std::size_t k = 0; k < v.plane_positions.size(); ++k) {
      const double d2 = (v.plane_positions[k] - query).squaredNorm();
      if (d2 >= best2 || v.planes[k].normal.dot(view) <= 0) continue;
      best2 = d2;
      best = &v.planes[k];
    }
  };
  const VoxelGaps gap(query, home, inverse_voxel_, config_.voxel_size);
  for (AxisWalk x(gap, 0, lo.x(), hi.x()); x.next();) {
    const double gx2 = x.gap() * x.gap();
    if (gx2 >= best2) break;
    for (AxisWalk y(gap, 1, lo.y(), hi.y()); y.next();) {
      const double gxy2 = gx2 + y.gap() * y.gap();
      if (gxy2 >= best2) break;
      for (AxisWalk z(gap, 2, lo.z(), hi.z()); z.next();) {
        if (gxy2 + z.gap() * z.gap() >= best2) break;
        search(home + VoxelCoord(x.offset(), y.offset(), z.offset()));
      }
    }
  }
  if (!best) return false;
  *match = *best;
  return true;
}

}  // namespace munes::odometry
