#include "munes/mapping/map_assembly.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <tuple>
#include <unordered_map>

#include "munes/core/voxel_key.hpp"

namespace munes::mapping {

AssembledClouds assemble_clouds(const std::vector<KeyframeRecord>& keyframes,
                                const std::vector<Eigen::Isometry3d>& poses,
                                const std::vector<int>& floor_labels, double voxel_m,
                                int max_ground_ring) {
  std::unordered_map<std::uint64_t, io::MapPoint> map, ground;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    const Eigen::Isometry3d& T = poses[k];
    for (const LocalPoint& p : keyframes[k].points) {
      const Eigen::Vector3d w = T * Eigen::Vector3d(p.x, p.y, p.z);
      const io::MapPoint m{static_cast<float>(w.x()),
                           static_cast<float>(w.y()),
                           static_cast<float>(w.z()),
                           p.intensity,
                           p.ring,
                           floor_labels[k]};
      const std::uint64_t id = voxel_key(w.x(), w.y(), w.z(), voxel_m);
      map.try_emplace(id, m);
      if (p.ring <= max_ground_ring) ground.try_emplace(id, m);
    }
  }
  AssembledClouds out;
  out.map.reserve(map.size());
  out.ground.reserve(ground.size());
  for (const auto& [id, p] : map) out.map.push_back(p);
  for (const auto& [id, p] : ground) out.ground.push_back(p);
  auto by_position = [](const io::MapPoint& a, const io::MapPoint& b) {
    return std::tie(a.z, a.y, a.x) < std::tie(b.z, b.y, b.x);
  };
  std::sort(out.map.begin(), out.map.end(), by_position);  // deterministic files
  std::sort(out.ground.begin(), out.ground.end(), by_position);
  return out;
}

GroundPlane fit_floor_plane(const std::vector<io::MapPoint>& ground, int label, double ground_z,
                            double band_m) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  GroundPlane plane;
  for (const io::MapPoint& p : ground) {
    if (p.floor != label || std::abs(p.z - ground_z) > band_m) continue;
    const Eigen::Vector3d q(p.x, p.y, p.z);
    sum += q, outer += q * q.transpose();
    ++plane.points;
  }
  if (plane.points < 3) return plane;
  const double n = static_cast<double>(plane.points);
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d normal = eig.eigenvectors().col(0);
  plane.tilt_deg = std::acos(std::min(1.0, std::abs(normal.z()))) * 180 / M_PI;
  plane.std_m = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  return plane;
}

}  // namespace munes::mapping
