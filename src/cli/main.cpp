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

  // munes baro
  BaroCommandOptions baro;
  auto* baro_cmd =
      app.add_subcommand("baro", "floors and stairs/elevator transitions from pressure");
  auto* baro_csv = baro_cmd->add_option("--csv", baro.csv, "pressure log in CSV");
  auto* baro_bag =
      baro_cmd->add_option("--bag", baro.bag, "ROS1 bag with sensor_msgs/FluidPressure");
  baro_csv->excludes(baro_bag);
  baro_cmd->add_option("--pressure-topic", baro.pressure_topic, "bag topic")->capture_default_str();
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
  baro_cmd->callback([&] { code = run_baro(baro); });

  // munes eval ... (one parent; each evaluation adds its own subcommand)
  auto* eval = app.add_subcommand("eval", "evaluations of the paper's experiments and real data");
  eval->require_subcommand(1);
  EvalBaroRealOptions eval_baro_real;
  auto* baro_real = eval->add_subcommand("baro-real", "floor labels on the real NYC phone trials");
  baro_real->add_option("--data", eval_baro_real.data, "directory of the trial CSV files");
  baro_real->add_flag("--json", eval_baro_real.json, "print JSON");
  baro_real->callback([&] { code = run_eval_baro_real(eval_baro_real); });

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
