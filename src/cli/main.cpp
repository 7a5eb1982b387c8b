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
