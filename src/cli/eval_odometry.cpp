// `munes eval odometry`: tables of RPE, stairs altitude error and elevator
// motion, mean and worst over seeds, per building x scenario.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "munes/core/error.hpp"
#include "munes/eval/odometry_evaluation.hpp"

namespace munes::cli {

namespace {

nlohmann::json number(double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); }

std::string cell(double mean, double worst, const char* format) {
  if (std::isnan(mean)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, mean, worst);
  return buf;
}

bool meets(double worst, double target) { return std::isnan(worst) || worst <= target; }

}  // namespace

int run_eval_odometry(const EvalOdometryOptions& o) {
  if (o.seeds < 1) throw InputError("--seeds must be at least 1");
  if (!(o.duration >= 0)) throw InputError("--duration must be zero or positive");
  if (!(o.azimuth_step_deg >= 0.1 && o.azimuth_step_deg <= 10))
    throw InputError("--azimuth-step must be between 0.1 and 10 degrees");
  eval::OdometryEvaluationOptions options;
  options.buildings = o.buildings;
  options.scenarios = o.scenarios;
  options.seeds = o.seeds;
  options.first_seed = o.first_seed;
  options.duration = o.duration;
  options.azimuth_step_deg = o.azimuth_step_deg;
  if (!o.quiet)
    options.on_run = [](const eval::OdometryRunMetrics& m) {
      double dz = 0, lift = 0;
      for (double e : m.stairs_dz_errors_m) dz = std::max(dz, e);
      for (double e : m.elevator_motion_m) lift = std::max(lift, e);
      std::fprintf(stderr,
                   "%s %s seed %llu: %.0f s, path %.1f m, RPE %.3f %% (%zu segments), stairs dz "
                   "err max %.3f m, elevator motion max %.3f m, %zu degenerate, %.1f ms/scan\n",
                   m.building.c_str(), m.scenario.c_str(), static_cast<unsigned long long>(m.seed),
                   m.duration_s, m.path_length_m, m.rpe_translation_percent, m.rpe_segments, dz,
                   lift, m.degenerate_scans, m.odometry_ms_per_scan);
    };
  const std::vector<eval::OdometryRunMetrics> runs = eval::evaluate_odometry(options);
  const std::vector<eval::OdometryCellSummary> cells = eval::summarize_odometry(runs);
  bool all_met = true;
  for (const auto& c : cells)
    all_met = all_met && meets(c.rpe_worst, eval::kRpeTargetPercent) &&
              meets(c.stairs_dz_worst, eval::kStairsDzTargetM) &&
              meets(c.elevator_motion_worst, eval::kElevatorMotionTargetM);

  if (o.json) {
    nlohmann::json j;
    j["targets"] = {{"rpe_translation_percent", eval::kRpeTargetPercent},
                    {"stairs_dz_m", eval::kStairsDzTargetM},
                    {"elevator_motion_m", eval::kElevatorMotionTargetM}};
    j["runs"] = nlohmann::json::array();
    for (const auto& m : runs)
      j["runs"].push_back({{"building", m.building},
                           {"scenario", m.scenario},
                           {"seed", m.seed},
                           {"duration_s", m.duration_s},
                           {"scans", m.scans},
                           {"path_length_m", m.path_length_m},
                           {"rpe_translation_percent", number(m.rpe_translation_percent)},
                           {"rpe_rotation_deg_per_m", number(m.rpe_rotation_deg_per_m)},
                           {"rpe_segments", m.rpe_segments},
                           {"stairs_dz_errors_m", m.stairs_dz_errors_m},
                           {"elevator_motion_m", m.elevator_motion_m},
                           {"degenerate_scans", m.degenerate_scans},
                           {"odometry_ms_per_scan", m.odometry_ms_per_scan}});
    j["summary"] = nlohmann::json::array();
    for (const auto& c : cells)
      j["summary"].push_back({{"building", c.building},
                              {"scenario", c.scenario},
                              {"runs", c.runs},
                              {"rpe_mean", number(c.rpe_mean)},
                              {"rpe_worst", number(c.rpe_worst)},
                              {"stairs_dz_mean", number(c.stairs_dz_mean)},
                              {"stairs_dz_worst", number(c.stairs_dz_worst)},
                              {"elevator_motion_mean", number(c.elevator_motion_mean)},
                              {"elevator_motion_worst", number(c.elevator_motion_worst)},
                              {"ms_per_scan_mean", number(c.ms_per_scan_mean)}});
    j["all_targets_met"] = all_met;
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::printf(
      "| building | scenario | runs | RPE %% mean / worst | stairs |dz| err m mean / worst | "
      "elevator motion m mean / worst | ms/scan |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& c : cells)
    std::printf("| %s | %s | %zu | %s | %s | %s | %.1f |\n", c.building.c_str(), c.scenario.c_str(),
                c.runs, cell(c.rpe_mean, c.rpe_worst, "%.3f / %.3f").c_str(),
                cell(c.stairs_dz_mean, c.stairs_dz_worst, "%.3f / %.3f").c_str(),
                cell(c.elevator_motion_mean, c.elevator_motion_worst, "%.4f / %.4f").c_str(),
                c.ms_per_scan_mean);
  std::printf(
      "targets (worst): RPE <= %.2f %%, stairs |dz| err <= %.2f m, elevator motion < %.2f m: %s\n",
      eval::kRpeTargetPercent, eval::kStairsDzTargetM, eval::kElevatorMotionTargetM,
      all_met ? "all met" : "NOT all met");
  return kOk;
}

}  // namespace munes::cli
