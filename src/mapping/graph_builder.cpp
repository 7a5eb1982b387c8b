#include "munes/mapping/graph_builder.hpp"

#include <algorithm>
#include <cmath>

#include "munes/core/statistics.hpp"
#include "munes/loop/loop_detector.hpp"
#include "munes/mapping/wall_direction.hpp"

namespace munes::mapping {
namespace {

bool overlaps(double a0, double a1, double b0, double b1) { return a0 <= b1 && b0 <= a1; }

// The building's wall direction from the first keyframes that saw one (the
// odometry has drifted least there), then each keyframe's heading error as
// its walls' turn from that direction.
void add_wall_headings(graph::PoseGraph& g, const std::vector<KeyframeRecord>& keyframes,
                       const GraphConfig& c, const Eigen::Isometry3d& origin) {
  double s = 0, co = 0;
  int n = 0;
  for (const KeyframeRecord& k : keyframes) {
    if (n >= c.heading_reference_keyframes) break;
    if (std::isnan(k.wall_angle)) continue;
    s += std::sin(4 * k.wall_angle), co += std::cos(4 * k.wall_angle);
    ++n;
  }
  if (n == 0) return;
  const double reference = std::atan2(s, co) / 4;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    if (std::isnan(keyframes[k].wall_angle)) continue;
    const double error = quarter_turn_difference(keyframes[k].wall_angle, reference);
    if (std::abs(error) > c.heading_gate_rad) continue;
    g.add_heading(k, yaw_of(origin * keyframes[k].odometry) - error, c.heading_sigma_rad);
  }
}

}  // namespace

std::vector<KeyframePlace> place_keyframes(const std::vector<KeyframeRecord>& keyframes,
                                           const baro::FloorTrack& track, double guard_s) {
  std::vector<KeyframePlace> out(keyframes.size());
  const auto& tr = track.transitions;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    const double t = keyframes[k].stamp;
    KeyframePlace& p = out[k];
    p.floor = track.start_floor;
    for (std::size_t i = 0; i < tr.size(); ++i) {
      if (t > tr[i].t_end + guard_s) {
        p.floor = tr[i].to_floor;
        continue;
      }
      if (t >= tr[i].t_start - guard_s) {
        p.on_floor = false;
        p.floor = tr[i].from_floor;
      }
      break;
    }
  }
  return out;
}

LoopFloorLabels loop_floor_labels(const std::vector<KeyframeRecord>& keyframes,
                                  const std::vector<KeyframePlace>& places,
                                  const baro::FloorTrack& track,
                                  const std::vector<Eigen::Isometry3d>& poses,
                                  const std::map<int, double>& floor_level, double sensor_height_m,
                                  double guard_s) {
  constexpr double kOnTheFloorM = 0.06;  // risers are 0.15-0.19 m
  LoopFloorLabels out{std::vector<int>(keyframes.size(), loop::kNoFloorLabel),
                      std::vector<bool>(keyframes.size(), false)};
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    if (places[k].on_floor) {
      out.label[k] = places[k].floor;
      continue;
    }
    const double t = keyframes[k].stamp;
    const double feet = poses[k].translation().z() - sensor_height_m;
    for (const baro::Transition& tr : track.transitions) {
      if (t < tr.t_start - guard_s || t > tr.t_end + guard_s) continue;
      if (tr.kind != transit::TransitionKind::kStairs) break;
      for (const int f : {tr.from_floor, tr.to_floor}) {
        const auto z = floor_level.find(f);
        if (z != floor_level.end() && std::abs(feet - z->second) <= kOnTheFloorM)
          out.label[k] = f, out.in_stairwell[k] = true;
      }
      break;
    }
  }
  return out;
}

