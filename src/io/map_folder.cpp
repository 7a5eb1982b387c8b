#include "munes/io/map_folder.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "munes/core/error.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/input_file.hpp"
#include "munes/io/output_folder.hpp"
#include "munes/io/pcd.hpp"
#include "munes/io/tum.hpp"

namespace munes::io {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void write_points(const std::string& path, const std::vector<MapPoint>& pts) {
  PcdCloud c;
  const auto fx = c.add_field("x", 'F', 4), fy = c.add_field("y", 'F', 4),
             fz = c.add_field("z", 'F', 4);
  const auto fi = c.add_field("intensity", 'F', 4);
  const auto fr = c.add_field("ring", 'U', 2);
  const auto ff = c.add_field("floor", 'I', 4);
  c.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    c.set(i, fx, pts[i].x);
    c.set(i, fy, pts[i].y);
    c.set(i, fz, pts[i].z);
    c.set(i, fi, pts[i].intensity);
    c.set(i, fr, pts[i].ring);
    c.set(i, ff, pts[i].floor);
  }
  write_pcd(path, c, PcdEncoding::kBinary);
}

std::vector<MapPoint> read_points(const std::string& path) {
  const PcdCloud c = read_pcd(path);
  const auto fx = c.find("x"), fy = c.find("y"), fz = c.find("z");
  const auto fi = c.find("intensity"), fr = c.find("ring"), ff = c.find("floor");
  if (!fx || !fy || !fz) throw InputError("map cloud '" + path + "' has no x, y, z fields");
  if (!fr) throw InputError("map cloud '" + path + "' has no ring field");
  if (!ff) throw InputError("map cloud '" + path + "' has no floor field");
  std::vector<MapPoint> out(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    out[i].x = static_cast<float>(c.get(i, *fx));
    out[i].y = static_cast<float>(c.get(i, *fy));
    out[i].z = static_cast<float>(c.get(i, *fz));
    out[i].intensity = fi ? static_cast<float>(c.get(i, *fi)) : 0.f;
    out[i].ring = static_cast<std::uint16_t>(c.get(i, *fr));
    out[i].floor = static_cast<std::int32_t>(c.get(i, *ff));
  }
  return out;
}

void write_json(const std::string& path, const json& j) {
  write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

json read_json(const std::string& path) {
  std::ifstream in = open_input(path, "map folder: '" + path + "'");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError("map folder: '" + path + "' is not valid JSON (" + std::string(e.what()) +
                     ")");
  }
}

json rides_json(const std::vector<MapRide>& rides) {
  json out = json::array();
  for (const MapRide& r : rides)
    out.push_back({{"t_start_s", r.t_start},
                   {"t_end_s", r.t_end},
                   {"from_floor", r.from_floor},
                   {"to_floor", r.to_floor}});
  return out;
}

json elevator_floors_json(const std::vector<MapElevatorFloor>& floors) {
  json out = json::array();
  for (const MapElevatorFloor& f : floors)
    out.push_back({{"floor", f.floor},
                   {"ground_z_m", f.ground_z},
                   {"served", f.served()},
                   {"evidence", f.evidence}});
  return out;
}

// A file's records: the array under `key` of an object whose `format` is `format`.
json records_of(const json& file, const std::string& key, const std::string& format) {
  if (!file.is_object() || !file.contains(key) || !file.at(key).is_array())
    throw InputError("is not a " + format + " file (no \"" + key + "\" array)");
  if (file.value("format", std::string()) != format)
    throw InputError("has format '" + file.value("format", std::string("none")) + "', expected '" +
                     format + "'");
  return file.at(key);
}

constexpr const char* kTransitionsFormat = "munes.transitions/1";
constexpr const char* kElevatorsFormat = "munes.elevators/1";
constexpr const char* kStairsFormat = "munes.stairs/1";
constexpr const char* kAltitudeHeader = "t_s,pressure_pa,altitude_m,floor";

void write_altitude(const std::string& path, const std::vector<MapAltitude>& series) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << kAltitudeHeader << "\n";
    char line[128];
    for (const MapAltitude& a : series) {
      if (std::isfinite(a.pressure_pa))
        std::snprintf(line, sizeof line, "%.6f,%.3f,%.4f,%d\n", a.stamp, a.pressure_pa,
                      a.altitude_m, a.floor);
      else
        std::snprintf(line, sizeof line, "%.6f,,%.4f,%d\n", a.stamp, a.altitude_m, a.floor);
      out << line;
    }
  });
}

