#include "munes/eval/transition_kinds.hpp"

#include <tbb/parallel_for.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "munes/baro/baro_json.hpp"
#include "munes/baro/baro_pipeline.hpp"
#include "munes/eval/transition_match.hpp"
#include "munes/sim/simulate.hpp"
#include "munes/transit/enclosure.hpp"
#include "munes/transit/scan_cues.hpp"

namespace munes::eval {
namespace {

struct Run {
  std::vector<KindTrial> trials;
  int extra = 0;
};

std::string msd_rule(const baro::Transition& t,
                     const std::vector<transit::EnclosedInterval>& rides) {
  for (const transit::EnclosedInterval& r : rides) {
    const double overlap = std::min(t.t_end, r.t_end) - std::max(t.t_start, r.t_start);
    const double shorter = std::max(std::min(t.t_end - t.t_start, r.t_end - r.t_start), 1e-9);
    if (overlap / shorter >= 0.5) return "elevator";
  }
  return "stairs";
}

Run run_one(const sim::BuildingSpec& spec, const std::string& scenario, std::uint64_t seed,
            const TransitionKindsOptions& o) {
  sim::SimulationConfig cfg;
  cfg.scenario = scenario;
  cfg.seed = seed;
  cfg.lidar.azimuth_step_deg = o.azimuth_step_deg;
  cfg.mount = o.mount;
  transit::ScanCueTracker cues;
  transit::EnclosureDetector rides;
  std::vector<PressureSample> pressure;
  sim::SimulationSink sink;
  sink.on_scan = [&](const Scan& s) {
    cues.add(s);
    rides.add(s);
  };
  sink.on_pressure = [&](const PressureSample& p) { pressure.push_back(p); };
  const sim::SimulationResult sim = sim::simulate(spec, cfg, sink);
  rides.finish();

  baro::BaroOptions options;
  options.start_floor = sim.motion.segments.front().floor;
  const auto without = baro::process_pressure(pressure, options).track.transitions;
  options.scan_cues = cues.cues();
  const auto with = baro::process_pressure(pressure, options).track.transitions;

  Run run;
  std::vector<bool> used_with(with.size(), false), used_without(without.size(), false);
  for (const sim::MotionSegment& s : sim.motion.segments) {
    if (s.kind == "floor") continue;
    KindTrial t;
    t.building = spec.name;
    t.scenario = scenario;
    t.seed = seed;
    t.true_kind = s.kind;
    t.t_start_s = sim.epoch + s.t_start;
    t.t_end_s = sim.epoch + s.t_end;
    if (const baro::Transition* d = match_transition(with, used_with, s, sim.epoch)) {
      t.found_with_lidar = true, t.with_lidar = *d;
      t.msd_rule_kind = msd_rule(*d, rides.intervals());
    }
    if (const baro::Transition* d = match_transition(without, used_without, s, sim.epoch))
      t.found_without = true, t.without = *d;
    run.trials.push_back(t);
  }
  for (bool u : used_with) run.extra += u ? 0 : 1;
  return run;
}

}  // namespace

TransitionKindsResult evaluate_transition_kinds(const TransitionKindsOptions& o) {
  TransitionKindsResult result;
  for (const std::string& b : o.buildings) {
    const sim::BuildingSpec spec = sim::building_from_name_or_file(b);
    for (const std::string& scenario : o.scenarios) {
      std::vector<Run> runs(static_cast<std::size_t>(std::max(o.seeds, 0)));
      tbb::parallel_for(0, o.seeds, [&](int k) {
        runs[k] = run_one(spec, scenario, o.first_seed + static_cast<std::uint64_t>(k), o);
      });
      KindSummaryRow row;
      row.building = spec.name;
      row.scenario = scenario;
      row.runs = o.seeds;
      for (const Run& r : runs) {
        row.extra += r.extra;
        for (const KindTrial& t : r.trials) {
          ++row.transitions;
          row.right_with_lidar += t.right_with_lidar();
          row.right_without += t.right_without();
          row.right_msd_rule += t.msd_rule_kind == t.true_kind;
          result.trials.push_back(t);
        }
      }
      result.rows.push_back(row);
    }
  }
  return result;
}

std::string transition_kinds_text(const TransitionKindsResult& r) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %-9s %5s %12s %7s %16s %16s %16s\n", "building",
                "scenario", "runs", "transitions", "extra", "right (LiDAR)", "right (baro)",
                "msd rule");
  out << line;
  int total = 0, with = 0, without = 0;
  for (const KindSummaryRow& row : r.rows) {
    std::snprintf(line, sizeof line, "%-12s %-9s %5d %12d %7d %10d %5.1f%% %10d %5.1f%% %16d\n",
                  row.building.c_str(), row.scenario.c_str(), row.runs, row.transitions, row.extra,
                  row.right_with_lidar, 100.0 * row.right_with_lidar / std::max(row.transitions, 1),
                  row.right_without, 100.0 * row.right_without / std::max(row.transitions, 1),
                  row.right_msd_rule);
    out << line;
    total += row.transitions, with += row.right_with_lidar, without += row.right_without;
  }
  std::snprintf(
      line, sizeof line,
      "all: %d transitions, right with the LiDAR %d (%.1f %%), barometer alone %d (%.1f %%)\n",
      total, with, 100.0 * with / std::max(total, 1), without,
      100.0 * without / std::max(total, 1));
  out << line;
  for (const KindTrial& t : r.trials) {
    if (t.right_with_lidar() && t.right_without()) continue;
    std::snprintf(line, sizeof line,
                  "  wrong or missed: %s %s seed %llu, true %s: LiDAR %s, baro %s\n",
                  t.building.c_str(), t.scenario.c_str(), static_cast<unsigned long long>(t.seed),
                  t.true_kind.c_str(), t.found_with_lidar ? to_string(t.with_lidar.kind) : "missed",
                  t.found_without ? to_string(t.without.kind) : "missed");
    out << line;
  }
  return out.str();
}

std::string transition_kinds_json(const TransitionKindsResult& r) {
  nlohmann::json j;
  j["format"] = "munes-eval-transition-kinds/1";
  j["rows"] = nlohmann::json::array();
  for (const KindSummaryRow& row : r.rows)
    j["rows"].push_back({{"building", row.building},
                         {"scenario", row.scenario},
                         {"runs", row.runs},
                         {"transitions", row.transitions},
                         {"extra", row.extra},
                         {"right_with_lidar", row.right_with_lidar},
                         {"right_barometer_only", row.right_without},
                         {"right_msd_rule", row.right_msd_rule}});
  j["trials"] = nlohmann::json::array();
  for (const KindTrial& t : r.trials) {
    nlohmann::json o{
        {"building", t.building},          {"scenario", t.scenario},   {"seed", t.seed},
        {"true_kind", t.true_kind},        {"t_start_s", t.t_start_s}, {"t_end_s", t.t_end_s},
        {"msd_rule_kind", t.msd_rule_kind}};
    o["with_lidar"] =
        t.found_with_lidar ? baro::transitions_json({t.with_lidar})[0] : nlohmann::json();
    o["barometer_only"] =
        t.found_without ? baro::transitions_json({t.without})[0] : nlohmann::json();
    j["trials"].push_back(o);
  }
  return j.dump(2) + "\n";
}

}  // namespace munes::eval
