#include <cstdio>
#include <functional>
#include <iostream>

#include "commands.hpp"
#include "munes/baro/baro_json.hpp"
#include "munes/baro/baro_pipeline.hpp"
#include "munes/baro/pressure_unit.hpp"
#include "munes/core/error.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/pressure_csv.hpp"
#include "munes/transit/scan_cues.hpp"

namespace munes::cli {
namespace {

std::vector<PressureSample> read_input(const BaroCommandOptions& o, baro::SampleReport& report,
                                       std::vector<transit::ScanCue>& scan_cues) {
  if (!o.csv.empty()) {
    io::PressureCsvOptions csv;
    csv.time_column = o.time_column;
    csv.pressure_column = o.pressure_column;
    csv.pascal_per_unit = baro::pascal_per_unit(baro::parse_pressure_unit(o.pressure_unit));
    io::PressureCsv file = io::read_pressure_csv(o.csv, csv);
    report.read = file.rows;
    report.missing = file.missing;
    return std::move(file.samples);
  }
  if (!o.bag.empty()) {
    std::vector<PressureSample> samples;
    io::BagReadOptions bag;
    bag.pressure_topic = o.pressure_topic;
    bag.scan_topic = o.scan_topic;
    // Scans, when present, add the LiDAR's cues to the kind of each floor change.
    transit::ScanCueTracker cues;
    std::function<void(const Scan&)> on_scan;
    if (!o.no_lidar) on_scan = [&](const Scan& s) { cues.add(s); };
    io::read_bag(o.bag, bag, on_scan, [&](const PressureSample& s) { samples.push_back(s); });
    scan_cues = cues.cues();
    if (samples.empty()) throw InputError(o.bag + " has no messages on " + o.pressure_topic);
    report.read = samples.size();
    return samples;
  }
  throw InputError("munes baro needs --csv FILE or --bag FILE");
}

void print_text(const baro::BaroResult& r, baro::FloorMethod method) {
  const double t0 = r.altitudes.front().stamp;
  std::printf("samples:     %s\n", r.samples.summary().c_str());
  std::printf("method:      %s\n", baro::to_string(method));
  std::printf("floors:\n");
  for (const baro::FloorEntry& f : r.track.floors)
    std::printf("  %4d  %8.2f m  %s%d visits\n", f.index, f.altitude_m, f.known ? "known, " : "",
                f.visits);
  std::printf("transitions: (t relative to the first sample, %.3f)\n", t0);
  for (const baro::Transition& t : r.track.transitions) {
    std::string against;
    for (const std::string& c : t.kind_cues_against) against += (against.empty() ? "" : ", ") + c;
    std::printf(
        "  %8.2f .. %8.2f s  %4d -> %4d  dz %+7.2f m  %-8s  %.2f m/s  confidence %.2f%s%s\n",
        t.t_start - t0, t.t_end - t0, t.from_floor, t.to_floor, t.dz_m, baro::to_string(t.kind),
        t.cruise_speed_mps, t.kind_confidence,
        against.empty() ? "" : "  against: ", against.c_str());
  }
  std::printf("final floor: %d\n", r.track.final_floor);
}

}  // namespace

int run_baro(const BaroCommandOptions& o) {
  if (o.window < 1) throw InputError("--window must be at least 1");
  if (!o.out.empty()) io::check_output_file(o.out, {o.bag, o.csv, o.floors}, "--out");
  baro::BaroOptions options = o.params.mapping.baro;
  options.method = baro::parse_floor_method(o.method);
  options.altimeter.window_samples = static_cast<std::size_t>(o.window);
  options.altimeter.max_window_s = o.window_s;
  options.start_floor = o.start_floor;
  if (!o.floors.empty()) options.known_floors = baro::read_floor_table(o.floors);
  baro::SampleReport report;
  const std::vector<PressureSample> samples = read_input(o, report, options.scan_cues);
  const baro::BaroResult result = baro::process_pressure(samples, options, report);
  for (const std::string& w : result.samples.warnings())  // as munes map warns
    std::fprintf(stderr, "munes: warning: %s\n", w.c_str());
  if (o.json || !o.out.empty()) {
    const std::string text = baro::result_json(result).dump(2) + "\n";
    if (o.out.empty())
      std::cout << text;
    else
      io::write_file_atomically(o.out, text);
    if (o.json) return kOk;
  }
  print_text(result, options.method);
  return kOk;
}

}  // namespace munes::cli
