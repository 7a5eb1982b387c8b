// `munes eval paper --table 1` (the paper's Table 1 beside munes' figures)
// and `munes eval map` (maps of simulated runs against their ground truth).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "mount.hpp"
#include "munes/core/error.hpp"
#include "munes/eval/loop_evaluation.hpp"
#include "munes/eval/mapping_evaluation.hpp"

namespace munes::cli {
namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

void check_common(int seeds, double azimuth_step_deg) {
  if (seeds < 1) throw InputError("the number of seeds or trials must be at least 1");
  if (!(azimuth_step_deg >= 0.1 && azimuth_step_deg <= 10))
    throw InputError("--azimuth-step must be between 0.1 and 10 degrees");
}

// "revisits closed 9/9, loops accepted 150 (0 false); position 120 (0 false) closing 9, ..."
std::string detector_text(const eval::DetectorMetrics& d) {
  using std::to_string;
  std::string s = "revisits closed " + to_string(d.revisits_closed) + "/" + to_string(d.revisits) +
                  ", loops accepted " + to_string(d.accepted) + " (" + to_string(d.false_accepted) +
                  " false)";
  const char* separator = "; ";
  for (const auto& [source, m] : d.by_source) {
    s += separator + source + " " + to_string(m.accepted) + " (" + to_string(m.false_accepted) +
         " false) closing " + to_string(m.revisits_closed);
    separator = ", ";
  }
  return s;
}

// The detector's counts as JSON keys, in all and per source.
nlohmann::json detector_json(const eval::DetectorMetrics& d) {
  nlohmann::json sources = nlohmann::json::object();
  for (const auto& [source, m] : d.by_source)
    sources[source] = {{"accepted", m.accepted},
                       {"false_accepted", m.false_accepted},
                       {"revisits_closed", m.revisits_closed}};
  return {{"loops_accepted", d.accepted},
          {"false_loops_accepted", d.false_accepted},
          {"revisits", d.revisits},
          {"revisits_closed", d.revisits_closed},
          {"loops_by_source", sources}};
}

// "routes 750/768 within 1.10x (760 found), worst 1.62: ..."
std::string routes_text(const eval::MapRouteMetrics& r) {
  if (!r.error.empty()) return "routes: no navigation map: " + r.error;
  if (r.planned == 0) return "routes: one floor, none to plan";
  char b[128];
  std::snprintf(b, sizeof b, "routes %d/%zu within %.2fx (%d found), worst %.3f: ", r.within,
                r.planned, r.tolerance_ratio, r.found, r.worst_ratio);
  return b + r.worst;
}

nlohmann::json routes_json(const eval::MapRouteMetrics& r) {
  if (!r.checked) return nullptr;
  return {{"routes_planned", r.planned},
          {"routes_found", r.found},
          {"routes_within", r.within},
          {"tolerance_ratio", r.tolerance_ratio},
          {"worst_ratio", number(r.worst_ratio)},
          {"best_ratio", number(r.best_ratio)},
          {"worst", r.worst},
          {"error", r.error.empty() ? nlohmann::json() : nlohmann::json(r.error)}};
}

void print_progress(const eval::MappingRunMetrics& m) {
  if (m.munes.loops_closed)
    std::fprintf(stderr, "%s %s seed %llu: ATE %.3f m with loops, %.3f m without; %s\n",
                 m.building.c_str(), m.scenario.c_str(), static_cast<unsigned long long>(m.seed),
                 m.munes.ate_m, m.ate_without_loops_m, detector_text(m.munes.loops).c_str());
  std::fprintf(
      stderr,
      "%s %s seed %llu: %.0f s, elevation err %.3f m (LiDAR only %.3f m), ATE %.3f m "
      "(%.3f m), floors %zu%s, tilt %.3f deg, ground std %.3f m, loops %zu (%zu false), "
      "%.1f s\n",
      m.building.c_str(), m.scenario.c_str(), static_cast<unsigned long long>(m.seed), m.duration_s,
      m.munes.elevation_error_m, m.lidar_only.elevation_error_m, m.munes.ate_m, m.lidar_only.ate_m,
      m.munes.floors, m.munes.floors_match ? "" : " (labels wrong)", m.munes.max_tilt_deg,
      m.munes.max_ground_std_m, m.munes.loops.accepted, m.munes.loops.false_accepted, m.wall_s);
  if (m.routes.checked)
    std::fprintf(stderr, "%s %s seed %llu: %s\n", m.building.c_str(), m.scenario.c_str(),
                 static_cast<unsigned long long>(m.seed), routes_text(m.routes).c_str());
}

nlohmann::json run_json(const eval::MappingRunMetrics& r) {
  auto metrics = [](const eval::MapMetrics& m) {
    nlohmann::json j{{"elevation_error_m", m.elevation_error_m},
                     {"ate_m", m.ate_m},
                     {"floor_altitude_error_m", number(m.floor_altitude_error_m)},
                     {"tilt_deg", m.max_tilt_deg},
                     {"ground_std_m", m.max_ground_std_m},
                     {"floors", m.floors},
                     {"floors_match", m.floors_match},
                     {"transitions", m.transitions},
                     {"elevators", m.elevators},
                     {"loops_closed", m.loops_closed}};
    j.update(detector_json(m.loops));
    return j;
  };
  return {{"building", r.building},
          {"scenario", r.scenario},
          {"seed", r.seed},
          {"duration_s", r.duration_s},
          {"munes", metrics(r.munes)},
          {"lidar_only", metrics(r.lidar_only)},
          {"ate_without_loops_m", number(r.ate_without_loops_m)},
          {"routes", routes_json(r.routes)},
          {"wall_s", r.wall_s}};
}

// Each building's runs with loops closed: the detector's counts summed, the
// worst ATE with loops and without.
struct LoopSummary {
  std::string building;
  std::size_t runs = 0;
  eval::DetectorMetrics loops;
  double worst_ate_m = 0, worst_ate_without_loops_m = 0;
};

std::vector<LoopSummary> loop_summaries(const std::vector<std::string>& buildings,
                                        const std::vector<eval::MappingRunMetrics>& runs) {
  std::vector<LoopSummary> out;
  for (const std::string& b : buildings) {
    LoopSummary s{b};
    for (const auto& r : runs)
      if (r.building == b && r.munes.loops_closed) {
        ++s.runs, s.loops += r.munes.loops;
        s.worst_ate_m = std::max(s.worst_ate_m, r.munes.ate_m);
        s.worst_ate_without_loops_m = std::max(s.worst_ate_without_loops_m, r.ate_without_loops_m);
      }
    if (s.runs) out.push_back(s);
  }
  return out;
}

void print_summary(std::FILE* to, const LoopSummary& s) {
  std::fprintf(to, "%s, %zu run%s with loops: %s; ATE worst %.3f m with loops, %.3f m without\n",
               s.building.c_str(), s.runs, s.runs == 1 ? "" : "s", detector_text(s.loops).c_str(),
               s.worst_ate_m, s.worst_ate_without_loops_m);
}

nlohmann::json summary_json(const LoopSummary& s) {
  nlohmann::json j{{"building", s.building},
                   {"runs", s.runs},
                   {"ate_worst_m", s.worst_ate_m},
                   {"ate_worst_without_loops_m", s.worst_ate_without_loops_m}};
  j.update(detector_json(s.loops));
  return j;
}

// Per building and scenario, the runs' routes: within the tolerance of all
// planned, and the worst run's worst route.
void print_route_summaries(const EvalMapOptions& o,
                           const std::vector<eval::MappingRunMetrics>& runs) {
  for (const std::string& b : o.buildings)
    for (const std::string& sc : o.scenarios) {
      std::size_t planned = 0;
      int within = 0, failed = 0;
      const eval::MappingRunMetrics* worst = nullptr;
      for (const auto& r : runs) {
        if (r.building != b || r.scenario != sc) continue;
        planned += r.routes.planned, within += r.routes.within;
        failed += !r.routes.error.empty();
        if (r.routes.planned && (!worst || !(r.routes.worst_ratio <= worst->routes.worst_ratio)))
          worst = &r;
      }
      std::printf(
          "%s %s: routes %d/%zu within 1.10x of the building's (%.1f %%)%s\n", b.c_str(),
          sc.c_str(), within, planned, planned ? 100.0 * within / planned : 0.0,
          failed ? (", " + std::to_string(failed) + " maps without a navigation map").c_str() : "");
      if (worst)
        std::printf("  worst: seed %llu, %s\n", static_cast<unsigned long long>(worst->seed),
                    routes_text(worst->routes).c_str());
    }
}

struct PaperRow {
  const char* key;
  const char* scenario;
  double paper_mu, paper_sigma, target;
};
constexpr PaperRow kTable1[] = {{"stairs", "stairs", 0.36, 0.03, 0.05},
                                {"elevator", "elevator", 0.53, 0.14, 0.08},
                                {"same_floor", "same-floor", 0.26, 0.10, 0.05}};

// The paper's Table 1: elevation errors, no loop closing.
void table1(const EvalPaperOptions& o, nlohmann::json& j) {
  eval::MappingEvaluationOptions options;
  options.buildings = {"building1"};
  options.scenarios = {"stairs", "elevator", "same-floor"};
  options.seeds = o.trials;
  options.azimuth_step_deg = o.azimuth_step_deg;
  options.mapping.loops.enabled = false;  // the paper's Table 1: no loop closing
  if (!o.quiet) options.on_run = print_progress;
  std::vector<eval::MappingRunMetrics> runs = eval::evaluate_mapping(options);
  options.scenarios = {"tour"};
  options.seeds = 1;
  const std::vector<eval::MappingRunMetrics> tour = eval::evaluate_mapping(options);

  bool met = true;
  if (!o.json) {
    std::printf("Table 1: absolute elevation error, building1, %d trials, no loop closing [m]\n",
                o.trials);
    std::printf("%-11s %-17s %-17s %-17s %s\n", "case", "LiDAR only", "munes", "paper (MuNES)",
                "target");
  }
  for (const PaperRow& row : kTable1) {
    std::vector<double> lidar, munes;
    for (const auto& r : runs)
      if (r.scenario == row.scenario)
        lidar.push_back(r.lidar_only.elevation_error_m), munes.push_back(r.munes.elevation_error_m);
    const eval::MeanStd l = eval::mean_std(lidar), m = eval::mean_std(munes);
    met = met && m.mean <= row.target;
    j["table1"][row.key] = {
        {"lidar_only", {{"mu_err_m", number(l.mean)}, {"sigma_err_m", number(l.std)}}},
        {"munes", {{"mu_err_m", number(m.mean)}, {"sigma_err_m", number(m.std)}}},
        {"paper", {{"mu_err_m", row.paper_mu}, {"sigma_err_m", row.paper_sigma}}},
        {"target_mu_err_m", row.target}};
    if (!o.json)
      std::printf("%-11s %.3f (%.3f)     %.3f (%.3f)     %.2f (%.2f)       <= %.2f %s\n", row.key,
                  l.mean, l.std, m.mean, m.std, row.paper_mu, row.paper_sigma, row.target,
                  m.mean <= row.target ? "met" : "NOT MET");
  }
  const eval::MappingRunMetrics& t = tour.front();
  j["ate_m"] = t.munes.ate_m;
  j["tilt_deg"] = t.munes.max_tilt_deg;
  j["tour"] = run_json(t);
  j["runs"] = nlohmann::json::array();
  for (const auto& r : runs) j["runs"].push_back(run_json(r));
  j["table1_targets_met"] = met;
  if (!o.json)
    std::printf(
        "building1 tour (seed 1): ATE %.3f m (LiDAR only %.3f m), floors' tilt %.3f deg, "
        "ground std %.3f m, floor altitudes within %.3f m\n",
        t.munes.ate_m, t.lidar_only.ate_m, t.munes.max_tilt_deg, t.munes.max_ground_std_m,
        t.munes.floor_altitude_error_m);
}

// The paper's Table 2: loop detection on eval::table2_runs()' tours, with and
// without floor labels.
void table2(const EvalPaperOptions& o, nlohmann::json& j) {
  const eval::Table2Runs table2_runs = eval::table2_runs();
  const auto runs = eval::evaluate_loops(
      table2_runs.buildings, table2_runs.seeds, table2_runs.first_seed, o.azimuth_step_deg,
      [&](const eval::LoopRunMetrics& r) {
        if (!o.quiet)
          std::fprintf(stderr, "%s tour seed %llu: ATE %.3f m with loops (%.3f without)\n",
                       r.building.c_str(), static_cast<unsigned long long>(r.seed),
                       r.with_labels.ate_m, r.ate_without_loops_m);
      });
  struct Column {
    const char* key;
    double paper_ms, paper_precision;
    eval::LoopDetectionMetrics eval::LoopRunMetrics::*metrics;
  };
  const Column columns[] = {{"with_labels", 1.07, 0.60, &eval::LoopRunMetrics::with_labels},
                            {"without_labels", 1.27, 0.24, &eval::LoopRunMetrics::without_labels}};
  if (!o.json) {
    std::string tours;
    for (const std::string& b : table2_runs.buildings) tours += (tours.empty() ? "" : ", ") + b;
    std::printf("Table 2: loop detection, %s tours (%d seed(s) from %llu), Scan Context\n",
                tours.c_str(), table2_runs.seeds,
                static_cast<unsigned long long>(table2_runs.first_seed));
    std::printf("%-15s %-8s %-10s %-7s %-10s %-7s %s\n", "search", "ms", "precision", "recall",
                "prec. ver", "rec. ver", "paper (ms, precision)");
  }
  for (const Column& c : columns) {
    std::vector<double> ms, p, r, pv, rv;
    for (const auto& run : runs) {
      const eval::LoopDetectionMetrics& m = run.*(c.metrics);
      ms.push_back(m.time_ms), p.push_back(m.precision), r.push_back(m.recall);
      pv.push_back(m.precision_verified), rv.push_back(m.recall_verified);
    }
    const auto mean = [](const std::vector<double>& v) { return eval::mean_std(v).mean; };
    j["table2"][c.key] = {{"time_ms", mean(ms)},
                          {"precision", mean(p)},
                          {"recall", mean(r)},
                          {"precision_verified", mean(pv)},
                          {"recall_verified", mean(rv)},
                          {"paper", {{"time_ms", c.paper_ms}, {"precision", c.paper_precision}}}};
    if (!o.json)
      std::printf("%-15s %-8.3f %-10.3f %-7.3f %-10.3f %-7.3f %.2f, %.2f\n", c.key, mean(ms),
                  mean(p), mean(r), mean(pv), mean(rv), c.paper_ms, c.paper_precision);
  }
  j["table2_runs"] = nlohmann::json::array();
  for (const auto& run : runs)
    j["table2_runs"].push_back(
        {{"building", run.building},
         {"seed", run.seed},
         {"ate_without_loops_m", run.ate_without_loops_m},
         {"ate_with_loops_m", run.with_labels.ate_m},
         {"accepted", run.with_labels.accepted},
         {"false_accepted", run.with_labels.accepted - run.with_labels.true_accepted}});
}

}  // namespace

