#include "munes/eval/baro_real.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "munes/baro/baro_json.hpp"
#include "munes/baro/pressure_unit.hpp"
#include "munes/core/error.hpp"
#include "munes/io/pressure_csv.hpp"

namespace munes::eval {
namespace {

struct TrialData {
  BaroRealTrial trial;
  std::vector<PressureSample> samples;
  baro::SampleReport reader;
};

// <building>_<trial>_<startFloor>_<endFloor>
bool parse_name(const std::string& stem, BaroRealTrial& t) {
  std::vector<std::string> parts;
  std::stringstream ss(stem);
  for (std::string p; std::getline(ss, p, '_');) parts.push_back(p);
  if (parts.size() != 4) return false;
  try {
    t.start_floor = std::stoi(parts[2]);
    t.end_floor = std::stoi(parts[3]);
  } catch (const std::exception&) {
    return false;
  }
  t.name = stem;
  t.building = parts[0];
  return true;
}

std::vector<TrialData> load_trials(const std::string& dir, const BaroRealOptions& o) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw InputError("no data directory " + dir);
  io::PressureCsvOptions csv;
  csv.time_column = o.time_column;
  csv.pressure_column = o.pressure_column;
  csv.pascal_per_unit = baro::pascal_per_unit(baro::parse_pressure_unit(o.pressure_unit));
  std::vector<TrialData> trials;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".csv") continue;
    TrialData d;
    if (!parse_name(entry.path().stem().string(), d.trial)) continue;
    io::PressureCsv file = io::read_pressure_csv(entry.path().string(), csv);
    d.samples = std::move(file.samples);
    d.reader.read = file.rows;
    d.reader.missing = file.missing;
    trials.push_back(std::move(d));
  }
  if (trials.empty()) throw InputError("no <building>_<trial>_<start>_<end>.csv files in " + dir);
  std::sort(trials.begin(), trials.end(),
            [](const TrialData& a, const TrialData& b) { return a.trial.name < b.trial.name; });
  return trials;
}

// The floor table the other trials of the building teach: the start floor at
// 0 m and each end floor at the median end altitude of the trials that went there.
baro::FloorTable learn_table(const std::vector<TrialData>& trials, std::size_t left_out,
                             int& trials_used) {
  const BaroRealTrial& target = trials[left_out].trial;
  std::map<int, std::vector<double>> altitudes;
  trials_used = 0;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const BaroRealTrial& t = trials[i].trial;
    if (i == left_out || t.building != target.building || t.start_floor != target.start_floor)
      continue;
    altitudes[t.end_floor].push_back(t.end_altitude_m);
    ++trials_used;
  }
  std::vector<baro::FloorEntry> floors{{target.start_floor, 0.0, 0, true}};
  for (auto& [index, values] : altitudes) {
    if (index == target.start_floor) continue;
    std::sort(values.begin(), values.end());
    const std::size_t m = values.size() / 2;
    const double median = values.size() % 2 ? values[m] : 0.5 * (values[m - 1] + values[m]);
    floors.push_back({index, median, 0, true});
  }
  return baro::FloorTable(floors);
}

std::vector<BaroRealTrip> trip_spreads(const std::vector<BaroRealTrial>& trials) {
  std::map<std::tuple<std::string, int, int>, std::vector<double>> groups;
  for (const BaroRealTrial& t : trials)
    groups[{t.building, t.start_floor, t.end_floor}].push_back(t.end_altitude_m);
  std::vector<BaroRealTrip> trips;
  for (const auto& [key, values] : groups) {
    BaroRealTrip trip;
    std::tie(trip.building, trip.start_floor, trip.end_floor) = key;
    trip.trials = static_cast<int>(values.size());
    double sum = 0, sum2 = 0;
    for (double v : values) sum += v, sum2 += v * v;
    trip.mean_end_altitude_m = sum / values.size();
    trip.std_end_altitude_m = std::sqrt(
        std::max(0.0, sum2 / values.size() - trip.mean_end_altitude_m * trip.mean_end_altitude_m));
    trip.min_end_altitude_m = *std::min_element(values.begin(), values.end());
    trip.max_end_altitude_m = *std::max_element(values.begin(), values.end());
    trips.push_back(trip);
  }
  return trips;
}

}  // namespace

