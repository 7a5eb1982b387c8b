#pragma once
// Every parameter of every stage in one place, and as one YAML file: a
// section per stage (odometry, baro, graph, loops, mapping, navigation,
// planner, ...), each parameter with its default and a one-line comment.
// `munes config dump` prints the defaults; `--config FILE` reads them back.
#include <string>
#include <vector>

#include "munes/mapping/mapper.hpp"
#include "munes/planning/cost_model.hpp"
#include "munes/voxel/map_voxelizer.hpp"

namespace munes::config {

struct Parameters {
  mapping::MappingConfig mapping;         ///< odometry, barometer, graph, loops, map
  voxel::MapVoxelizerOptions navigation;  ///< the navigation map of a map folder
  planning::PlannerConfig planner;        ///< the cost of moving (Eqs. 4-6)
};

/// The file's format field.
inline constexpr const char* kFormat = "munes.config/1";

/// p as YAML: `format`, then every parameter under its section with a
/// one-line comment. Numbers are written so they read back exactly.
std::string to_yaml(const Parameters& p = {});

/// The defaults with what `yaml` sets. InputError, naming `source` and the
/// key, for an unknown key, a value of the wrong type, or another format.
Parameters from_yaml(const std::string& yaml, const std::string& source);

/// from_yaml of a file; InputError when it cannot be read.
Parameters load(const std::string& path);

/// Every parameter's key ("graph.z_sigma_m"), in the file's order.
std::vector<std::string> keys();

}  // namespace munes::config
