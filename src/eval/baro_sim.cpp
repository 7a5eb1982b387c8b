#include "munes/eval/baro_sim.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "munes/baro/baro_pipeline.hpp"
#include "munes/eval/transition_match.hpp"
#include "munes/sim/simulate.hpp"

namespace munes::eval {

namespace {

struct Trial {
  double label_hits = 0, label_total = 0;
  int true_transitions = 0, detected = 0, matched = 0, kind_correct = 0, false_changes = 0;
  std::vector<double> dz_stairs, dz_elevator;
  double same_floor_abs = 0, same_floor_n = 0;
  bool final_correct = false;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

MeanStd mean_std(const std::vector<double>& per_trial) {
  MeanStd m;
  m.n = static_cast<int>(per_trial.size());
  if (per_trial.empty()) return m;
  m.mean = mean(per_trial);
  double s = 0;
  for (double x : per_trial) s += (x - m.mean) * (x - m.mean);
  m.stddev = per_trial.size() > 1 ? std::sqrt(s / (per_trial.size() - 1)) : 0;
  return m;
}

Trial run_trial(const sim::BuildingSpec& spec, const sim::BuildingGeometry& geo,
                const std::string& scenario, std::uint64_t seed, baro::FloorMethod method,
                bool clean) {
  const sim::Motion m = sim::plan_scenario(spec, geo, scenario, seed);
  const Eigen::Isometry3d mount = sim::SimulationConfig{}.mount;
  sim::BarometerConfig bc;
  bc.clean = clean;
  const auto samples =
      sim::simulate_barometer(bc, sim::barometer_input(spec, geo, m, mount), 0, m.duration, seed);
  baro::BaroOptions opt;
  opt.method = method;
  const int start_floor = m.segments.front().floor;
  opt.start_floor = start_floor;
  const baro::BaroResult r = baro::process_pressure(samples, opt);

  Trial t;
  const double z0 = spec.floor_z(start_floor);
  auto true_floor_at = [&](double time) -> std::optional<int> {
    for (const auto& s : m.segments)
      if (time >= s.t_start && time <= s.t_end)
        return s.kind == "floor" ? std::optional<int>(s.floor) : std::nullopt;
    return std::nullopt;
  };
  for (size_t i = 0; i < r.altitudes.size(); ++i) {
    const auto f = true_floor_at(r.altitudes[i].stamp);
    if (!f) continue;
    t.label_total += 1;
    if (i < r.track.floor_per_sample.size() && r.track.floor_per_sample[i] == *f) t.label_hits += 1;
    t.same_floor_abs += std::abs(r.altitudes[i].altitude_m - (spec.floor_z(*f) - z0));
    t.same_floor_n += 1;
  }
  std::vector<bool> used(r.track.transitions.size(), false);
  for (const auto& s : m.segments) {
    if (s.kind == "floor") continue;
    ++t.true_transitions;
    const double dz_true = spec.floor_z(s.to_floor) - spec.floor_z(s.from_floor);
    const baro::Transition* d = match_transition(r.track.transitions, used, s);
    if (!d) continue;
    ++t.matched;
    const bool elevator = d->kind == baro::TransitionKind::kElevator;
    if (elevator == (s.kind == "elevator")) ++t.kind_correct;
    (s.kind == "stairs" ? t.dz_stairs : t.dz_elevator).push_back(std::abs(d->dz_m - dz_true));
  }
  t.detected = static_cast<int>(r.track.transitions.size());
  for (bool u : used) t.false_changes += u ? 0 : 1;
  t.final_correct = r.track.final_floor == m.segments.back().floor;
  return t;
}

}  // namespace

std::vector<BaroSimRow> evaluate_baro_sim(const BaroSimOptions& o) {
  std::vector<BaroSimRow> rows;
  for (const std::string& b : o.buildings) {
    const sim::BuildingSpec spec = sim::building_preset(b);
    const sim::BuildingGeometry geo = sim::build_geometry(spec);
    for (const std::string& sc : o.scenarios) {
      for (baro::FloorMethod method : o.methods) {
        std::vector<Trial> trials(o.seeds);
        tbb::parallel_for(0, o.seeds, [&](int k) {
          trials[k] = run_trial(spec, geo, sc, static_cast<std::uint64_t>(k + 1), method, o.clean);
        });
        BaroSimRow row;
        row.building = b;
        row.scenario = sc;
        row.method = baro::to_string(method);
        row.trials = o.seeds;
        double hits = 0, total = 0;
        std::vector<double> dzs, dze, sfe;
        for (const Trial& t : trials) {
          hits += t.label_hits;
          total += t.label_total;
          row.true_transitions += t.true_transitions;
          row.detected += t.detected;
          row.matched += t.matched;
          row.kind_correct += t.kind_correct;
          row.false_floor_changes += t.false_changes;
          row.final_floor_correct += t.final_correct;
          if (!t.dz_stairs.empty()) dzs.push_back(mean(t.dz_stairs));
          if (!t.dz_elevator.empty()) dze.push_back(mean(t.dz_elevator));
          if (t.same_floor_n > 0) sfe.push_back(t.same_floor_abs / t.same_floor_n);
        }
        row.label_accuracy = total > 0 ? hits / total : 0;
        row.dz_error_stairs = mean_std(dzs);
        row.dz_error_elevator = mean_std(dze);
        row.same_floor_error = mean_std(sfe);
        rows.push_back(row);
      }
    }
  }
  return rows;
}

std::string baro_sim_text(const std::vector<BaroSimRow>& rows) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-10s %-11s %-9s %6s %8s %9s %6s %6s %6s %6s %17s %17s %15s\n",
                "building", "scenario", "method", "trials", "labels", "true/det", "prec", "recall",
                "kind", "false", "dz stairs m", "dz elevator m", "plateau z m");
  out << line;
  auto ms = [](const MeanStd& m) {
    char b[64];
    if (m.n == 0) return std::string("-");
    std::snprintf(b, sizeof b, "%.3f (%.3f)", m.mean, m.stddev);
    return std::string(b);
  };
  for (const BaroSimRow& r : rows) {
    char td[32];
    std::snprintf(td, sizeof td, "%d/%d", r.true_transitions, r.detected);
    std::snprintf(line, sizeof line,
                  "%-10s %-11s %-9s %6d %7.1f%% %9s %6.3f %6.3f %6d %6d %17s %17s %15s\n",
                  r.building.c_str(), r.scenario.c_str(), r.method.c_str(), r.trials,
                  100 * r.label_accuracy, td, r.precision(), r.recall(), r.kind_correct,
                  r.false_floor_changes, ms(r.dz_error_stairs).c_str(),
                  ms(r.dz_error_elevator).c_str(), ms(r.same_floor_error).c_str());
    out << line;
  }
  out << "labels: share of samples on a floor given the true floor; true/det: transitions in the\n"
         "ground truth / found; kind: matched transitions of the right kind; false: found "
         "transitions\n"
         "matching none; dz: |dz_est - dz_true| per transition, mean (std) over trials; plateau "
         "z:\n"
         "raw Eq. 1 altitude error on floors, mean (std) over trials.\n";
  return out.str();
}

std::string baro_sim_json(const std::vector<BaroSimRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  auto ms = [](const MeanStd& m) {
    return nlohmann::json{{"mean", m.mean}, {"std", m.stddev}, {"n", m.n}};
  };
  for (const BaroSimRow& r : rows)
    j.push_back({{"building", r.building},
                 {"scenario", r.scenario},
                 {"method", r.method},
                 {"trials", r.trials},
                 {"label_accuracy", r.label_accuracy},
                 {"true_transitions", r.true_transitions},
                 {"detected", r.detected},
                 {"matched", r.matched},
                 {"precision", r.precision()},
                 {"recall", r.recall()},
                 {"kind_correct", r.kind_correct},
                 {"false_floor_changes", r.false_floor_changes},
                 {"final_floor_correct", r.final_floor_correct},
                 {"dz_error_stairs_m", ms(r.dz_error_stairs)},
                 {"dz_error_elevator_m", ms(r.dz_error_elevator)},
                 {"plateau_altitude_error_m", ms(r.same_floor_error)}});
  return j.dump(2) + "\n";
}

}  // namespace munes::eval
