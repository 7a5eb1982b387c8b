#pragma once
// Ray casting against the building: the static solids in an Embree BVH,
// moving parts (elevator cars and doors) as a short list of boxes tested
// directly.
#include <memory>
#include <vector>

#include "munes/sim/geometry.hpp"

namespace munes::sim {

struct RayHit {
  double distance = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  float reflectivity = 0;
};

/// Moving boxes valid at one instant, with their joint bounds for culling.
struct DynamicBoxes {
  std::vector<Box> boxes;
  Box bounds;
  bool empty() const { return boxes.empty(); }
  void finish();  ///< computes bounds
};

class RayCaster {
 public:
  explicit RayCaster(const std::vector<Box>& solids);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Nearest hit along origin + t * dir (dir unit) for t in (0, t_max].
  /// Thread safe.
  bool cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max, RayHit* hit,
            const DynamicBoxes* dynamic = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace munes::sim