std::vector<MapAltitude> read_altitude(const std::string& path) {
  std::ifstream in = open_input(path, "map folder: '" + path + "'");
  std::string line;
  if (!std::getline(in, line) || line.rfind(kAltitudeHeader, 0) != 0)
    throw InputError("map folder: '" + path + "' does not start with the header " +
                     kAltitudeHeader);
  std::vector<MapAltitude> out;
  for (std::size_t row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    MapAltitude a;
    char pressure[64] = "";
    // The pressure field may be empty: scan it as text.
    if (std::sscanf(line.c_str(), "%lf,%63[^,],%lf,%d", &a.stamp, pressure, &a.altitude_m,
                    &a.floor) == 4)
      a.pressure_pa = std::strtod(pressure, nullptr);
    else if (std::sscanf(line.c_str(), "%lf,,%lf,%d", &a.stamp, &a.altitude_m, &a.floor) == 3)
      a.pressure_pa = std::numeric_limits<double>::quiet_NaN();
    else
      throw InputError("map folder: '" + path + "' line " + std::to_string(row) +
                       " is not t_s,pressure_pa,altitude_m,floor");
    out.push_back(a);
  }
  return out;
}

constexpr const char* kFloorsFormat = "munes.floors/1";
constexpr const char* kLoopsFormat = "munes.loops/2";

}  // namespace

json transition_json(const MapTransition& t) {
  return {{"t_start_s", t.t_start}, {"t_end_s", t.t_end}, {"from_floor", t.from_floor},
          {"to_floor", t.to_floor}, {"dz_m", t.dz_m},     {"kind", t.kind}};
}

json elevator_json(const MapElevator& e) {
  return {{"id", e.id},
          {"x_m", e.x},
          {"y_m", e.y},
          {"yaw_deg", e.yaw_deg},
          {"width_m", e.width_m},
          {"depth_m", e.depth_m},
          {"z_min_m", e.z_min},
          {"z_max_m", e.z_max},
          {"floors_served", e.floors_served},
          {"floor_ground_z_m", e.floor_z},
          {"doors_yaw_deg", e.door_yaw_deg},
          {"floors", elevator_floors_json(e.floors)},
          {"rides", rides_json(e.rides)}};
}

json stairs_json(const MapStairs& s) {
  return {{"id", s.id},
          {"x_min_m", s.x_min},
          {"y_min_m", s.y_min},
          {"x_max_m", s.x_max},
          {"y_max_m", s.y_max},
          {"from_floor", s.from_floor},
          {"to_floor", s.to_floor},
          {"t_start_s", s.t_start},
          {"t_end_s", s.t_end}};
}

json floor_json(const MapFloor& f) {
  return {{"index", f.index},
          {"altitude_m", f.altitude_m},
          {"ground_z_m", f.ground_z_m},
          {"keyframes", f.keyframes},
          {"tilt_deg", f.tilt_deg}};
}

void write_map_folder(const std::string& dir, const MapFolder& m) {
  ensure_writable_folder(dir);
  write_points(dir + "/map.pcd", m.map);
  write_points(dir + "/ground.pcd", m.ground);
  write_tum(dir + "/trajectory.tum", m.trajectory);
  if (!m.keyframes.empty()) write_tum(dir + "/keyframes.tum", m.keyframes);
  json tr = json::array();
  for (const auto& t : m.transitions) tr.push_back(transition_json(t));
  write_json(dir + "/transitions.json", {{"format", kTransitionsFormat}, {"transitions", tr}});
  json el = json::array();
  for (const auto& e : m.elevators) el.push_back(elevator_json(e));
  write_json(dir + "/elevators.json",
             {{"format", kElevatorsFormat}, {"frame", "map"}, {"elevators", el}});
  json st = json::array();
  for (const auto& s : m.stairs) st.push_back(stairs_json(s));
  write_json(dir + "/stairs.json", {{"format", kStairsFormat}, {"frame", "map"}, {"stairs", st}});
  json fl = json::array();
  for (const auto& f : m.floors) fl.push_back(floor_json(f));
  write_json(dir + "/floors.json", {{"format", kFloorsFormat}, {"floors", fl}});
  if (m.loops) {
    json lo = json::array();
    for (const MapLoop& l : *m.loops)
      lo.push_back({{"t_query_s", l.t_query},
                    {"t_match_s", l.t_match},
                    {"source", l.source},
                    {"search_radius_m", l.search_radius_m},
                    {"distance", l.distance},
                    {"fitness", l.fitness},
                    {"rms_m", l.rms_m},
                    {"yaw_deg", l.yaw_deg},
                    {"offset_m", l.offset_m},
                    {"wall_overlap", l.wall_overlap},
                    {"wall_runner_up", l.wall_runner_up},
                    {"correction_m", l.correction_m},
                    {"accepted", l.accepted},
                    {"reason", l.reason}});
    write_json(dir + "/loops.json", {{"format", kLoopsFormat}, {"frame", "map"}, {"loops", lo}});
  }
  if (!m.altitude.empty()) write_altitude(dir + "/altitude.csv", m.altitude);
  if (!m.summary_json.empty()) write_file_atomically(dir + "/summary.json", m.summary_json);
}

