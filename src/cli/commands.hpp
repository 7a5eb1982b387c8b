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

}  // namespace munes::cli
