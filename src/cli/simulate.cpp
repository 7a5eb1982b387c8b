#include "munes/sim/simulate.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <optional>

#include "commands.hpp"
#include "interrupt.hpp"
#include "mount.hpp"
#include "munes/core/error.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/map_folder.hpp"
#include "munes/io/output_folder.hpp"
#include "munes/io/rosbag2_metadata.hpp"
#include "munes/io/tum.hpp"
#include "munes/sim/true_map.hpp"
#include "progress.hpp"
#include "simulate_folder.hpp"

namespace munes::cli {

namespace {

sim::SimulationConfig to_config(const SimulateOptions& o) {
  sim::SimulationConfig c;
  c.scenario = o.scenario;
  if (!o.route.empty()) c.route = sim::load_route(o.route);
  c.seed = o.seed;
  if (!(o.duration >= 0)) throw InputError("--duration must be zero or positive");
  c.duration = o.duration;
  if (!(o.azimuth_step_deg >= 0.1 && o.azimuth_step_deg <= 10))
    throw InputError("--azimuth-step must be between 0.1 and 10 degrees");
  if (!(o.lidar_rate_hz >= 5 && o.lidar_rate_hz <= 20))
    throw InputError("--lidar-rate must be between 5 and 20 Hz (the VLP-16's range)");
  if (!(o.baro_rate_hz > 0 && o.baro_rate_hz <= 200))
    throw InputError("--baro-rate must be in (0, 200] Hz");
  if (!(o.baro_noise_pa >= 0)) throw InputError("--baro-noise must not be negative");
  if (!(o.range_noise_m >= 0)) throw InputError("--range-noise must not be negative");
  c.lidar.azimuth_step_deg = o.azimuth_step_deg;
  c.lidar.rate_hz = o.lidar_rate_hz;
  c.lidar.range_noise_sigma = o.range_noise_m;
  c.barometer.rate_hz = o.baro_rate_hz;
  c.barometer.white_sigma_pa = o.baro_noise_pa;
  c.barometer.clean = o.clean;
  c.mount = mount_from_option(o.mount);
  c.faults = sim::parse_faults(o.faults);
  return c;
}

}  // namespace

SimulationSummary simulate_to_folder(const SimulateOptions& o) {
  const sim::BuildingSpec spec = sim::building_from_name_or_file(o.building);
  const sim::SimulationConfig cfg = to_config(o);
  if (o.out.empty()) throw InputError("--out is required");
  // Each folder is written whole or not at all; a map folder inside the
  // recording's is staged with it.
  io::StagedFolder out(o.out);
  std::optional<io::StagedFolder> map_folder;
  std::string map_dir;
  if (!o.map_out.empty()) {
    if (auto inside = out.staged(o.map_out))
      map_dir = *inside;
    else
      map_dir = map_folder.emplace(o.map_out).dir();
  }
  if (o.format != "ros1" && o.format != "mcap")
    throw InputError("--format " + o.format + ": ros1 or mcap");
  const bool mcap = o.format == "mcap";
  const std::string recording = mcap ? "run.mcap" : "run.bag";
  const auto t_start = std::chrono::steady_clock::now();
  // MCAP as `ros2 bag record` writes it: zstd chunks, in a bag folder.
  io::BagWriter bag(out.dir() + "/" + recording,
                    mcap ? io::BagCompression::Zstd : io::BagCompression::None);
  sim::SimulationSink sink;
  const sim::Motion* motion = nullptr;
  std::optional<sim::TrueMapBuilder> map;
  if (!o.map_out.empty()) map.emplace(spec, cfg);
  sink.on_motion = [&](const sim::Motion& m) { motion = &m; };
  // A scan is recorded when it arrives; its header keeps the sensor's stamp.
  sink.on_scan_received = [&](const Scan& s, double received) {
    bag.write_scan("/velodyne_points", s, received);
    if (map)
      map->add(s, [&](double t) {
        return sim::sensor_pose(*motion, cfg.mount, t - (s.stamp - received) - cfg.epoch);
      });
  };
  sink.on_pressure_received = [&](const PressureSample& p, double received) {
    bag.write_pressure("/pressure", p, received);
  };
  Progress progress("simulate: scans", o.quiet);
  // Interrupted, a simulation leaves nothing: the staging folders go.
  const InterruptScope signals;
  sink.on_progress = [&](std::size_t done, std::size_t all) {
    if (signals.requested()) throw Interrupted();
    progress.update(done, all);
  };
  const sim::SimulationResult r = sim::simulate(spec, cfg, sink);
  bag.close();
  if (mcap) io::write_rosbag2_metadata(out.dir(), {recording});
  io::write_tum(out.dir() + "/groundtruth.tum", r.ground_truth);
  io::write_file_atomically(out.dir() + "/segments.json", sim::segments_json(spec, cfg, r));
  io::write_file_atomically(out.dir() + "/building.yaml", sim::building_to_yaml(spec));
  if (map) io::write_map_folder(map_dir, map->finish(r));
  if (map_folder) map_folder->check();  // before the recording's folder is put in place
  out.commit();
  if (map_folder) map_folder->commit();
  progress.finish();
  SimulationSummary s;
  s.duration = r.motion.duration;
  s.scans = r.scans;
  s.points = r.points;
  s.pressure = r.pressure_samples;
  s.floors = r.floors_visited;
  for (const auto& seg : r.motion.segments)
    if (seg.kind != "floor") s.transitions[seg.kind]++;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return s;
}

namespace {

void print_summary(const SimulateOptions& o, const SimulationSummary& s) {
  std::printf("building:         %s\n", o.building.c_str());
  if (o.route.empty())
    std::printf("scenario:         %s (seed %llu)\n", o.scenario.c_str(), o.seed);
  else
    std::printf("route:            %s\n", o.route.c_str());
  std::printf("duration:         %.1f s\n", s.duration);
  std::printf("scans:            %zu (%.0f points a scan)\n", s.scans,
              s.scans ? static_cast<double>(s.points) / s.scans : 0.0);
  std::printf("pressure samples: %zu\n", s.pressure);
  std::string floors;
  for (int f : s.floors) floors += (floors.empty() ? "" : " -> ") + std::to_string(f);
  std::printf("floors visited:   %s\n", floors.c_str());
  std::printf("transitions:      %d by stairs, %d by elevator\n",
              s.transitions.count("stairs") ? s.transitions.at("stairs") : 0,
              s.transitions.count("elevator") ? s.transitions.at("elevator") : 0);
  if (!o.faults.empty()) {
    std::string faults;
    for (const std::string& f : o.faults) faults += (faults.empty() ? "" : ", ") + f;
    std::printf("sensor faults:    %s\n", faults.c_str());
  }
  std::printf("output:           %s/{%s, groundtruth.tum, segments.json, building.yaml}\n",
              o.out.c_str(), o.format == "mcap" ? "run.mcap, metadata.yaml" : "run.bag");
  std::printf("simulated in:     %.1f s\n", s.seconds);
}

}  // namespace

int run_simulate(const SimulateOptions& o) {
  const SimulationSummary s = simulate_to_folder(o);
  if (!o.quiet) print_summary(o, s);
  return kOk;
}

}  // namespace munes::cli
