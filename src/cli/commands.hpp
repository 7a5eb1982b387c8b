#pragma once
// The `munes` subcommands as plain functions of plain option structs. Only
// main.cpp sees CLI11. Each returns the process exit code.
#include <string>
#include <vector>

namespace munes::cli {

/// Exit codes shared by every subcommand.
enum ExitCode : int { kOk = 0, kInputError = 2, kNoRoute = 3, kInternalError = 4 };

struct BagInfoOptions {
  std::string path;
  bool json = false;
};
int run_bag_info(const BagInfoOptions& o);

/// `munes eval traj`: ATE and KITTI-style RPE of an estimate against ground
/// truth, both TUM files.
struct EvalTrajOptions {
  std::string ground_truth;
  std::string estimate;
  std::vector<double> segment_lengths_m{10.0};
  double max_gap_s = 0.5;
  bool align_scale = false;
  bool json = false;
};
int run_eval_traj(const EvalTrajOptions& o);

}  // namespace munes::cli
