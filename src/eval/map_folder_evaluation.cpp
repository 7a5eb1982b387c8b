#include "munes/eval/map_folder_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "munes/core/error.hpp"
#include "munes/io/input_file.hpp"
#include "munes/io/tum.hpp"
#include "munes/sim/building.hpp"

namespace munes::eval {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

json read_segments(const std::string& path) {
  std::ifstream in = io::open_input(path, "truth folder: '" + path + "'");
  try {
    json j = json::parse(in);
    if (!j.contains("segments") || !j["segments"].is_array())
      throw InputError("truth folder: '" + path + "' has no segments array");
    return j;
  } catch (const json::exception& e) {
    throw InputError("truth folder: '" + path + "' is not valid JSON (" + e.what() + ")");
  }
}

// The transitions of the map that overlap a true one between the same floors.
std::string mapped_kind(const io::MapFolder& map, std::vector<bool>& used, int from, int to,
                        double t0, double t1) {
  constexpr double kSlack = 5;  // the barometer places a change's ends within seconds
  for (std::size_t i = 0; i < map.transitions.size(); ++i) {
    const io::MapTransition& m = map.transitions[i];
    if (used[i] || m.from_floor != from || m.to_floor != to) continue;
    if (m.t_end < t0 - kSlack || m.t_start > t1 + kSlack) continue;
    used[i] = true;
    return m.kind;
  }
  return "";
}

}  // namespace

MapFolderEvaluation evaluate_map_folder(const io::MapFolder& map, const std::string& truth_dir) {
  MapFolderEvaluation out;
  const std::string gt_path = truth_dir + "/groundtruth.tum";
  if (!fs::exists(gt_path)) throw InputError("truth folder: '" + gt_path + "' does not exist");
  out.trajectory = evaluate_trajectory(io::read_tum(gt_path), Trajectory(map.trajectory));

  const json segments = read_segments(truth_dir + "/segments.json");
  std::vector<bool> used(map.transitions.size(), false);
  double start_altitude = std::nan("");
  try {
    for (const json& s : segments["segments"]) {
      const std::string kind = s.at("kind").get<std::string>();
      if (kind == "floor") {
        const int index = s.at("floor").get<int>();
        const double altitude = s.at("altitude_m").get<double>();
        if (std::isnan(start_altitude)) start_altitude = altitude;
        if (std::any_of(out.floors.begin(), out.floors.end(),
                        [&](const FloorCheck& f) { return f.index == index; }))
          continue;
        FloorCheck f;
        f.index = index;
        f.true_altitude_m = altitude - start_altitude;
        for (const io::MapFloor& m : map.floors)
          if (m.index == index) f.found = true, f.mapped_altitude_m = m.altitude_m;
        if (f.found)
          out.max_floor_altitude_error_m = std::max(
              out.max_floor_altitude_error_m, std::abs(f.mapped_altitude_m - f.true_altitude_m));
        out.floors.push_back(f);
        continue;
      }
      TransitionCheck t;
      t.from_floor = s.at("from_floor").get<int>();
      t.to_floor = s.at("to_floor").get<int>();
      t.true_kind = kind;
      t.t_start_s = s.at("t_start_s").get<double>();
      t.t_end_s = s.at("t_end_s").get<double>();
      t.mapped_kind = mapped_kind(map, used, t.from_floor, t.to_floor, t.t_start_s, t.t_end_s);
      out.transitions.push_back(t);
    }
  } catch (const json::exception& e) {
    throw InputError("truth folder: a segment of segments.json lacks a field (" +
                     std::string(e.what()) + ")");
  }

  // Elevators: the mapped car centres in the truth's frame, by the ATE's alignment.
  const std::string building = truth_dir + "/building.yaml";
  if (!fs::exists(building)) return out;
  const sim::BuildingSpec spec = sim::building_from_name_or_file(building);
  const Alignment& a = out.trajectory.ate.alignment;
  for (const sim::ElevatorSpec& e : spec.elevators) {
    ElevatorCheck c;
    c.id = e.name;
    for (const json& s : segments["segments"])
      if (s.value("kind", "") == "elevator" && s.value("via", "") == e.name) c.ridden = true;
    for (const io::MapElevator& m : map.elevators) {
      const Eigen::Vector3d p = a.apply(Eigen::Vector3d(m.x, m.y, m.z_min));
      const double d = (p.head<2>() - e.center).norm();
      if (c.error_m < 0 || d < c.error_m) c.error_m = d;
    }
    out.elevators.push_back(c);
  }
  return out;
}

}  // namespace munes::eval
