#include "munes/loop/wall_image.hpp"

#include <Eigen/Geometry>
#include <bit>
#include <cmath>

namespace munes::loop {
namespace {

constexpr int kN = WallImageConfig::kCells;
using Rows = std::array<std::uint64_t, kN>;

// Coordinate v in cells from the corner of a grid of `cells` cells of
// `cell` centred on the sensor: on the grid in [0, cells).
float grid_coordinate(float v, float cell, int cells) { return v / cell + cells / 2; }

bool on_grid(float g, int cells) { return g >= 0 && g < cells; }  // false for NaN

// The cell of coordinate v; out of the grid: -1.
int cell_of(float v, float cell, int cells) {
  const float g = grid_coordinate(v, cell, cells);
  return on_grid(g, cells) ? static_cast<int>(g) : -1;
}

std::uint64_t shifted(std::uint64_t row, int dx) { return dx >= 0 ? row << dx : row >> -dx; }

Rows rasterise(const std::vector<Eigen::Vector2f>& points, const Eigen::Matrix2f& turn,
               float cell) {
  Rows rows{};
  for (const Eigen::Vector2f& p : points) {
    const Eigen::Vector2f q = turn * p;
    const int x = cell_of(q.x(), cell, kN), y = cell_of(q.y(), cell, kN);
    if (x >= 0 && y >= 0) rows[y] |= std::uint64_t{1} << x;
  }
  return rows;
}

int popcount(const Rows& rows) {
  int n = 0;
  for (const std::uint64_t r : rows) n += std::popcount(r);
  return n;
}

// The share of the query's cells (rows q) moved by (dx, dy) cells that land
// on the candidate's dilated walls, among those that stay on its grid (the
// candidate saw nothing beyond it); 0 when most left the grid. Most of a
// query's time is these popcounts: on x86-64 a clone uses the CPU's
// instruction where it has one.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("popcnt", "default")))
#endif
double
landing_share(const Rows& q, int cells, const Rows& c, int dx, int dy) {
  int on = 0, inside = 0;
  for (int y = std::max(0, -dy); y < std::min(kN, kN - dy); ++y) {
    if (!q[y]) continue;
    const std::uint64_t moved = shifted(q[y], dx);
    on += std::popcount(moved & c[y + dy]);
    inside += std::popcount(moved);
  }
  return 2 * inside > cells ? double(on) / inside : 0.0;
}

}  // namespace

WallImage make_wall_image(const std::vector<LevelPoint>& points, double floor_below_m,
                          const WallImageConfig& c) {
  WallImage image;
  constexpr int kFine = 2 * kN;  // the fine grid's side: half cells
  const float fine = static_cast<float>(c.cell_m / 2);
  const float low = static_cast<float>(c.min_height_m - floor_below_m);
  const float high = static_cast<float>(c.max_height_m - floor_below_m);
  std::array<std::uint64_t, 2 * kFine> seen{};  // kFine rows of two words
  // Without branches: a point off the band or the grid sets no bit. Wall
  // heights fall either side of the band's bounds at random, which a branch
  // predictor cannot follow (38 against 24 us a keyframe).
  for (const LevelPoint& p : points) {
    const float gx = grid_coordinate(p.x(), fine, kFine), gy = grid_coordinate(p.y(), fine, kFine);
    const bool in = p.z() >= low && p.z() <= high && on_grid(gx, kFine) && on_grid(gy, kFine);
    const int fx = in ? static_cast<int>(gx) : 0, fy = in ? static_cast<int>(gy) : 0;
    seen[2 * fy + fx / 64] |= std::uint64_t{in} << (fx % 64);
  }
  Rows occupied{};
  for (int fy = 0; fy < kFine; ++fy)
    for (int w = 0; w < 2; ++w)
      for (std::uint64_t bits = seen[2 * fy + w]; bits; bits &= bits - 1) {
        const int fx = 64 * w + std::countr_zero(bits);
        image.points.emplace_back((fx - kN + 0.5f) * fine, (fy - kN + 0.5f) * fine);
        occupied[fy / 2] |= std::uint64_t{1} << (fx / 2);
      }
  for (int y = 0; y < kN; ++y) {
    std::uint64_t r = 0;
    for (int dy = -1; dy <= 1; ++dy)
      if (y + dy >= 0 && y + dy < kN) r |= occupied[y + dy];
    image.dilated[y] = r | (r << 1) | (r >> 1);
  }
  return image;
}

PlaceOffset place_offset(const WallImage& query, const WallImage& candidate, double yaw_rad,
                         const WallImageConfig& c) {
  const auto turned = [&](double yaw) {
    return rasterise(query.points, Eigen::Rotation2Df(static_cast<float>(yaw)).toRotationMatrix(),
                     static_cast<float>(c.cell_m));
  };
  PlaceOffset best;
  const Rows q = turned(yaw_rad);
  const int cells = popcount(q);
  if (cells == 0) return best;
  // Every second translation first: the candidate's walls are dilated by a
  // cell, so a peak between two of them still shows.
  const int reach = static_cast<int>(std::lround(c.search_m / c.cell_m)) / 2 * 2;
  struct Shift {
    int dx = 0, dy = 0;
    double share = -1;
  };
  std::vector<Shift> coarse;
  Shift peak;
  for (int dy = -reach; dy <= reach; dy += 2)
    for (int dx = -reach; dx <= reach; dx += 2) {
      coarse.push_back({dx, dy, landing_share(q, cells, candidate.dilated, dx, dy)});
      // Ties go to the shorter translation: the dilation makes plateaus.
      const Shift& s = coarse.back();
      if (s.share > peak.share ||
          (s.share == peak.share && dx * dx + dy * dy < peak.dx * peak.dx + peak.dy * peak.dy))
        peak = s;
    }
  const double exclusion = c.peak_exclusion_m / c.cell_m;
  for (const Shift& s : coarse)
    if (std::hypot(s.dx - peak.dx, s.dy - peak.dy) >= exclusion)
      best.runner_up = std::max(best.runner_up, s.share);
  // Then every translation round the peak, and the yaw a step either way.
  Shift fine = peak;
  best.yaw_rad = yaw_rad;
  for (const double yaw : {yaw_rad, yaw_rad - c.yaw_step_rad, yaw_rad + c.yaw_step_rad}) {
    const Rows t = yaw == yaw_rad ? q : turned(yaw);
    const int n = popcount(t);
    for (int dy = peak.dy - 1; dy <= peak.dy + 1; ++dy)
      for (int dx = peak.dx - 1; dx <= peak.dx + 1; ++dx) {
        const double on = landing_share(t, n, candidate.dilated, dx, dy);
        if (on > fine.share) fine = {dx, dy, on}, best.yaw_rad = yaw;
      }
  }
  best.overlap = fine.share;
  best.offset = Eigen::Vector2f(fine.dx, fine.dy) * static_cast<float>(c.cell_m);
  return best;
}

}  // namespace munes::loop
