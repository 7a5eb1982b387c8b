#include "munes/voxel/voxel_csv.hpp"

#include <charconv>
#include <fstream>
#include <istream>
#include <ostream>
#include <string_view>

#include "munes/core/error.hpp"
#include "munes/io/input_file.hpp"

namespace munes::voxel {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool parse_int(std::string_view s, int& out) {
  s = trim(s);
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

bool parse_kind(std::string_view s, VoxelKind& kind) {
  s = trim(s);
  if (s == "floor")
    kind = VoxelKind::kFloor;
  else if (s == "stairs")
    kind = VoxelKind::kStairs;
  else if (s == "elevator")
    kind = VoxelKind::kElevator;
  else
    return false;
  return true;
}

}  // namespace

NavigationMap parse_voxel_csv(std::istream& in, VoxelSize size, const std::string& source) {
  std::string line;
  int line_no = 0;
  bool header = false;
  std::vector<std::pair<VoxelIndex, VoxelKind>> voxels;
  while (std::getline(in, line)) {
    ++line_no;
    std::string_view row = trim(line);
    if (row.empty() || row.front() == '#') continue;
    if (!header) {
      if (row != "x,y,z,kind")
        throw InputError(source + ":" + std::to_string(line_no) +
                         ": expected the header x,y,z,kind");
      header = true;
      continue;
    }
    std::string_view fields[4];
    std::size_t n = 0;
    bool extra = false;
    while (true) {
      const std::size_t comma = row.find(',');
      if (n == 4) {
        extra = true;
        break;
      }
      fields[n++] = row.substr(0, comma);
      if (comma == std::string_view::npos) break;
      row.remove_prefix(comma + 1);
    }
    VoxelIndex v;
    VoxelKind kind;
    if (n != 4 || extra || !parse_int(fields[0], v.x) || !parse_int(fields[1], v.y) ||
        !parse_int(fields[2], v.z) || !parse_kind(fields[3], kind))
      throw InputError(source + ":" + std::to_string(line_no) +
                       ": expected integer x,y,z and kind floor|stairs|elevator, got '" + line +
                       "'");
    voxels.push_back({v, kind});
  }
  if (voxels.empty()) throw InputError(source + " has no voxels");
  try {
    return NavigationMap::from_voxels(voxels, size);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
}

NavigationMap read_voxel_csv(const std::string& path, VoxelSize size) {
  std::ifstream in = io::open_input(path, "voxel file '" + path + "'");
  return parse_voxel_csv(in, size, path);
}

void write_voxel_csv(std::ostream& out, const NavigationMap& map) {
  out << "x,y,z,kind\n";
  for (const Voxel& v : map.voxels())
    out << v.index.x << ',' << v.index.y << ',' << v.index.z << ',' << to_string(v.kind) << '\n';
}

}  // namespace munes::voxel
