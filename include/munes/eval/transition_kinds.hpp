#pragma once
// Stairs or elevator on simulated recordings: every floor change of each run
// told by the barometer alone and by the barometer with the LiDAR's cues, as
// `munes baro --bag` (with and without --no-lidar) tells it.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "munes/baro/transition.hpp"
#include "munes/sim/building.hpp"

namespace munes::eval {

struct TransitionKindsOptions {
  std::vector<std::string> buildings = sim::preset_names();  ///< presets or YAML specs
  std::vector<std::string> scenarios{"stairs", "elevator"};
  int seeds = 30;
  std::uint64_t first_seed = 1;
  double azimuth_step_deg = 0.2;  ///< the VLP-16's; coarser only to look quickly
  /// The LiDAR (and barometer) on the robot base.
  Eigen::Isometry3d mount = Eigen::Translation3d(0, 0, 0.75) * Eigen::Isometry3d::Identity();
};

/// One true floor change of one run and what was made of it.
struct KindTrial {
  std::string building, scenario;
  std::uint64_t seed = 0;
  std::string true_kind;
  double t_start_s = 0, t_end_s = 0;  ///< the true change
  bool found_with_lidar = false, found_without = false;
  baro::Transition with_lidar, without;  ///< valid when found
  /// The rule munes had before the cues were weighed (the paper's detector
  /// alone): elevator when a mean-squared-distance ride covers half of the
  /// change or of the ride, stairs otherwise.
  std::string msd_rule_kind;
  bool right_with_lidar() const {
    return found_with_lidar && to_string(with_lidar.kind) == true_kind;
  }
  bool right_without() const { return found_without && to_string(without.kind) == true_kind; }
};

struct KindSummaryRow {
  std::string building, scenario;
  int runs = 0, transitions = 0, extra = 0;  ///< extra: found changes that match no true one
  int right_with_lidar = 0, right_without = 0, right_msd_rule = 0;
};

struct TransitionKindsResult {
  std::vector<KindTrial> trials;
  std::vector<KindSummaryRow> rows;
};

TransitionKindsResult evaluate_transition_kinds(const TransitionKindsOptions& options);
std::string transition_kinds_text(const TransitionKindsResult& result);
std::string transition_kinds_json(const TransitionKindsResult& result);

}  // namespace munes::eval
