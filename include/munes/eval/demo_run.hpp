#pragma once
// The built-in run `munes demo` shows: which simulated recording, and the
// places its routes go between.
#include <cstdint>
#include <string>
#include <vector>

namespace munes::eval {

struct DemoRun {
  std::string building, scenario;
  std::uint64_t seed = 1;
  std::string example_from, example_to;  ///< the paper's example, "F:x,y" in the building's frame
  std::vector<std::string> tour_stops;   ///< the first is the start
};

DemoRun demo_run();

}  // namespace munes::eval
