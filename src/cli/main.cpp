// The one `munes` binary. CLI11 lives only in this translation unit; every
// subcommand is a plain function in commands.hpp.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"
#include "munes/core/error.hpp"
#include "munes/core/version.hpp"

namespace {

void one_line_error(const std::string& what) {
  std::string line = what;
  for (char& c : line)
    if (c == '\n') c = ' ';
  std::fprintf(stderr, "munes: error: %s\n", line.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace munes::cli;
  CLI::App app{"munes: multifloor mapping and navigation including elevators and stairs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("munes ") + munes::kVersion);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "log debug messages");

  int code = kOk;

  // munes bag info
  auto* bag = app.add_subcommand("bag", "inspect ROS1 bags");
  bag->require_subcommand(1);
  BagInfoOptions bag_info;
  auto* info = bag->add_subcommand("info", "topics, types, counts, duration and rates");
  info->add_option("file", bag_info.path, "bag file")->required();
  info->add_flag("--json", bag_info.json, "print JSON");
  info->callback([&] { code = run_bag_info(bag_info); });

  // munes simulate
  SimulateOptions sim;
  auto* simulate = app.add_subcommand("simulate", "simulate a recording (ROS1 bag) with ground truth");
  simulate->add_option("--scenario", sim.scenario, "stairs | elevator | same-floor | tour")
      ->capture_default_str();
  simulate->add_option("--building", sim.building, "preset (building1, tower5, campus) or YAML spec")
      ->capture_default_str();
  simulate->add_option("--seed", sim.seed, "random seed")->capture_default_str();
  simulate->add_option("--duration", sim.duration, "stretch or cut the run to this length [s]");
  simulate->add_option("--out", sim.out, "output folder")->required();
  simulate->add_flag("--clean", sim.clean, "barometer without drift, zone offsets or transients");
  simulate->add_option("--azimuth-step", sim.azimuth_step_deg, "LiDAR azimuth step [deg]")
      ->capture_default_str();
  simulate->add_option("--lidar-rate", sim.lidar_rate_hz, "LiDAR rotation rate [Hz]")->capture_default_str();
  simulate->add_option("--range-noise", sim.range_noise_m, "LiDAR range noise sigma [m]")
      ->capture_default_str();
  simulate->add_option("--baro-rate", sim.baro_rate_hz, "barometer rate [Hz]")->capture_default_str();
  simulate->add_option("--baro-noise", sim.baro_noise_pa, "barometer white noise sigma [Pa]")
      ->capture_default_str();
  simulate->add_option("--mount", sim.mount, "LiDAR on the robot: x y z [m] roll pitch yaw [deg]")
      ->expected(6)
      ->delimiter(',');
  simulate->add_flag("-q,--quiet", sim.quiet, "print nothing");
  simulate->callback([&] { code = run_simulate(sim); });

  // munes demo
  DemoOptions demo;
  auto* demo_cmd = app.add_subcommand("demo", "simulate building1's tour and summarise it");
  demo_cmd->add_option("--out", demo.out, "output folder")->capture_default_str();
  demo_cmd->callback([&] { code = run_demo(demo); });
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

  // munes odometry
  OdometryOptions odom;
  auto* odom_cmd = app.add_subcommand("odometry", "LiDAR odometry of a bag to a TUM trajectory");
  odom_cmd->add_option("--bag", odom.bag, "ROS1 bag with PointCloud2 scans")->required();
  odom_cmd->add_option("--out", odom.out, "output trajectory (TUM)")->required();
  odom_cmd->add_option("--scan-topic", odom.scan_topic, "PointCloud2 topic")->capture_default_str();
  odom_cmd->add_option("--keyframe-distance", odom.keyframe_distance, "[m]")->capture_default_str();
  odom_cmd->add_option("--keyframe-angle", odom.keyframe_angle_deg, "[deg]")->capture_default_str();
  odom_cmd->add_flag("-q,--quiet", odom.quiet, "print only warnings and errors");
  odom_cmd->callback([&] { code = run_odometry(odom); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kInputError;
  } catch (const munes::InputError& e) {
    one_line_error(e.what());
    return kInputError;
  } catch (const std::exception& e) {
    one_line_error(std::string("internal error: ") + e.what());
    return kInternalError;
  }
  (void)verbose;
  return code;
}
