#pragma once
// The flags' defaults from the parameters (`--config FILE` or the built-in
// defaults): the flags carry the same names as the file's keys, so a flag
// given on the command line overrides the file.
#include "commands.hpp"

namespace munes::cli {

MapOptions map_options(const config::Parameters& p);
NavigationOptions navigation_options(const config::Parameters& p);
OdometryOptions odometry_options(const config::Parameters& p);
BaroCommandOptions baro_options(const config::Parameters& p);
EvalMapOptions eval_map_options(const config::Parameters& p);
DemoOptions demo_options(const config::Parameters& p);

/// The FILE of `--config FILE` (or `--config=FILE`) among the arguments,
/// loaded; the defaults when there is none.
config::Parameters parameters_from_arguments(int argc, char** argv);

}  // namespace munes::cli
