#pragma once
// fuzz_yaml's input: the first byte picks building spec, route, config or stops,
// the rest is the text. Shared with tests/test_fuzz_regressions.cpp, which
// replays what the target once crashed on.
#include <cstdint>
#include <string>

#include "munes/config/parameters.hpp"
#include "munes/core/error.hpp"
#include "munes/planning/stops.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/scenario.hpp"

namespace munes::fuzz {

/// Reads the input; an InputError is the expected answer to a bad one.
inline void read_yaml_input(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    switch (data[0] % 4) {
      case 0:
        munes::sim::parse_building_yaml(text);
        break;
      case 1:
        munes::sim::parse_route_yaml(text);
        break;
      case 2:
        munes::config::from_yaml(text, "fuzz");
        break;
      default:
        munes::planning::parse_stops_yaml(text, "fuzz");
    }
  } catch (const munes::InputError&) {
  }
}

}  // namespace munes::fuzz