int run_eval_paper(const EvalPaperOptions& o) {
  if (o.table < 0 || o.table > 2)
    throw InputError("--table " + std::to_string(o.table) + ": the paper has Tables 1 and 2");
  check_common(o.trials, o.azimuth_step_deg);
  nlohmann::json j = {{"format", "munes.eval-paper/1"}, {"trials", o.trials}};
  if (o.table != 2) table1(o, j);
  if (o.table != 1) table2(o, j);
  if (o.json) std::printf("%s\n", j.dump(2).c_str());
  return kOk;
}

int run_eval_map(const EvalMapOptions& o) {
  check_common(o.seeds, o.azimuth_step_deg);
  eval::MappingEvaluationOptions options;
  options.buildings = o.buildings;
  options.scenarios = o.scenarios;
  options.seeds = o.seeds;
  options.first_seed = o.first_seed;
  options.azimuth_step_deg = o.azimuth_step_deg;
  options.mount = mount_from_option(o.mount);
  options.mapping = o.params.mapping;
  options.mapping.loops.enabled = o.loops;
  options.check_routes = o.routes;
  options.routes.navigation = o.params.navigation;
  options.routes.planner = o.params.planner;
  if (!o.quiet) options.on_run = print_progress;
  const std::vector<eval::MappingRunMetrics> runs = eval::evaluate_mapping(options);
  const std::vector<LoopSummary> summaries = loop_summaries(o.buildings, runs);
  if (o.json) {
    nlohmann::json j = {{"format", "munes.eval-map/1"},
                        {"runs", nlohmann::json::array()},
                        {"loops_by_building", nlohmann::json::array()}};
    for (const auto& r : runs) j["runs"].push_back(run_json(r));
    for (const LoopSummary& s : summaries) {
      j["loops_by_building"].push_back(summary_json(s));
      if (!o.quiet) print_summary(stderr, s);
    }
    std::printf("%s\n", j.dump(2).c_str());
    return kOk;
  }
  std::printf("%-10s %-10s %5s  %-15s %-15s %-13s %-11s %-11s %s\n", "building", "scenario", "runs",
              "ATE m mean/max", "LiDAR-only ATE", "elev err m", "floor alt m", "tilt deg",
              "ground std m");
  for (const std::string& b : o.buildings)
    for (const std::string& s : o.scenarios) {
      std::vector<double> ate, ate_l, elev, alt, tilt, std_m;
      int wrong = 0;
      for (const auto& r : runs) {
        if (r.building != b || r.scenario != s) continue;
        ate.push_back(r.munes.ate_m), ate_l.push_back(r.lidar_only.ate_m);
        elev.push_back(r.munes.elevation_error_m), tilt.push_back(r.munes.max_tilt_deg);
        std_m.push_back(r.munes.max_ground_std_m);
        if (std::isfinite(r.munes.floor_altitude_error_m))
          alt.push_back(r.munes.floor_altitude_error_m);
        else
          ++wrong;
      }
      auto max_of = [](const std::vector<double>& v) {
        return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
      };
      std::printf(
          "%-10s %-10s %5zu  %.3f / %.3f   %.3f / %.3f   %.3f / %.3f %.3f%s  %.3f       %.3f\n",
          b.c_str(), s.c_str(), ate.size(), eval::mean_std(ate).mean, max_of(ate),
          eval::mean_std(ate_l).mean, max_of(ate_l), eval::mean_std(elev).mean, max_of(elev),
          max_of(alt), wrong ? "*" : " ", max_of(tilt), max_of(std_m));
    }
  std::printf(
      "ATE: RMSE over every scan, SE(3) aligned; elev err: Table 1's elevation error, mean "
      "/ max; floor alt: worst |mapped - true| floor altitude (* some run's floor labels "
      "wrong); tilt: worst angle between two floors; ground std: worst floor's spread\n");
  for (const LoopSummary& s : summaries) print_summary(stdout, s);
  if (o.routes) print_route_summaries(o, runs);
  if (!summaries.empty())
    std::printf(
        "revisits: stretches of 3 s or more back within 2 m of a place of the floor left 30 s or "
        "more before (truth); closed: a true loop accepted in one; false: keyframes truly more "
        "than 2 m apart or on two floors\n");
  return kOk;
}

}  // namespace munes::cli
