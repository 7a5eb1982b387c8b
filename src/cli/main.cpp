// The one `munes` binary. CLI11 lives only in this translation unit; every
// subcommand is a plain function in commands.hpp.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"
#include "interrupt.hpp"
#include "munes/core/error.hpp"
#include "munes/core/version.hpp"
#include "munes/sim/building.hpp"
#include "option_defaults.hpp"
#include "report.hpp"

namespace {

void one_line_error(const std::string& what) {
  std::string line = what;
  for (char& c : line)
    if (c == '\n') c = ' ';
  std::fprintf(stderr, "munes: error: %s\n", line.c_str());
}

// The simulator's presets, as the help names them.
std::string preset_list() {
  std::string out;
  for (const std::string& name : munes::sim::preset_names())
    out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

// -q/--quiet and -v/--verbose on every subcommand: --quiet keeps a command's
// own field where it has one (no progress, no summary) and lowers the log
// level to errors everywhere; --verbose logs debug messages.
void add_verbosity(CLI::App* cmd) {
  for (CLI::App* sub : cmd->get_subcommands([](CLI::App*) { return true; })) add_verbosity(sub);
  if (cmd->get_parent() == nullptr) return;
  auto quiet = [](std::int64_t) { spdlog::set_level(spdlog::level::err); };
  if (CLI::Option* q = cmd->get_option_no_throw("--quiet"))
    q->each([](const std::string&) { spdlog::set_level(spdlog::level::err); });
  else
    cmd->add_flag_function("-q,--quiet", quiet, "print only the results and errors");
  if (!cmd->get_option_no_throw("--verbose"))
    cmd->add_flag_function(
        "-v,--verbose", [](std::int64_t) { spdlog::set_level(spdlog::level::debug); },
        "log debug messages");
}

int main(int argc, char** argv) {
  using namespace munes::cli;
  // --config FILE is read before the flags, so that a flag given overrides it.
  munes::config::Parameters params;
  try {
    params = parameters_from_arguments(argc, argv);
  } catch (const munes::InputError& e) {
    one_line_error(e.what());
    return kInputError;
  }
  std::string config_file;  // parsed again by CLI11 only to accept the flag
  auto add_config = [&](CLI::App* cmd) {
    cmd->add_option("--config", config_file,
                    "YAML parameters (munes config dump writes them); flags given override it");
  };
  CLI::App app{"munes: multifloor mapping and navigation including elevators and stairs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("munes ") + munes::kVersion);

  int code = kOk;

  // munes bag info
  auto* bag = app.add_subcommand("bag", "inspect ROS1 bags");
  bag->require_subcommand(1);
  BagInfoOptions bag_info;
  auto* info = bag->add_subcommand("info", "topics, types, counts, duration and rates");
  info->add_option("file", bag_info.path, "ROS1 bag or MCAP file")->required();
  info->add_flag("--json", bag_info.json, "print JSON");
  info->callback([&] { code = run_bag_info(bag_info); });

  // munes simulate
  SimulateOptions sim;
  auto* simulate = app.add_subcommand(
      "simulate", "simulate a recording (ROS1 bag or ROS 2 MCAP) with ground truth");
  simulate->add_option("--scenario", sim.scenario, "stairs | elevator | same-floor | tour")
      ->capture_default_str();
  simulate->add_option("--route", sim.route, "YAML route (start and steps) instead of a scenario");
  simulate->add_option("--building", sim.building, "preset (" + preset_list() + ") or YAML spec")
      ->capture_default_str();
  simulate->add_option("--seed", sim.seed, "random seed")->capture_default_str();
  simulate->add_option("--duration", sim.duration, "stretch or cut the run to this length [s]");
  simulate->add_option("--out", sim.out, "output folder")->required();
  simulate->add_flag("--clean", sim.clean, "barometer without drift, zone offsets or transients");
  simulate->add_option("--azimuth-step", sim.azimuth_step_deg, "LiDAR azimuth step [deg]")
      ->capture_default_str();
  simulate->add_option("--lidar-rate", sim.lidar_rate_hz, "LiDAR rotation rate [Hz]")
      ->capture_default_str();
  simulate->add_option("--range-noise", sim.range_noise_m, "LiDAR range noise sigma [m]")
      ->capture_default_str();
  simulate->add_option("--baro-rate", sim.baro_rate_hz, "barometer rate [Hz]")
      ->capture_default_str();
  simulate->add_option("--baro-noise", sim.baro_noise_pa, "barometer white noise sigma [Pa]")
      ->capture_default_str();
  simulate->add_option("--mount", sim.mount, "LiDAR on the robot: x y z [m] roll pitch yaw [deg]")
      ->expected(6)
      ->delimiter(',');
  simulate->add_option(
      "--map-out", sim.map_out,
      "also write a map folder (map.pcd, ground.pcd, ...) built at the true poses");
  simulate->add_option("--fault", sim.faults,
                       "a sensor fault (repeatable), times in s from the start: baro-none, "
                       "baro-dropout:T0:T1, baro-stuck:T0:T1, baro-front:HPA_PER_H, "
                       "baro-clock-jump:T:STEP, scan-gap:T0:T1, lidar-fov:DEG, "
                       "scan-clock-jump:T:STEP");
  simulate
      ->add_option("--format", sim.format,
                   "ros1 (run.bag) or mcap (ROS 2: run.mcap, zstd, and metadata.yaml)")
      ->capture_default_str();
  simulate->add_flag("-q,--quiet", sim.quiet, "print nothing");
  simulate->callback([&] { code = run_simulate(sim); });

  // munes demo
  DemoOptions demo = demo_options(params);
  auto* demo_cmd = app.add_subcommand(
      "demo", "the whole system on a simulated tour of the paper's building: map, plans, report");
  demo_cmd->add_option("--out", demo.out, "output folder")->capture_default_str();
  demo_cmd->add_option("--format", demo.format, "the recording: ros1 (run.bag) or mcap (ROS 2)")
      ->capture_default_str();
  demo_cmd->add_flag("-q,--quiet", demo.quiet, "print nothing but errors");
  add_config(demo_cmd);
  demo_cmd->callback([&] { code = run_demo(demo); });

  // munes config dump
  auto* config_cmd = app.add_subcommand("config", "the parameters of every stage");
  config_cmd->require_subcommand(1);
  auto* dump = config_cmd->add_subcommand(
      "dump", "print every parameter with its default and a comment (YAML, as --config reads)");
  add_config(dump);
  dump->callback([&] { code = run_config_dump(params); });

  // munes report
  ReportOptions report;
  auto* report_cmd =
      app.add_subcommand("report", "one self-contained HTML page of a map, its routes and errors");
  report_cmd->add_option("--map", report.map_dir, "map folder (munes map)")->required();
  report_cmd->add_option("--plan", report.plans, "itinerary JSON (munes plan --json); repeatable");
  report_cmd->add_option("--truth", report.truth_dir,
                         "ground-truth folder (munes simulate --out) for the evaluation tables");
  report_cmd->add_option("--out", report.out, "HTML file to write")->required();
  report_cmd->add_option("--max-points", report.max_points, "points in the 3D view at most")
      ->capture_default_str();
  report_cmd->add_option(
      "--three-dir", report.three_dir,
      "three.js folder (default $MUNES_THREE_DIR or /usr/share/javascript/three)");
  report_cmd->add_flag("--force", report.force, "overwrite an existing file");
  report_cmd->add_flag("-q,--quiet", report.quiet, "print nothing but errors");
  report_cmd->callback([&] { code = run_report(report); });
  // munes eval <what>: a parent so that other evaluations join as siblings.
  auto* eval = app.add_subcommand("eval", "evaluate results against ground truth");
  eval->require_subcommand(1);
  EvalTrajOptions eval_traj;
  auto* traj = eval->add_subcommand("traj", "ATE and KITTI-style RPE of a TUM trajectory");
  traj->add_option("--gt", eval_traj.ground_truth, "ground-truth trajectory (TUM)")->required();
  traj->add_option("--est", eval_traj.estimate, "estimated trajectory (TUM)")->required();
  traj->add_option("--segment", eval_traj.segment_lengths_m,
                   "RPE segment length along the path [m]; repeat for several")
      ->capture_default_str();
  traj->add_option("--max-gap", eval_traj.max_gap_s,
                   "longest ground-truth interval to interpolate across [s]")
      ->capture_default_str();
  traj->add_flag("--align-scale", eval_traj.align_scale, "align with scale too (Sim(3))");
  traj->add_flag("--json", eval_traj.json, "print JSON");
  traj->callback([&] { code = run_eval_traj(eval_traj); });
  // munes baro
  BaroCommandOptions baro = baro_options(params);
  auto* baro_cmd =
      app.add_subcommand("baro", "floors and stairs/elevator transitions from pressure");
  auto* baro_csv = baro_cmd->add_option("--csv", baro.csv, "pressure log in CSV");
  auto* baro_bag = baro_cmd->add_option("--bag", baro.bag,
                                        "ROS1 bag or MCAP file with sensor_msgs/FluidPressure");
  baro_csv->excludes(baro_bag);
  baro_cmd->add_option("--pressure-topic", baro.pressure_topic, "bag topic")->capture_default_str();
  baro_cmd
      ->add_option("--scan-topic", baro.scan_topic, "LiDAR topic for the stairs-or-elevator cues")
      ->capture_default_str();
  baro_cmd->add_flag("--no-lidar", baro.no_lidar,
                     "tell stairs from elevators by vertical speed only");
  baro_cmd->add_option("--time-column", baro.time_column, "CSV column: seconds or ISO-8601")
      ->capture_default_str();
  baro_cmd->add_option("--pressure-column", baro.pressure_column, "CSV pressure column")
      ->capture_default_str();
  baro_cmd->add_option("--pressure-unit", baro.pressure_unit, "Pa, hPa or kPa")
      ->capture_default_str();
  baro_cmd->add_option("--floors", baro.floors, "known floor table (floors.json)");
  baro_cmd->add_option("--start-floor", baro.start_floor, "floor index at the start")
      ->capture_default_str();
  baro_cmd->add_option("--method", baro.method, "threshold | plateau")->capture_default_str();
  baro_cmd->add_option("--window", baro.window, "N samples averaged for mu_P (Eq. 1)")
      ->capture_default_str();
  baro_cmd->add_option("--window-s", baro.window_s, "the mu_P window spans at most this [s]")
      ->capture_default_str();
  baro_cmd->add_flag("--json", baro.json, "write JSON");
  baro_cmd->add_option("--out", baro.out, "JSON output file (default stdout)");
  add_config(baro_cmd);
  baro_cmd->callback([&] { code = run_baro(baro); });

  EvalBaroSimOptions eval_baro;
  auto* baro_sim = eval->add_subcommand(
      "baro", "floor labels and transitions from the barometer on simulated scenarios");
  baro_sim->add_option("--buildings", eval_baro.buildings, "building presets")
      ->capture_default_str();
  baro_sim->add_option("--scenarios", eval_baro.scenarios, "scenarios")->capture_default_str();
  baro_sim->add_option("--seeds", eval_baro.seeds, "trials per scenario (seeds 1..N)")
      ->capture_default_str();
  baro_sim->add_flag("--clean", eval_baro.clean, "barometer without systematic effects");
  baro_sim->add_flag("--json", eval_baro.json, "print JSON");
  baro_sim->callback([&] { code = run_eval_baro_sim(eval_baro); });
  EvalKindsOptions eval_kinds;
  auto* kinds = eval->add_subcommand(
      "kinds", "stairs or elevator on simulated runs, with the LiDAR's cues and without");
  kinds->add_option("--buildings", eval_kinds.buildings,
                    "building presets or YAML specs (default: every preset)");
  kinds->add_option("--scenarios", eval_kinds.scenarios, "stairs, elevator, tour")
      ->capture_default_str();
  kinds->add_option("--seeds", eval_kinds.seeds, "runs per scenario")->capture_default_str();
  kinds->add_option("--first-seed", eval_kinds.first_seed, "seed of the first run")
      ->capture_default_str();
  kinds->add_option("--azimuth-step", eval_kinds.azimuth_step_deg, "LiDAR azimuth step [deg]")
      ->capture_default_str();
  kinds
      ->add_option("--mount", eval_kinds.mount,
                   "LiDAR on the robot: x y z [m] roll pitch yaw [deg]")
      ->expected(6)
      ->delimiter(',');
  kinds->add_flag("--json", eval_kinds.json, "print JSON with every transition's cues");
  kinds->callback([&] { code = run_eval_kinds(eval_kinds); });
  EvalBaroRealOptions eval_baro_real;
  auto* baro_real = eval->add_subcommand("baro-real", "floor labels on the real NYC phone trials");
  baro_real->add_option("--data", eval_baro_real.data, "directory of the trial CSV files");
  baro_real->add_flag("--json", eval_baro_real.json, "print JSON");
  baro_real->callback([&] { code = run_eval_baro_real(eval_baro_real); });

  // munes plan / munes tour
  auto add_navigation = [](CLI::App* cmd, NavigationOptions& n) {
    cmd->add_option("--building", n.building, "building spec: preset name or YAML file");
    cmd->add_option("--map", n.map_dir, "map folder (munes simulate --map-out, munes map)");
    cmd->add_option("--robot-radius", n.robot_radius, "--map: clearance from obstacles [m]")
        ->capture_default_str();
    cmd->add_option("--max-ground-ring", n.max_ground_ring, "--map: highest ground ring")
        ->capture_default_str();
    cmd->add_option("--voxels", n.voxels, "voxel CSV (x,y,z,kind)");
    cmd->add_option("--voxel-size", n.voxel_size, "voxel size [m]")->capture_default_str();
    cmd->add_option("--elevator", n.elevators, "ID=FLOOR: floor where that car waits (repeatable)");
    cmd->add_flag("--call-ahead", n.call_ahead, "call the car when the robot starts walking");
    cmd->add_flag("--no-stairs", n.no_stairs, "forbid stairs (wheeled robot)");
    cmd->add_option("--robot-speed", n.robot_speed, "V_rbt [m/s]")->capture_default_str();
    cmd->add_option("--elevator-speed", n.elevator_speed, "V_elv [m/s]")->capture_default_str();
    cmd->add_option("--stairs-speed", n.stairs_speed, "along the slope [m/s], 0 = robot speed");
    cmd->add_option("--door-time", n.door_time, "seconds per elevator door event (0 = off)");
    cmd->add_flag("--json", n.json, "print JSON");
    cmd->add_option("--svg", n.svg_dir, "write per-floor top views with the route to DIR");
  };
  PlanOptions plan;
  plan.nav = navigation_options(params);
  auto* plan_cmd =
      app.add_subcommand("plan", "fastest route between two places, by elevator or stairs");
  add_navigation(plan_cmd, plan.nav);
  plan_cmd->add_option("--from", plan.from, "start F:x,y")->required();
  plan_cmd->add_option("--to", plan.to, "goal F:x,y")->required();
  add_config(plan_cmd);
  plan_cmd->callback([&] { code = run_plan(plan); });
  TourCliOptions tour;
  tour.nav = navigation_options(params);
  auto* tour_cmd = app.add_subcommand("tour", "visit several places in the fastest order (MF-TSP)");
  add_navigation(tour_cmd, tour.nav);
  tour_cmd->add_option("--stops", tour.stops_file, "YAML with stops: [\"F:x,y\", ...]")->required();
  tour_cmd->add_option("--order", tour.order, "optimal | fixed")->capture_default_str();
  tour_cmd->add_flag("--return", tour.return_to_start, "return to the first stop");
  add_config(tour_cmd);
  tour_cmd->callback([&] { code = run_tour(tour); });
  EvalPaperOptions eval_paper;
  auto* epaper = eval->add_subcommand("paper", "the paper's tables beside munes' figures");
  epaper->add_option("--table", eval_paper.table,
                     "1 (elevation errors) or 2 (loop detection); none: both");
  epaper->add_option("--trials", eval_paper.trials, "trials per case")->capture_default_str();
  epaper->add_option("--azimuth-step", eval_paper.azimuth_step_deg, "LiDAR azimuth step [deg]")
      ->capture_default_str();
  epaper->add_flag("--json", eval_paper.json, "print JSON");
  epaper->add_flag("-q,--quiet", eval_paper.quiet, "no progress lines");
  epaper->callback([&] { code = run_eval_paper(eval_paper); });

  EvalMapOptions eval_map = eval_map_options(params);
  auto* emap = eval->add_subcommand("map", "map simulated runs and compare with the ground truth");
  emap->add_option("--buildings", eval_map.buildings, "presets or YAML specs")
      ->capture_default_str();
  emap->add_option("--scenarios", eval_map.scenarios, "stairs elevator same-floor tour")
      ->capture_default_str();
  emap->add_option("--seeds", eval_map.seeds, "runs per building and scenario")
      ->capture_default_str();
  emap->add_option("--first-seed", eval_map.first_seed, "seed of the first run")
      ->capture_default_str();
  emap->add_option("--azimuth-step", eval_map.azimuth_step_deg, "LiDAR azimuth step [deg]")
      ->capture_default_str();
  emap->add_option("--mount", eval_map.mount,
                   "sensor pose on the robot: x y z [m] roll pitch yaw [deg]")
      ->expected(6)
      ->delimiter(',');
  emap->add_flag_callback(
      "--no-loops", [&] { eval_map.loops = false; },
      "no loop closure (on by default: by position and Scan Context per floor)");
  emap->add_flag("--loops", eval_map.loops, "loop closure, the default (kept for scripts)");
  emap->add_flag("--routes", eval_map.routes,
                 "also plan between the places each run stood on, on its map and on the building "
                 "(defaults, no stairs, cars on either floor), as `munes eval routes` does");
  emap->add_flag("--json", eval_map.json, "print JSON (every run)");
  emap->add_flag("-q,--quiet", eval_map.quiet, "no progress lines");
  add_config(emap);
  emap->callback([&] { code = run_eval_map(eval_map); });

  EvalRoutesOptions eval_routes;
  eval_routes.params = params;
  auto* eroutes = eval->add_subcommand(
      "routes", "routes between a recording's places on map folders against its building spec");
  eroutes->add_option("--recording", eval_routes.recording, "munes simulate --out folder")
      ->required();
  eroutes->add_option("--map", eval_routes.maps, "map folder (repeatable)")->required();
  eroutes->add_option("--places", eval_routes.places, "places per floor")->capture_default_str();
  eroutes->add_flag("--json", eval_routes.json, "print JSON (munes.route-check/1, every route)");
  eroutes->footer(
      "Places: on each floor, the true sensor x,y (the robot's feet) at the middle of the "
      "longest stays (still within 0.1 m for at least 1 s, outside floor changes), at least 2 m "
      "apart; a floor with fewer stays gets the points of its walked path farthest from those "
      "chosen. Every place is paired with every place on another floor, both ways, and each "
      "pair planned 4 ways: defaults (cars where each map keeps them), no-stairs, "
      "cars-at-start and cars-at-goal (every car serving that floor waits there). The "
      "building's spec is the reference; a case it cannot plan is left out, a route a map "
      "cannot find is not within 1.10x. A place off a map's free voxels is moved to the "
      "nearest within 0.75 m, else that map has no route from or to it.\n");
  add_config(eroutes);
  eroutes->callback([&] { code = run_eval_routes(eval_routes); });

  EvalOdometryOptions eval_odom;
  auto* eodom = eval->add_subcommand(
      "odometry", "simulate runs and evaluate the LiDAR odometry (RPE, stairs, elevator)");
  eodom->add_option("--buildings", eval_odom.buildings, "presets or YAML specs")
      ->capture_default_str();
  eodom->add_option("--scenarios", eval_odom.scenarios, "stairs elevator same-floor tour")
      ->capture_default_str();
  eodom->add_option("--seeds", eval_odom.seeds, "runs per building and scenario")
      ->capture_default_str();
  eodom->add_option("--first-seed", eval_odom.first_seed, "seed of the first run")
      ->capture_default_str();
  eodom->add_option("--duration", eval_odom.duration, "cut or stretch runs to this length [s]");
  eodom->add_option("--azimuth-step", eval_odom.azimuth_step_deg, "LiDAR azimuth step [deg]")
      ->capture_default_str();
  eodom->add_flag("--json", eval_odom.json, "print JSON (every run and the summary)");
  eodom->add_flag("-q,--quiet", eval_odom.quiet, "no progress lines");
  eodom->callback([&] { code = run_eval_odometry(eval_odom); });

  // munes map
  MapOptions map = map_options(params);
  auto* map_cmd = app.add_subcommand("map", "the multifloor map of a bag (LiDAR and barometer)");
  map_cmd
      ->add_option("--bag", map.bag,
                   "ROS1 bag or MCAP file with PointCloud2 scans and FluidPressure")
      ->required();
  map_cmd->add_option("--out", map.out, "output map folder")->required();
  map_cmd->add_option("--scan-topic", map.scan_topic, "PointCloud2 topic")->capture_default_str();
  map_cmd->add_option("--pressure-topic", map.pressure_topic, "FluidPressure topic")
      ->capture_default_str();
  map_cmd->add_flag("--no-pressure", map.no_pressure, "ignore the barometer (LiDAR only)");
  map_cmd->add_flag("--no-loops", map.no_loops,
                    "no loop closure (on by default: by position and Scan Context per floor, "
                    "loops.json)");
  map_cmd->add_flag_callback(
      "--loops", [&] { map.no_loops = false; }, "loop closure, the default (kept for scripts)");
  map_cmd->add_flag("--no-floor-labels", map.no_floor_labels,
                    "search loops among all keyframes, not only those of the same floor");
  map_cmd->add_flag("--force", map.force, "write into an existing, non-empty folder");
  map_cmd->add_option("--out-bag", map.out_bag,
                      "also write the result as a bag for RViz (map, path, floor, objects): ROS1, "
                      "or MCAP (ROS 2) for a name ending in .mcap");
  map_cmd
      ->add_option("--start-floor", map.start_floor, "label of the floor the recording starts on")
      ->capture_default_str();
  map_cmd
      ->add_option("--initial-pose", map.initial_pose,
                   "the first scan's sensor pose in the map frame: x,y,z [m],roll,pitch,yaw [deg]")
      ->expected(6)
      ->delimiter(',');
  map_cmd->add_option("--truth", map.truth_dir,
                      "a simulated recording's folder (munes simulate --out): print the map "
                      "against its ground truth (floors, transitions, ATE)");
  map_cmd->add_flag("-q,--quiet", map.quiet, "print only warnings and errors");
  add_config(map_cmd);
  map_cmd->callback([&] { code = run_map(map); });

  // munes odometry
  OdometryOptions odom = odometry_options(params);
  auto* odom_cmd = app.add_subcommand("odometry", "LiDAR odometry of a bag to a TUM trajectory");
  odom_cmd->add_option("--bag", odom.bag, "ROS1 bag or MCAP file with PointCloud2 scans")
      ->required();
  odom_cmd->add_option("--out", odom.out, "output trajectory (TUM)")->required();
  odom_cmd->add_option("--scan-topic", odom.scan_topic, "PointCloud2 topic")->capture_default_str();
  odom_cmd->add_option("--keyframe-distance", odom.keyframe_distance, "[m]")->capture_default_str();
  odom_cmd->add_option("--keyframe-angle", odom.keyframe_angle_deg, "[deg]")->capture_default_str();
  odom_cmd->add_flag("-q,--quiet", odom.quiet, "print only warnings and errors");
  add_config(odom_cmd);
  odom_cmd->callback([&] { code = run_odometry(odom); });
  add_verbosity(&app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kInputError;
  } catch (const munes::InputError& e) {
    one_line_error(e.what());
    return kInputError;
  } catch (const Interrupted&) {
    std::fprintf(stderr, "munes: interrupted: nothing written\n");
    return kInterrupted;
  } catch (const std::exception& e) {
    one_line_error(std::string("internal error: ") + e.what());
    return kInternalError;
  }
  return code;
}
