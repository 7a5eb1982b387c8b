#include "munes/voxel/top_view.hpp"

#include <algorithm>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "munes/core/error.hpp"

namespace munes::voxel {
namespace {

// Floor index of a height: the highest floor level at or below z (0 below all).
int floor_of_height(const NavigationMap& map, double z) {
  int f = 0;
  for (int k = 0; k < map.floor_count(); ++k)
    if (map.floor_z(k) * map.voxel_size().z <= z + 1e-6) f = k;
  return f;
}

}  // namespace

std::string floor_svg(const NavigationMap& map, int f, const std::vector<Polyline>& routes) {
  const VoxelSize size = map.voxel_size();
  int x0 = INT_MAX, y0 = INT_MAX, x1 = INT_MIN, y1 = INT_MIN;
  for (const Voxel& v : map.voxels()) {
    x0 = std::min(x0, v.index.x), y0 = std::min(y0, v.index.y);
    x1 = std::max(x1, v.index.x), y1 = std::max(y1, v.index.y);
  }
  const double px = 8.0 / std::max(size.x, size.y);  // pixels per metre: 8 px per voxel
  const double w = (x1 - x0 + 1) * size.x * px, h = (y1 - y0 + 1) * size.y * px;
  // SVG y grows downward; north (+y) is up in the picture.
  auto sx = [&](double x) { return (x - (x0 - 0.5) * size.x) * px; };
  auto sy = [&](double y) { return h - (y - (y0 - 0.5) * size.y) * px; };

  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
      << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"#222\"/>\n";
  // Rows of same-kind voxels become one rectangle each, which keeps the file small.
  std::map<std::pair<int, int>, VoxelKind> cells;  // (y, x) -> kind, for this floor
  for (const Voxel& v : map.voxels())
    if (v.floor == f && (v.kind != VoxelKind::kFloor || v.index.z == map.floor_z(f)))
      cells[{v.index.y, v.index.x}] = v.kind;
  auto colour = [](VoxelKind k) {
    return k == VoxelKind::kFloor ? "#bbb" : k == VoxelKind::kStairs ? "#e90" : "#39f";
  };
  for (auto it = cells.begin(); it != cells.end();) {
    auto end = std::next(it);
    int last_x = it->first.second;
    while (end != cells.end() && end->first.first == it->first.first &&
           end->first.second == last_x + 1 && end->second == it->second)
      last_x = (end++)->first.second;
    out << "<rect x=\"" << sx((it->first.second - 0.5) * size.x) << "\" y=\""
        << sy((it->first.first + 0.5) * size.y) << "\" width=\""
        << (last_x - it->first.second + 1) * size.x * px << "\" height=\"" << size.y * px
        << "\" fill=\"" << colour(it->second) << "\"/>\n";
    it = end;
  }
  for (const Polyline& route : routes) {
    std::string points;
    auto flush = [&] {
      if (!points.empty())
        out << "<polyline fill=\"none\" stroke=\"#d22\" stroke-width=\"3\" points=\"" << points
            << "\"/>\n";
      points.clear();
    };
    for (const auto& p : route) {
      if (floor_of_height(map, p.z()) != f) {
        flush();
        continue;
      }
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%.1f,%.1f ", sx(p.x()), sy(p.y()));
      points += buffer;
    }
    flush();
  }
  out << "</svg>\n";
  return out.str();
}

std::vector<std::string> write_floor_svgs(const NavigationMap& map, const std::string& dir,
                                          const std::vector<Polyline>& routes) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::vector<std::string> paths;
  for (int f = 0; f < map.floor_count(); ++f) {
    const std::string path =
        (std::filesystem::path(dir) / ("floor_" + std::to_string(f + map.lowest_floor()) + ".svg"))
            .string();
    const std::string temp = path + ".tmp";
    {
      std::ofstream out(temp);
      out << floor_svg(map, f, routes);
      if (!out) throw InputError("cannot write " + temp);
    }
    std::filesystem::rename(temp, path, ec);
    if (ec) throw InputError("cannot write " + path + ": " + ec.message());
    paths.push_back(path);
  }
  return paths;
}

}  // namespace munes::voxel