MapFolder read_map_folder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("map folder '" + dir + "' does not exist");
  MapFolder m;
  m.map = read_points(dir + "/map.pcd");
  m.ground = read_points(dir + "/ground.pcd");
  if (fs::exists(dir + "/trajectory.tum")) m.trajectory = read_tum(dir + "/trajectory.tum").poses();
  if (fs::exists(dir + "/keyframes.tum")) m.keyframes = read_tum(dir + "/keyframes.tum").poses();
  // Each file's records are checked on their own, so the message names the file.
  auto records = [&](const std::string& name, const std::string& key, const std::string& format,
                     auto&& take) {
    const std::string path = dir + "/" + name;
    try {
      for (const auto& r : records_of(read_json(path), key, format)) take(r);
    } catch (const json::exception& e) {
      throw InputError("map folder: '" + path +
                       "': a record lacks a field or has the wrong type (" + std::string(e.what()) +
                       ")");
    } catch (const InputError& e) {
      throw InputError("map folder: '" + path + "' " + e.what());
    }
  };
  records("transitions.json", "transitions", kTransitionsFormat, [&](const json& t) {
    m.transitions.push_back({t.at("t_start_s").get<double>(), t.at("t_end_s").get<double>(),
                             t.at("from_floor").get<int>(), t.at("to_floor").get<int>(),
                             t.at("dz_m").get<double>(), t.at("kind").get<std::string>()});
  });
  records("elevators.json", "elevators", kElevatorsFormat, [&](const json& e) {
    MapElevator el;
    el.id = e.at("id").get<std::string>();
    el.x = e.at("x_m").get<double>();
    el.y = e.at("y_m").get<double>();
    el.z_min = e.at("z_min_m").get<double>();
    el.z_max = e.at("z_max_m").get<double>();
    el.floors_served = e.at("floors_served").get<std::vector<int>>();
    el.floor_z = e.value("floor_ground_z_m", std::vector<double>());
    el.width_m = e.value("width_m", 0.0);
    el.depth_m = e.value("depth_m", 0.0);
    el.yaw_deg = e.value("yaw_deg", 0.0);
    el.door_yaw_deg = e.value("doors_yaw_deg", std::vector<double>());
    for (const json& f : e.value("floors", json::array()))
      el.floors.push_back({f.at("floor").get<int>(), f.at("ground_z_m").get<double>(),
                           f.at("evidence").get<std::string>()});
    for (const json& r : e.value("rides", json::array()))
      el.rides.push_back({r.at("t_start_s").get<double>(), r.at("t_end_s").get<double>(),
                          r.at("from_floor").get<int>(), r.at("to_floor").get<int>()});
    m.elevators.push_back(std::move(el));
  });
  if (fs::exists(dir + "/stairs.json"))
    records("stairs.json", "stairs", kStairsFormat, [&](const json& s) {
      m.stairs.push_back({s.at("id").get<std::string>(), s.at("x_min_m").get<double>(),
                          s.at("y_min_m").get<double>(), s.at("x_max_m").get<double>(),
                          s.at("y_max_m").get<double>(), s.at("from_floor").get<int>(),
                          s.at("to_floor").get<int>(), s.at("t_start_s").get<double>(),
                          s.at("t_end_s").get<double>()});
    });
  if (fs::exists(dir + "/floors.json"))
    records("floors.json", "floors", kFloorsFormat, [&](const json& f) {
      MapFloor floor;
      floor.index = f.at("index").get<int>();
      floor.altitude_m = f.at("altitude_m").get<double>();
      floor.ground_z_m = f.value("ground_z_m", 0.0);
      floor.keyframes = f.value("keyframes", std::size_t{0});
      floor.tilt_deg = f.value("tilt_deg", 0.0);
      m.floors.push_back(floor);
    });
  if (fs::exists(dir + "/altitude.csv")) m.altitude = read_altitude(dir + "/altitude.csv");
  return m;
}

}  // namespace munes::io
