#include "munes/sim/raycast.hpp"

#include <embree3/rtcore.h>

#include <limits>
#include <stdexcept>

namespace munes::sim {

void DynamicBoxes::finish() {
  if (boxes.empty()) return;
  bounds.lo = boxes.front().lo;
  bounds.hi = boxes.front().hi;
  for (const Box& b : boxes) {
    bounds.lo = bounds.lo.cwiseMin(b.lo);
    bounds.hi = bounds.hi.cwiseMax(b.hi);
  }
}

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<float> reflectivity;  // per box
};

RayCaster::RayCaster(const std::vector<Box>& solids) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("threads=1");  // we parallelise over rays ourselves
  if (!impl_->device) throw std::runtime_error("embree: cannot create device");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), solids.size() * 8));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), solids.size() * 12));
  // 12 triangles per box; faces listed by corner bits (x, y, z).
  static const unsigned faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                        {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                        {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (size_t b = 0; b < solids.size(); ++b) {
    const Box& box = solids[b];
    for (unsigned c = 0; c < 8; ++c) {
      v[(b * 8 + c) * 3 + 0] = static_cast<float>((c & 1) ? box.hi.x() : box.lo.x());
      v[(b * 8 + c) * 3 + 1] = static_cast<float>((c & 2) ? box.hi.y() : box.lo.y());
      v[(b * 8 + c) * 3 + 2] = static_cast<float>((c & 4) ? box.hi.z() : box.lo.z());
    }
    for (int f = 0; f < 12; ++f)
      for (int k = 0; k < 3; ++k)
        idx[(b * 12 + f) * 3 + k] = static_cast<unsigned>(b * 8 + faces[f][k]);
    impl_->reflectivity.push_back(box.reflectivity);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
}

RayCaster::~RayCaster() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

bool RayCaster::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
                     RayHit* hit, const DynamicBoxes* dynamic) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(dir.x());
  rh.ray.dir_y = static_cast<float>(dir.y());
  rh.ray.dir_z = static_cast<float>(dir.z());
  rh.ray.tnear = 1e-4f;
  rh.ray.tfar = static_cast<float>(t_max);
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  bool found = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  double best = found ? rh.ray.tfar : t_max;
  if (found && hit) {
    hit->distance = best;
    hit->normal = Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
    hit->reflectivity = impl_->reflectivity[rh.hit.primID / 12];
  }
  if (dynamic && !dynamic->empty()) {
    const Eigen::Vector3d inv = dir.cwiseInverse();
    if (intersect_ray_box(origin, inv, dynamic->bounds, 0.0, best, nullptr) >= 0 ||
        dynamic->bounds.contains(origin)) {
      for (const Box& b : dynamic->boxes) {
        Eigen::Vector3d n;
        const double t = intersect_ray_box(origin, inv, b, 1e-4, best, &n);
        if (t >= 0 && t < best) {
          best = t;
          found = true;
          if (hit) {
            hit->distance = t;
            hit->normal = n;
            hit->reflectivity = b.reflectivity;
          }
        }
      }
    }
  }
  return found;
}

}  // namespace munes::sim
