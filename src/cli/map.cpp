// `munes map --bag FILE --out DIR`: the multifloor map of one recording, as
// the map folder `munes plan --map DIR` reads (include/munes/io/map_folder.hpp).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "bag_stream.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "map_recording.hpp"
#include "mount.hpp"
#include "munes/core/error.hpp"
#include "munes/core/stamp_outliers.hpp"
#include "munes/eval/map_folder_evaluation.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/map_folder.hpp"
#include "munes/io/result_bag.hpp"
#include "munes/mapping/mapper.hpp"
#include "progress.hpp"

namespace munes::cli {
namespace {
namespace fs = std::filesystem;

void warn(const std::string& m) { std::fprintf(stderr, "munes: warning: %s\n", m.c_str()); }

void check_output_folder(const MapOptions& o) {
  std::error_code ec;
  if (fs::exists(o.out, ec) && !fs::is_directory(o.out, ec))
    throw InputError("--out '" + o.out + "' exists and is not a folder");
  if (fs::equivalent(o.out, o.bag, ec)) throw InputError("--out must not be the input bag");
  if (fs::is_directory(o.out, ec) && !fs::is_empty(o.out, ec) && !o.force)
    throw InputError("output folder '" + o.out + "' exists and is not empty (--force overwrites)");
  if (!o.out_bag.empty()) {
    if (fs::equivalent(o.out_bag, o.bag, ec))
      throw InputError("--out-bag must not be the input bag");
    io::check_output_file(o.out_bag, {}, "--out-bag");
    if (fs::exists(o.out_bag, ec) && !o.force)
      throw InputError("--out-bag '" + o.out_bag + "' exists (--force overwrites)");
  }
}

nlohmann::json summary_json(const mapping::MapResult& r, double wall_s, double recording_s,
                            bool interrupted, const io::BagReadReport& bag) {
  const mapping::MappingSummary& s = r.summary;
  nlohmann::json floors = nlohmann::json::array();
  for (const io::MapFloor& f : r.folder.floors)
    floors.push_back({{"index", f.index}, {"altitude_m", f.altitude_m}, {"tilt_deg", f.tilt_deg}});
  return {{"format", "munes.map-summary/1"},
          {"frame", "map"},
          {"scans", s.scans},
          {"skipped_scans", s.skipped_scans},
          {"skipped_messages", bag.skipped_messages},
          {"keyframes", s.keyframes},
          {"map_points", s.map_points},
          {"ground_points", s.ground_points},
          {"pressure_samples", s.pressure_samples},
          {"pressure_gaps", s.pressure_gaps},
          {"used_pressure", s.used_pressure},
          {"floors", floors},
          {"transitions", s.transitions},
          {"elevators", s.elevators},
          {"stairs", s.stairs},
          {"sensor_height_m", s.sensor_height_m},
          {"factors",
           {{"relative", s.factors.relative},
            {"prior", s.factors.prior},
            {"on_floor", s.factors.on_floor},
            {"altitude_difference", s.factors.altitude_difference},
            {"altitude", s.factors.altitude},
            {"heading", s.factors.heading},
            {"loop", s.factors.loop}}},
          {"loops",
           {{"enabled", r.folder.loops.has_value()},
            {"queries", s.loop_queries},
            {"candidates", s.loop_candidates},
            {"accepted", s.loops_accepted},
            {"accepted_by_source",
             {{"position", s.loops_accepted_by_position},
              {"scan_context", s.loops_accepted - s.loops_accepted_by_position}}},
            {"query_ms_median", s.loop_query_ms}}},
          {"optimisation",
           {{"iterations", s.optimisation.iterations},
            {"initial_cost", s.optimisation.initial_cost},
            {"final_cost", s.optimisation.final_cost},
            {"converged", s.optimisation.converged}}},
          {"recording_s", recording_s},
          {"odometry_s", s.odometry_s},
          {"finish_s", s.finish_s},
          {"wall_s", wall_s},
          {"real_time_factor", wall_s > 0 ? recording_s / wall_s : 0.0},
          {"interrupted", interrupted},
          {"warnings", s.warnings}};
}

}  // namespace

mapping::MappingConfig mapping_config(const MapOptions& o) {
  mapping::MappingConfig config = o.params.mapping;
  config.use_pressure = !o.no_pressure;
  if (o.no_loops) config.loops.enabled = false;
  config.loops.detector.use_floor_labels = !o.no_floor_labels;
  config.baro.start_floor = o.start_floor;
  if (!o.initial_pose.empty())
    config.first_pose = mount_from_option(o.initial_pose, "--initial-pose");
  return config;
}

MappedRecording map_recording(const MapOptions& o, const mapping::MappingConfig& config) {
  const auto start = std::chrono::steady_clock::now();
  const io::BagInfo info = io::read_bag_info(o.bag);
  std::uint64_t expected = 0, pressure = 0;
  for (const io::BagTopicInfo& t : info.topics) {
    if (t.topic == o.scan_topic) expected = t.count;
    if (t.topic == o.pressure_topic) pressure = t.count;
  }
  if (expected == 0) throw InputError("bag '" + o.bag + "' has no messages on " + o.scan_topic);
  if (pressure == 0 && config.use_pressure)
    warn("bag has no messages on " + o.pressure_topic + ": mapping with the LiDAR alone");

  mapping::Mapper mapper(config, warn);
  Progress progress("map: scans", o.quiet);
  io::BagReadOptions options;
  options.scan_topic = o.scan_topic;
  options.pressure_topic = o.pressure_topic;
  std::optional<InterruptScope> signals(std::in_place);
  MappedRecording out;
  BagStream stream(o.bag, options, config.use_pressure);
  BagStream::Item item;
  StampOutlierFilter<Scan> stamps;
  std::size_t read = 0;
  while (stream.next(&item)) {
    if (signals->requested()) {
      stream.stop();
      out.interrupted = true;
      break;
    }
    if (const auto* p = std::get_if<PressureSample>(&item)) {
      mapper.add_pressure(*p);
      continue;
    }
    if (auto released = stamps.push(std::move(std::get<Scan>(item)))) mapper.add_scan(*released);
    progress.update(++read, expected);
  }
  if (auto last = stamps.finish()) mapper.add_scan(*last);
  progress.finish();
  if (stamps.dropped() > 0)
    warn(std::to_string(stamps.dropped()) + " scans dropped: stamp ahead of the scans after it");
  out.bag = stream.report();
  signals.reset();
  if (out.interrupted)
    warn("interrupted: mapping the " + std::to_string(mapper.scans()) + " scans read");
  for (const std::string& w : out.bag.warnings) warn(w);
  if (out.bag.skipped_messages > 0)
    warn(std::to_string(out.bag.skipped_messages) + " corrupt or unreadable messages skipped");
  progress.note("map: optimising the pose graph and assembling the map");
  out.result = mapper.finish();
  for (const std::string& w : out.result.summary.warnings) warn(w);

  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& trajectory = out.result.folder.trajectory;
  out.recording_s = trajectory.empty() ? 0.0 : trajectory.back().stamp - trajectory.front().stamp;
  out.result.folder.summary_json =
      summary_json(out.result, out.wall_s, out.recording_s, out.interrupted, out.bag).dump(2) +
      "\n";
  return out;
}

namespace {
namespace fs = std::filesystem;

// The map against a simulated recording's truth (`--truth`), as `munes demo` prints it.
void print_evaluation(const io::MapFolder& map, const std::string& truth_dir) {
  const eval::MapFolderEvaluation ev = eval::evaluate_map_folder(map, truth_dir);
  std::printf("floors (altitude above the start floor, mapped | true):\n");
  for (const eval::FloorCheck& f : ev.floors) {
    if (f.found)
      std::printf("  floor %d: %+7.3f m | %+7.3f m\n", f.index, f.mapped_altitude_m,
                  f.true_altitude_m);
    else
      std::printf("  floor %d:  missed   | %+7.3f m\n", f.index, f.true_altitude_m);
  }
  std::printf("transitions (mapped kind | true kind):\n");
  for (const eval::TransitionCheck& t : ev.transitions)
    std::printf("  floor %d -> %d: %-8s | %s\n", t.from_floor, t.to_floor,
                t.mapped_kind.empty() ? "missed" : t.mapped_kind.c_str(), t.true_kind.c_str());
  std::printf("transitions mapped: %zu\n", map.transitions.size());
  std::printf("trajectory: ATE %.3f m RMSE over %zu poses, RPE %.2f %% over 10 m\n",
              ev.trajectory.ate.rmse_m, ev.trajectory.ate.pairs,
              ev.trajectory.rpe.translation_percent);
  std::printf("floor altitudes: largest error %.3f m\n", ev.max_floor_altitude_error_m);
}

}  // namespace

int run_map(const MapOptions& o) {
  check_output_folder(o);
  if (!o.truth_dir.empty() && !fs::is_regular_file(fs::path(o.truth_dir) / "segments.json"))
    throw InputError("--truth '" + o.truth_dir + "' has no segments.json (munes simulate --out)");
  MappedRecording run = map_recording(o, mapping_config(o));
  io::write_map_folder(o.out, run.result.folder);
  if (!o.out_bag.empty()) io::write_result_bag(o.out_bag, run.result.folder);
  if (!o.quiet) {
    const mapping::MappingSummary& s = run.result.summary;
    std::printf(
        "map: %zu scans, %zu keyframes, %zu floors, %zu transitions (%zu elevators, %zu "
        "stairs), %zu map points, %.1f s for %.1f s of recording (%.1fx real time) -> %s\n",
        s.scans, s.keyframes, s.floors, s.transitions, s.elevators, s.stairs, s.map_points,
        run.wall_s, run.recording_s, run.wall_s > 0 ? run.recording_s / run.wall_s : 0.0,
        o.out.c_str());
    for (const io::MapFloor& f : run.result.folder.floors)
      std::printf("  floor %d: altitude %+.3f m, %zu keyframes, tilt %.3f deg\n", f.index,
                  f.altitude_m, f.keyframes, f.tilt_deg);
    if (!o.out_bag.empty()) std::printf("  result bag: %s\n", o.out_bag.c_str());
  }
  if (!o.truth_dir.empty()) print_evaluation(run.result.folder, o.truth_dir);
  return run.interrupted ? kInterrupted : kOk;
}

}  // namespace munes::cli
