#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "munes/core/error.hpp"
#include "munes/eval/trajectory_metrics.hpp"
#include "munes/io/tum.hpp"

namespace munes::cli {

namespace {

Trajectory read_nonempty(const std::string& path, const char* role) {
  Trajectory tr = io::read_tum(path);
  if (tr.empty()) throw InputError(std::string(role) + " '" + path + "' has no poses");
  return tr;
}

std::string lengths_text(const std::vector<double>& lengths) {
  std::string text;
  for (double l : lengths) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%g", text.empty() ? "" : ", ", l);
    text += buf;
  }
  return text + " m";
}

}  // namespace

int run_eval_traj(const EvalTrajOptions& o) {
  if (o.segment_lengths_m.empty()) throw InputError("--segment needs at least one length");
  for (double l : o.segment_lengths_m)
    if (!(l > 0) || !std::isfinite(l)) throw InputError("--segment must be a positive length");
  if (!(o.max_gap_s > 0)) throw InputError("--max-gap must be positive");
  const Trajectory gt = read_nonempty(o.ground_truth, "ground truth");
  const Trajectory est = read_nonempty(o.estimate, "estimate");

  eval::TrajectoryMetricsOptions options;
  options.association.max_gap_s = o.max_gap_s;
  options.rpe.segment_lengths_m = o.segment_lengths_m;
  options.align_scale = o.align_scale;
  const eval::TrajectoryMetrics m = eval::evaluate_trajectory(gt, est, options);

  if (o.json) {
    nlohmann::json j;
    j["ground_truth"] = {{"path", o.ground_truth}, {"poses", m.ground_truth_poses}};
    j["estimate"] = {{"path", o.estimate}, {"poses", m.estimate_poses}};
    j["matched_poses"] = m.ate.pairs;
    j["ate"] = {{"alignment", o.align_scale ? "sim3" : "se3"},
                {"rmse_m", m.ate.rmse_m},
                {"mean_m", m.ate.mean_m},
                {"median_m", m.ate.median_m},
                {"max_m", m.ate.max_m},
                {"scale", m.ate.alignment.scale}};
    // NaN (no segment fits) is written as null.
    j["rpe"] = {{"segment_lengths_m", o.segment_lengths_m},
                {"segments", m.rpe.segments},
                {"translation_percent", m.rpe.translation_percent},
                {"rotation_deg_per_m", m.rpe.rotation_deg_per_m},
                {"path_length_m", m.rpe.path_length_m}};
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::printf("ground truth: %s (%zu poses)\n", o.ground_truth.c_str(), m.ground_truth_poses);
  std::printf("estimate:     %s (%zu poses, %zu matched)\n", o.estimate.c_str(), m.estimate_poses,
              m.ate.pairs);
  std::printf("ATE (%s aligned): rmse %.4f m, mean %.4f m, median %.4f m, max %.4f m\n",
              o.align_scale ? "Sim(3)" : "SE(3)", m.ate.rmse_m, m.ate.mean_m, m.ate.median_m,
              m.ate.max_m);
  if (o.align_scale) std::printf("alignment scale: %.6f\n", m.ate.alignment.scale);
  const std::string lengths = lengths_text(o.segment_lengths_m);
  if (m.rpe.segments == 0)
    std::printf("RPE over %s: n/a, the ground-truth path (%.2f m) is shorter\n", lengths.c_str(),
                m.rpe.path_length_m);
  else
    std::printf(
        "RPE over %s: translation %.3f %%, rotation %.5f deg/m (%zu segments, path %.2f m)\n",
        lengths.c_str(), m.rpe.translation_percent, m.rpe.rotation_deg_per_m, m.rpe.segments,
        m.rpe.path_length_m);
  return kOk;
}

}  // namespace munes::cli
