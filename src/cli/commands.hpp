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

/// munes baro: floors and transitions from a pressure log (CSV or bag).
struct BaroCommandOptions {
  std::string csv;
  std::string bag;
  std::string pressure_topic = "/pressure";
  std::string time_column = "time";
  std::string pressure_column = "pressure";
  std::string pressure_unit = "Pa";
  std::string floors;  ///< floors.json; empty: floors are found as they come
  int start_floor = 0;
  std::string method = "plateau";
  int window = 100;       ///< N of Eq. 1
  double window_s = 1.0;  ///< the window spans at most this long
  bool json = false;
  std::string out;  ///< JSON to this file (atomically); empty: stdout
};
int run_baro(const BaroCommandOptions& o);

/// munes eval baro-real: leave-one-out floor labels on the real NYC phone trials.
struct EvalBaroRealOptions {
  std::string
      data;  ///< empty: $MUNES_REAL_DATA_DIR or ../shared/data/real, + baro/nyc-floor-trials
  bool json = false;
};
int run_eval_baro_real(const EvalBaroRealOptions& o);

}  // namespace munes::cli
