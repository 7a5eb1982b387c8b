#include "munes/sim/floor_grid.hpp"

#include <cmath>
#include <limits>
#include <queue>

namespace munes::sim {

FloorGrid::FloorGrid(const BuildingSpec& spec, const BuildingGeometry& g, int floor,
                     double resolution, double radius)
    : floor_(floor), res_(resolution) {
  const Rect& fp = spec.footprint;
  origin_ = {fp.x0, fp.y0};
  nx_ = static_cast<int>(std::ceil(fp.width() / res_));
  ny_ = static_cast<int>(std::ceil(fp.depth() / res_));
  occupied_.assign(static_cast<size_t>(nx_) * ny_, 0);
  auto mark = [&](double x0, double y0, double x1, double y1) {
    const int i0 = std::max(0, static_cast<int>(std::floor((x0 - origin_.x()) / res_)));
    const int j0 = std::max(0, static_cast<int>(std::floor((y0 - origin_.y()) / res_)));
    const int i1 = std::min(nx_ - 1, static_cast<int>(std::ceil((x1 - origin_.x()) / res_)));
    const int j1 = std::min(ny_ - 1, static_cast<int>(std::ceil((y1 - origin_.y()) / res_)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Eigen::Vector2d c = center(i, j);
        if (c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1) occupied_[index(i, j)] = 1;
      }
  };
  const double fz = spec.floor_z(floor);
  for (const Box& b : g.solids) {
    if (b.hi.z() <= fz + 0.05 || b.lo.z() >= fz + 1.9) continue;
    mark(b.lo.x() - radius, b.lo.y() - radius, b.hi.x() + radius, b.hi.y() + radius);
  }
  // Stairwells and shafts are entered only by the stairs and elevator moves.
  for (const StairwellLayout& s : g.stairwells) {
    const Rect& r = s.spec->rect;
    mark(r.x0 - radius, r.y0 - radius, r.x1 + radius, r.y1 + radius);
  }
  for (const ElevatorLayout& e : g.elevators) {
    const Rect& r = e.shaft;
    mark(r.x0 - radius, r.y0 - radius, r.x1 + radius, r.y1 + radius);
  }
}

Eigen::Vector2d FloorGrid::center(int ix, int iy) const {
  return origin_ + Eigen::Vector2d{(ix + 0.5) * res_, (iy + 0.5) * res_};
}

bool FloorGrid::cell_of(const Eigen::Vector2d& p, int& ix, int& iy) const {
  ix = static_cast<int>(std::floor((p.x() - origin_.x()) / res_));
  iy = static_cast<int>(std::floor((p.y() - origin_.y()) / res_));
  return ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_;
}

bool FloorGrid::free(const Eigen::Vector2d& p) const {
  int ix, iy;
  return cell_of(p, ix, iy) && !occupied_[index(ix, iy)];
}

bool FloorGrid::line_free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / (res_ * 0.5))));
  for (int k = 0; k <= n; ++k)
    if (!free(a + (b - a) * (static_cast<double>(k) / n))) return false;
  return true;
}

std::optional<Eigen::Vector2d> FloorGrid::nearest_free(const Eigen::Vector2d& p,
                                                       double max_distance) const {
  if (free(p)) return p;
  int cx, cy;
  cell_of(p, cx, cy);
  const int reach = static_cast<int>(std::ceil(max_distance / res_));
  std::optional<Eigen::Vector2d> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int j = cy - reach; j <= cy + reach; ++j)
    for (int i = cx - reach; i <= cx + reach; ++i) {
      if (i < 0 || j < 0 || i >= nx_ || j >= ny_ || occupied_[index(i, j)]) continue;
      const double d = (center(i, j) - p).norm();
      if (d < best_d && d <= max_distance) {
        best_d = d;
        best = center(i, j);
      }
    }
  return best;
}

std::optional<std::vector<Eigen::Vector2d>> FloorGrid::plan(const Eigen::Vector2d& from,
                                                            const Eigen::Vector2d& to) const {
  int sx, sy, gx, gy;
  if (!cell_of(from, sx, sy) || !cell_of(to, gx, gy)) return std::nullopt;
  if (occupied_[index(sx, sy)] || occupied_[index(gx, gy)]) return std::nullopt;
  const size_t n = occupied_.size();
  std::vector<float> cost(n, std::numeric_limits<float>::infinity());
  std::vector<int> parent(n, -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  auto h = [&](int i, int j) { return static_cast<float>(std::hypot(i - gx, j - gy)); };
  const int start = index(sx, sy), goal = index(gx, gy);
  cost[start] = 0;
  open.push({h(sx, sy), start});
  static const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    auto [f, cur] = open.top();
    open.pop();
    if (cur == goal) break;
    const int ci = cur % nx_, cj = cur / nx_;
    if (f - h(ci, cj) > cost[cur] + 1e-4f) continue;  // stale entry
    for (int k = 0; k < 8; ++k) {
      const int ni = ci + dx[k], nj = cj + dy[k];
      if (ni < 0 || nj < 0 || ni >= nx_ || nj >= ny_) continue;
      const int nb = index(ni, nj);
      if (occupied_[nb]) continue;
      if (k >= 4 && (occupied_[index(ci + dx[k], cj)] || occupied_[index(ci, cj + dy[k])]))
        continue;
      const float c = cost[cur] + (k < 4 ? 1.0f : 1.41421356f);
      if (c < cost[nb]) {
        cost[nb] = c;
        parent[nb] = cur;
        open.push({c + h(ni, nj), nb});
      }
    }
  }
  if (parent[goal] < 0 && goal != start) return std::nullopt;
  std::vector<Eigen::Vector2d> cells;
  for (int c = goal; c != -1; c = parent[c]) cells.push_back(center(c % nx_, c / nx_));
  std::reverse(cells.begin(), cells.end());
  cells.front() = from;
  cells.back() = to;
  // Shortcut: keep the farthest visible point, repeatedly.
  std::vector<Eigen::Vector2d> out{cells.front()};
  size_t i = 0;
  while (i + 1 < cells.size()) {
    size_t j = i + 1;
    while (j + 1 < cells.size() && line_free(cells[i], cells[j + 1])) ++j;
    out.push_back(cells[j]);
    i = j;
  }
  return out;
}

}  // namespace munes::sim
