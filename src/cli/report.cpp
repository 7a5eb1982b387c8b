#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unordered_set>

#include "commands.hpp"
#include "munes/core/error.hpp"
#include "munes/eval/map_folder_evaluation.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/input_file.hpp"
#include "munes/io/map_folder.hpp"
#include "munes_report_assets.hpp"

namespace munes::cli {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string joined(const char* const* pieces) {
  std::string out;
  for (; *pieces; ++pieces) out += *pieces;
  return out;
}

std::string read_text(const std::string& path, const std::string& what) {
  std::ifstream in = io::open_input(path, what + " '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s : {18, 12, 6, 0}) out += k[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

template <typename T>
void append(std::string& bytes, T v) {
  bytes.append(reinterpret_cast<const char*>(&v), sizeof v);  // little-endian, as browsers read it
}

// Every `stride`-th of n items, at most `limit` of them.
std::size_t stride_for(std::size_t n, std::size_t limit) {
  return std::max<std::size_t>(1, (n + limit - 1) / std::max<std::size_t>(1, limit));
}

// The map thinned to one point per voxel, the voxel doubled until at most
// max_points are left, then quantised: positions as uint16 steps over the
// bounding box, floor as an index into floors, intensity as a byte.
json cloud_json(const io::MapFolder& map, std::size_t max_points) {
  const auto& pts = map.map;
  if (pts.empty()) return json{{"count", 0}};
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  float max_intensity = 1;
  for (const io::MapPoint& p : pts) {
    lo = lo.cwiseMin(Eigen::Vector3f(p.x, p.y, p.z));
    hi = hi.cwiseMax(Eigen::Vector3f(p.x, p.y, p.z));
    max_intensity = std::max(max_intensity, p.intensity);
  }
  std::vector<const io::MapPoint*> kept;
  for (double voxel = 0.1; kept.empty() || kept.size() > max_points; voxel *= 1.5) {
    kept.clear();
    std::unordered_set<std::uint64_t> seen;
    for (const io::MapPoint& p : pts) {
      const auto cell = [&](float v, float o) {
        return static_cast<std::uint64_t>(std::floor((v - o) / voxel)) & 0x1FFFFF;
      };
      const std::uint64_t key =
          cell(p.x, lo.x()) | cell(p.y, lo.y()) << 21 | cell(p.z, lo.z()) << 42;
      if (seen.insert(key).second) kept.push_back(&p);
    }
  }
  const float step = std::max(0.001f, (hi - lo).maxCoeff() / 65535.f);
  std::vector<int> floor_ids;
  for (const io::MapFloor& f : map.floors) floor_ids.push_back(f.index);
  std::string xyz, floor, intensity;
  for (const io::MapPoint* p : kept) {
    for (int a = 0; a < 3; ++a) {
      const float v = a == 0 ? p->x : a == 1 ? p->y : p->z;
      append(xyz, static_cast<std::uint16_t>(std::lround((v - lo[a]) / step)));
    }
    const auto it = std::find(floor_ids.begin(), floor_ids.end(), p->floor);
    append(floor, static_cast<std::uint8_t>(it == floor_ids.end() ? 255 : it - floor_ids.begin()));
    append(intensity,
           static_cast<std::uint8_t>(std::clamp(p->intensity / max_intensity, 0.f, 1.f) * 255));
  }
  return {{"count", kept.size()},
          {"map_points", pts.size()},
          {"origin", {lo.x(), lo.y(), lo.z()}},
          {"step_m", step},
          {"xyz", base64(xyz)},
          {"floor", base64(floor)},
          {"intensity", base64(intensity)}};
}

json map_json(const io::MapFolder& map, const json& summary) {
  json floors = json::array(), transitions = json::array(), elevators = json::array(),
       stairs = json::array();
  for (const io::MapFloor& f : map.floors) floors.push_back(io::floor_json(f));
  for (const io::MapTransition& t : map.transitions) transitions.push_back(io::transition_json(t));
  for (const io::MapElevator& e : map.elevators) elevators.push_back(io::elevator_json(e));
  for (const io::MapStairs& s : map.stairs) stairs.push_back(io::stairs_json(s));
  // The trajectory and the altitude series, thinned for the plots.
  json trajectory = json::array();
  const std::size_t ts = stride_for(map.trajectory.size(), 4000);
  for (std::size_t i = 0; i < map.trajectory.size(); i += ts) {
    const StampedPose& p = map.trajectory[i];
    trajectory.push_back({p.stamp, p.position.x(), p.position.y(), p.position.z()});
  }
  json altitude = json::array();
  const std::size_t as = stride_for(map.altitude.size(), 6000);
  for (std::size_t i = 0; i < map.altitude.size(); i += as) {
    const io::MapAltitude& a = map.altitude[i];
    altitude.push_back({a.stamp, std::isfinite(a.pressure_pa) ? json(a.pressure_pa) : json(),
                        a.altitude_m, a.floor});
  }
  return {{"floors", floors},  {"transitions", transitions}, {"elevators", elevators},
          {"stairs", stairs},  {"trajectory", trajectory},   {"altitude", altitude},
          {"summary", summary}};
}

json evaluation_json(const eval::MapFolderEvaluation& ev) {
  json floors = json::array();
  for (const eval::FloorCheck& f : ev.floors)
    floors.push_back({{"index", f.index},
                      {"found", f.found},
                      {"mapped_altitude_m", f.mapped_altitude_m},
                      {"true_altitude_m", f.true_altitude_m}});
  json transitions = json::array();
  for (const eval::TransitionCheck& t : ev.transitions)
    transitions.push_back({{"from_floor", t.from_floor},
                           {"to_floor", t.to_floor},
                           {"true_kind", t.true_kind},
                           {"mapped_kind", t.mapped_kind},
                           {"t_start_s", t.t_start_s},
                           {"t_end_s", t.t_end_s}});
  json elevators = json::array();
  for (const eval::ElevatorCheck& e : ev.elevators)
    elevators.push_back({{"id", e.id}, {"ridden", e.ridden}, {"error_m", e.error_m}});
  const auto& t = ev.trajectory;
  return {{"ate_rmse_m", t.ate.rmse_m},
          {"ate_max_m", t.ate.max_m},
          {"ate_pairs", t.ate.pairs},
          {"rpe_translation_percent",
           std::isfinite(t.rpe.translation_percent) ? json(t.rpe.translation_percent) : json()},
          {"rpe_rotation_deg_per_m",
           std::isfinite(t.rpe.rotation_deg_per_m) ? json(t.rpe.rotation_deg_per_m) : json()},
          {"max_floor_altitude_error_m", ev.max_floor_altitude_error_m},
          {"floors", floors},
          {"transitions", transitions},
          {"elevators", elevators}};
}

json plan_json(const std::string& path) {
  json j;
  try {
    j = json::parse(read_text(path, "plan"));
  } catch (const json::exception& e) {
    throw InputError("plan '" + path + "' is not valid JSON (" + e.what() + ")");
  }
  if (j.value("format", "") != "munes.itinerary/1" || !j.contains("legs"))
    throw InputError("plan '" + path + "' is not a munes.itinerary/1 file (munes plan --json)");
  if (!j.contains("name")) j["name"] = fs::path(path).stem().string();
  return j;
}

// summary.json when `munes map` wrote one; null otherwise.
json read_summary(const std::string& map_dir) {
  const std::string path = map_dir + "/summary.json";
  if (!fs::exists(path)) return json();
  json j = json::parse(read_text(path, "map summary"), nullptr, false);
  if (j.is_discarded()) throw InputError("map folder: '" + path + "' is not valid JSON");
  return j;
}

std::string three_dir(const ReportOptions& o) {
  if (!o.three_dir.empty()) return o.three_dir;
  if (const char* env = std::getenv("MUNES_THREE_DIR")) return env;
  return "/usr/share/javascript/three";
}

// Text placed inside <script>: a "</" would end the element early.
std::string script_safe(std::string s) {
  for (std::size_t i = 0; (i = s.find("</", i)) != std::string::npos; i += 3)
    s.replace(i, 2, "<\\/");
  return s;
}

void replace_once(std::string& page, const std::string& key, const std::string& value) {
  const std::size_t at = page.find(key);
  if (at == std::string::npos) throw std::logic_error("report template lacks " + key);
  page.replace(at, key.size(), value);
}

}  // namespace

void write_report(const ReportOptions& o) {
  if (o.map_dir.empty()) throw InputError("--map is required");
  if (o.out.empty()) throw InputError("--out is required");
  if (o.max_points < 1000) throw InputError("--max-points must be at least 1000");
  const std::string three = three_dir(o);
  const std::string three_js = read_text(three + "/three.min.js", "three.js (Debian: libjs-three)");
  const std::string orbit_js = read_text(three + "/examples/js/controls/OrbitControls.js",
                                         "three.js OrbitControls (Debian: libjs-three)");
  const io::MapFolder map = io::read_map_folder(o.map_dir);
  json data{{"format", "munes.report-data/1"},
            {"frame", "map"},
            {"map_dir", o.map_dir},
            {"map", map_json(map, read_summary(o.map_dir))},
            {"cloud", cloud_json(map, o.max_points)}};
  data["plans"] = json::array();
  for (const std::string& p : o.plans) data["plans"].push_back(plan_json(p));
  if (!o.truth_dir.empty())
    data["evaluation"] = evaluation_json(eval::evaluate_map_folder(map, o.truth_dir));

  std::string page = joined(assets::k_report_html);
  replace_once(page, "/*MUNES_STYLE*/", joined(assets::k_report_css));
  replace_once(page, "/*MUNES_THREE*/", script_safe(three_js) + "\n" + script_safe(orbit_js));
  replace_once(page, "/*MUNES_DATA*/", script_safe(data.dump()));
  replace_once(page, "/*MUNES_SCRIPT*/", script_safe(joined(assets::k_report_js)));
  io::write_file_atomically(o.out, page);
}

int run_report(const ReportOptions& o) {
  std::error_code ec;
  std::vector<std::string> inputs = o.plans;
  for (const char* f : {"/map.pcd", "/ground.pcd", "/trajectory.tum", "/summary.json"})
    inputs.push_back(o.map_dir + f);
  io::check_output_file(o.out, inputs, "--out");
  if (fs::exists(o.out, ec) && !o.force)
    throw InputError("--out '" + o.out + "' exists (--force overwrites)");
  write_report(o);
  if (!o.quiet)
    std::printf("report: %s (%.1f MB)\n", o.out.c_str(),
                static_cast<double>(fs::file_size(o.out, ec)) / 1e6);
  return kOk;
}

}  // namespace munes::cli
