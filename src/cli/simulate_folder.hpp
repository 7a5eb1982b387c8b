#pragma once
// `munes simulate`'s work, for `munes simulate` and `munes demo`.
#include <map>
#include <string>
#include <vector>

#include "commands.hpp"

namespace munes::cli {

struct SimulationSummary {
  double duration = 0;
  std::size_t scans = 0, points = 0, pressure = 0;
  std::vector<int> floors;
  std::map<std::string, int> transitions;
  double seconds = 0;
};

/// Writes o.out/{run.bag, groundtruth.tum, segments.json, building.yaml} (and
/// o.map_out), progress on stderr unless o.quiet.
SimulationSummary simulate_to_folder(const SimulateOptions& o);

}  // namespace munes::cli