BaroRealReport evaluate_baro_real(const std::string& dir, const BaroRealOptions& options) {
  std::vector<TrialData> trials = load_trials(dir, options);
  BaroRealReport report;
  report.fixed_storey_m = options.fixed_storey_m;

  // Pass 1: each trial alone, no table: its end altitude above the start.
  for (TrialData& d : trials) {
    baro::BaroOptions o = options.baro;
    o.method = baro::FloorMethod::kPlateau;
    o.start_floor = d.trial.start_floor;
    o.known_floors = {};
    const baro::BaroResult r = baro::process_pressure(d.samples, o, d.reader);
    d.trial.samples = r.samples;
    d.trial.end_altitude_m = r.track.final_altitude_m;
    d.trial.fixed_storey_floor =
        d.trial.start_floor +
        static_cast<int>(std::lround(r.track.final_altitude_m / options.fixed_storey_m));
  }
  // Pass 2: leave one out, label with the table the others teach.
  int exact = 0, threshold_exact = 0, fixed_exact = 0;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    BaroRealTrial& t = trials[i].trial;
    baro::BaroOptions o = options.baro;
    o.start_floor = t.start_floor;
    o.known_floors = learn_table(trials, i, t.trials_in_table);
    o.method = baro::FloorMethod::kPlateau;
    const baro::BaroResult plateau = baro::process_pressure(trials[i].samples, o, trials[i].reader);
    t.predicted_floor = plateau.track.final_floor;
    t.transitions = plateau.track.transitions;
    o.method = baro::FloorMethod::kThreshold;
    t.threshold_floor =
        baro::process_pressure(trials[i].samples, o, trials[i].reader).track.final_floor;
    exact += t.predicted_floor == t.end_floor;
    threshold_exact += t.threshold_floor == t.end_floor;
    fixed_exact += t.fixed_storey_floor == t.end_floor;
  }
  for (const TrialData& d : trials) report.trials.push_back(d.trial);
  const double n = static_cast<double>(trials.size());
  report.exact_share = exact / n;
  report.threshold_exact_share = threshold_exact / n;
  report.fixed_storey_exact_share = fixed_exact / n;
  report.trips = trip_spreads(report.trials);
  return report;
}

std::string baro_real_json(const BaroRealReport& report) {
  nlohmann::json j;
  j["exact_share"] = report.exact_share;
  j["threshold_exact_share"] = report.threshold_exact_share;
  j["fixed_storey_exact_share"] = report.fixed_storey_exact_share;
  j["fixed_storey_m"] = report.fixed_storey_m;
  j["trials"] = nlohmann::json::array();
  for (const BaroRealTrial& t : report.trials) {
    nlohmann::json tj = {{"name", t.name},
                         {"building", t.building},
                         {"start_floor", t.start_floor},
                         {"end_floor", t.end_floor},
                         {"predicted_floor", t.predicted_floor},
                         {"threshold_floor", t.threshold_floor},
                         {"fixed_storey_floor", t.fixed_storey_floor},
                         {"end_altitude_m", t.end_altitude_m},
                         {"trials_in_table", t.trials_in_table},
                         {"samples_read", t.samples.read},
                         {"samples_rejected", t.samples.rejected()},
                         {"transitions", baro::transitions_json(t.transitions)}};
    j["trials"].push_back(tj);
  }
  j["trips"] = nlohmann::json::array();
  for (const BaroRealTrip& t : report.trips)
    j["trips"].push_back({{"building", t.building},
                          {"start_floor", t.start_floor},
                          {"end_floor", t.end_floor},
                          {"trials", t.trials},
                          {"mean_end_altitude_m", t.mean_end_altitude_m},
                          {"std_end_altitude_m", t.std_end_altitude_m},
                          {"min_end_altitude_m", t.min_end_altitude_m},
                          {"max_end_altitude_m", t.max_end_altitude_m}});
  return j.dump(2);
}

std::string baro_real_text(const BaroRealReport& report) {
  std::string s;
  char line[256];
  std::snprintf(line, sizeof line, "%-16s %5s %5s %7s %6s %6s %9s  %s\n", "trial", "truth", "munes",
                "thresh", "3.55m", "dz_m", "rejected", "transitions");
  s += line;
  for (const BaroRealTrial& t : report.trials) {
    std::string kinds;
    for (const baro::Transition& tr : t.transitions)
      kinds += std::to_string(tr.from_floor) + "->" + std::to_string(tr.to_floor) + " " +
               baro::to_string(tr.kind) + "  ";
    std::snprintf(line, sizeof line, "%-16s %5d %5d %7d %6d %6.2f %9llu  %zu: %s\n", t.name.c_str(),
                  t.end_floor, t.predicted_floor, t.threshold_floor, t.fixed_storey_floor,
                  t.end_altitude_m, static_cast<unsigned long long>(t.samples.rejected()),
                  t.transitions.size(), kinds.c_str());
    s += line;
  }
  s += "\nend altitude per trip (no table):\n";
  for (const BaroRealTrip& t : report.trips) {
    std::snprintf(
        line, sizeof line,
        "  %-5s %3d -> %3d  %2d trials  mean %6.2f m  std %5.2f m  range %6.2f .. %6.2f m\n",
        t.building.c_str(), t.start_floor, t.end_floor, t.trials, t.mean_end_altitude_m,
        t.std_end_altitude_m, t.min_end_altitude_m, t.max_end_altitude_m);
    s += line;
  }
  const std::size_t n = report.trials.size();
  auto count = [&](double share) { return static_cast<int>(std::lround(share * n)); };
  std::snprintf(line, sizeof line,
                "\nexact end floor, leave-one-out learned tables: plateau %d/%zu (%.1f %%), "
                "threshold %d/%zu (%.1f %%); fixed %.2f m storey %d/%zu (%.1f %%)\n",
                count(report.exact_share), n, 100 * report.exact_share,
                count(report.threshold_exact_share), n, 100 * report.threshold_exact_share,
                report.fixed_storey_m, count(report.fixed_storey_exact_share), n,
                100 * report.fixed_storey_exact_share);
  s += line;
  return s;
}

}  // namespace munes::eval
