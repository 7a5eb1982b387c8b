#include "munes/planning/stops.hpp"

#include <yaml-cpp/yaml.h>

#include "munes/core/error.hpp"
#include "munes/io/input_file.hpp"

namespace munes::planning {

std::vector<Location> parse_stops_yaml(const std::string& text, const std::string& name) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap() || !root["stops"] || !root["stops"].IsSequence() || root["stops"].size() == 0)
      throw InputError(name + ": expected stops: [\"F:x,y\", ...] with at least a start");
    std::vector<Location> stops;
    for (const auto& item : root["stops"]) {
      if (!item.IsScalar()) throw InputError(name + ": each stop must be a string \"F:x,y\"");
      stops.push_back(parse_location(item.as<std::string>()));
    }
    return stops;
  } catch (const YAML::Exception& e) {
    throw InputError("cannot read stops file " + name + ": " + e.msg);
  }
}

std::vector<Location> read_stops_file(const std::string& path) {
  std::ifstream in = io::open_input(path, "stops file '" + path + "'");
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  return parse_stops_yaml(text, path);
}

}  // namespace munes::planning
