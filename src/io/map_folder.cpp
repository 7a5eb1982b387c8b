#include "munes/io/map_folder.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "munes/core/error.hpp"
#include "munes/io/atomic_file.hpp"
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
  std::ifstream in(path);
  if (!in) throw InputError("map folder: cannot read '" + path + "'");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError("map folder: '" + path + "' is not valid JSON (" + std::string(e.what()) +
                     ")");
  }
}

}  // namespace

void write_map_folder(const std::string& dir, const MapFolder& m) {
  ensure_writable_folder(dir);
  write_points(dir + "/map.pcd", m.map);
  write_points(dir + "/ground.pcd", m.ground);
  write_tum(dir + "/trajectory.tum", m.trajectory);
  json tr = json::array();
  for (const auto& t : m.transitions)
    tr.push_back({{"t_start", t.t_start},
                  {"t_end", t.t_end},
                  {"from_floor", t.from_floor},
                  {"to_floor", t.to_floor},
                  {"dz_m", t.dz_m},
                  {"kind", t.kind}});
  write_json(dir + "/transitions.json", tr);
  json el = json::array();
  for (const auto& e : m.elevators)
    el.push_back({{"id", e.id},
                  {"x", e.x},
                  {"y", e.y},
                  {"z_min", e.z_min},
                  {"z_max", e.z_max},
                  {"floors_served", e.floors_served}});
  write_json(dir + "/elevators.json", el);
  json fl = json::array();
  for (const auto& f : m.floors) fl.push_back({{"index", f.index}, {"altitude_m", f.altitude_m}});
  write_json(dir + "/floors.json", fl);
}

MapFolder read_map_folder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("map folder '" + dir + "' does not exist");
  MapFolder m;
  m.map = read_points(dir + "/map.pcd");
  m.ground = read_points(dir + "/ground.pcd");
  if (fs::exists(dir + "/trajectory.tum")) m.trajectory = read_tum(dir + "/trajectory.tum").poses();
  // Each file's records are checked on their own, so the message names the file.
  auto records = [&](const std::string& name, auto&& take) {
    const std::string path = dir + "/" + name;
    try {
      for (const auto& r : read_json(path)) take(r);
    } catch (const json::exception& e) {
      throw InputError("map folder: '" + path +
                       "': a record lacks a field or has the wrong type (" + std::string(e.what()) +
                       ")");
    }
  };
  records("transitions.json", [&](const json& t) {
    m.transitions.push_back({t.at("t_start").get<double>(), t.at("t_end").get<double>(),
                             t.at("from_floor").get<int>(), t.at("to_floor").get<int>(),
                             t.at("dz_m").get<double>(), t.at("kind").get<std::string>()});
  });
  records("elevators.json", [&](const json& e) {
    m.elevators.push_back({e.at("id").get<std::string>(), e.at("x").get<double>(),
                           e.at("y").get<double>(), e.at("z_min").get<double>(),
                           e.at("z_max").get<double>(),
                           e.at("floors_served").get<std::vector<int>>()});
  });
  if (fs::exists(dir + "/floors.json"))
    records("floors.json", [&](const json& f) {
      m.floors.push_back({f.at("index").get<int>(), f.at("altitude_m").get<double>()});
    });
  return m;
}

}  // namespace munes::io