graph::Matrix6d odometry_information(const std::vector<ScanRecord>& scans,
                                     const KeyframeRecord& from, const KeyframeRecord& to,
                                     bool blind_z, const GraphConfig& c) {
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  int n = 0;
  for (std::size_t s = from.scan + 1; s <= to.scan && s < scans.size(); ++s) {
    blind_z = blind_z || scans[s].enclosed;
    if (scans[s].failed || scans[s].enclosed) continue;
    mean += scans[s].information;
    ++n;
  }
  // No registered scan in between (a held pose): its translation is the
  // prediction's, about as good as one scan of moderate walls.
  mean = n ? Eigen::Matrix3d(mean / n) : Eigen::Matrix3d(0.1 * Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d share = graph::constrained_share(mean, c.information_floor);
  Eigen::Matrix3d world =
      0.5 * (share + share.transpose()) / (c.translation_sigma_m * c.translation_sigma_m);
  // Every direction keeps a little, so that the graph is never singular.
  world += 1e-6 / (c.translation_sigma_m * c.translation_sigma_m) * Eigen::Matrix3d::Identity();
  // z: the odometry's own (its vertical model and altitude prior hold z
  // where the registration alone is weak, on stairs), or none in a car.
  const double z_sigma = blind_z ? c.blind_z_sigma_m : c.z_sigma_m;
  world.row(2).setZero(), world.col(2).setZero();
  world(2, 2) = 1 / (z_sigma * z_sigma);
  const Eigen::Matrix3d R = from.odometry.linear();
  graph::Matrix6d info = graph::Matrix6d::Zero();
  info.topLeftCorner<3, 3>() =
      Eigen::Matrix3d::Identity() / (c.rotation_sigma_rad * c.rotation_sigma_rad);
  info.bottomRightCorner<3, 3>() = R.transpose() * world * R;
  return info;
}

BuiltGraph build_graph(const std::vector<KeyframeRecord>& keyframes,
                       const std::vector<ScanRecord>& scans, const baro::FloorTrack& track,
                       const std::vector<KeyframePlace>& places, double sensor_height_m,
                       bool use_pressure, const GraphConfig& c, const Eigen::Isometry3d& origin) {
  BuiltGraph out;
  graph::PoseGraph& g = out.graph;
  for (const KeyframeRecord& k : keyframes) g.add_node(k.stamp, origin * k.odometry);
  if (keyframes.empty()) return out;
  g.add_prior(0, origin * keyframes[0].odometry,
              graph::Matrix6d::Identity() / (c.prior_sigma * c.prior_sigma));

  // The car surely moves during the core of a ride's height change; the
  // scans before and after it (doors open, the robot walking in or out) see
  // the floor, and the enclosed ones are flagged by the odometry.
  auto in_ride = [&](double t0, double t1) {
    return std::any_of(track.transitions.begin(), track.transitions.end(),
                       [&](const baro::Transition& t) {
                         return t.kind == transit::TransitionKind::kElevator &&
                                overlaps(t0, t1, t.t_motion_start, t.t_motion_end);
                       });
  };
  for (std::size_t k = 1; k < keyframes.size(); ++k) {
    const KeyframeRecord &a = keyframes[k - 1], &b = keyframes[k];
    const bool blind = in_ride(a.stamp, b.stamp);
    g.add_relative(k - 1, k, a.odometry.inverse() * b.odometry,
                   odometry_information(scans, a, b, blind, c));
  }

  // A floor is flat: one altitude per floor label, every keyframe on its plateau on it.
  std::map<int, std::vector<double>> heights;
  for (std::size_t k = 0; k < keyframes.size(); ++k)
    if (places[k].on_floor)
      heights[places[k].floor].push_back((origin * keyframes[k].odometry).translation().z() -
                                         sensor_height_m);
  for (auto& [label, zs] : heights) out.floor_variable[label] = g.add_floor(median(zs));
  for (std::size_t k = 0; k < keyframes.size(); ++k)
    if (places[k].on_floor)
      g.add_on_floor(k, out.floor_variable.at(places[k].floor), sensor_height_m, c.on_floor_sigma_m,
                     /*robust=*/true);

  if (c.wall_heading) add_wall_headings(g, keyframes, c, origin);

  // Each floor change's barometric dz once, between the last keyframe before
  // it and the first after: a ride's alone decides its z; on stairs it is
  // weighed against the LiDAR's chain.
  if (use_pressure)
    for (const baro::Transition& t : track.transitions) {
      if (!std::isfinite(t.dz_m)) continue;
      const bool ride = t.kind == transit::TransitionKind::kElevator;
      if (!ride && !(c.stairs_dz_sigma_m > 0)) continue;
      std::size_t before = keyframes.size(), after = keyframes.size();
      for (std::size_t k = 0; k < keyframes.size(); ++k) {
        if (keyframes[k].stamp <= t.t_start) before = k;
        if (keyframes[k].stamp >= t.t_end && after == keyframes.size()) after = k;
      }
      if (before < keyframes.size() && after < keyframes.size() && before < after)
        g.add_altitude_difference(before, after, t.dz_m,
                                  std::isfinite(t.dz_sigma_m)
                                      ? std::max(t.dz_sigma_m, c.min_dz_sigma_m)
                                      : (ride ? c.ride_dz_sigma_m : c.stairs_dz_sigma_m));
    }
  return out;
}

}  // namespace munes::mapping
