#pragma once
// A map folder against a simulated recording's truth folder (what `munes
// simulate` writes: groundtruth.tum, segments.json, building.yaml), from
// files alone: what `munes report --truth` and `munes demo` show.
#include <string>
#include <vector>

#include "munes/eval/trajectory_metrics.hpp"
#include "munes/io/map_folder.hpp"

namespace munes::eval {

struct FloorCheck {
  int index = 0;
  double mapped_altitude_m = 0, true_altitude_m = 0;  ///< above the start floor
  bool found = false;                                 ///< the map has a floor of this label
};

struct TransitionCheck {
  int from_floor = 0, to_floor = 0;
  std::string true_kind, mapped_kind;  ///< mapped_kind empty: not found
  double t_start_s = 0, t_end_s = 0;   ///< the true transition [s]
};

struct ElevatorCheck {
  std::string id;       ///< the building's name of the shaft
  double error_m = -1;  ///< horizontal distance of the mapped car centre; -1 none mapped
  bool ridden = false;  ///< the recording rode it
};

struct MapFolderEvaluation {
  TrajectoryMetrics trajectory;  ///< ATE (SE(3)-aligned) and RPE over 10 m
  std::vector<FloorCheck> floors;
  std::vector<TransitionCheck> transitions;
  std::vector<ElevatorCheck> elevators;
  /// Largest |mapped - true| altitude of a floor found [m].
  double max_floor_altitude_error_m = 0;
};

/// Throws InputError naming a missing or malformed truth file.
MapFolderEvaluation evaluate_map_folder(const io::MapFolder& map, const std::string& truth_dir);

}  // namespace munes::eval
