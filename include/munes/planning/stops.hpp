#pragma once
// The places of a tour, as a stops file lists them:
//   stops: ["1:6,8", "2:30,8", ...]   # the first is the start
#include <string>
#include <vector>

#include "munes/planning/planner.hpp"

namespace munes::planning {

/// Parses a stops file's text; `name` (the file) is in every error.
/// InputError for anything but a map with a non-empty `stops` list of
/// "F:x,y" strings.
std::vector<Location> parse_stops_yaml(const std::string& text, const std::string& name);

/// Reads and parses a stops file (a regular file only).
std::vector<Location> read_stops_file(const std::string& path);

}  // namespace munes::planning
