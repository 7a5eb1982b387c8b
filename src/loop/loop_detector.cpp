#include "munes/loop/loop_detector.hpp"

#include <algorithm>
#include <nanoflann.hpp>

namespace munes::loop {

// One floor's ring keys. nanoflann's dynamic index adds points without a
// rebuild (a log-structured forest of static trees).
struct LoopDetector::Tree {
  struct Dataset {
    const std::vector<ScanContext>* contexts = nullptr;
    std::vector<std::size_t> members;  ///< positions in contexts, in the order added
    std::size_t kdtree_get_point_count() const { return members.size(); }
    float kdtree_get_pt(std::size_t i, std::size_t d) const {
      return (*contexts)[members[i]].ring_key(static_cast<Eigen::Index>(d));
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Index =
      nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<float, Dataset>,
                                                 Dataset, -1, std::size_t>;

  Tree(const std::vector<ScanContext>* contexts, int dim) {
    data.contexts = contexts;
    index = std::make_unique<Index>(dim, data, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }
  void add(std::size_t position) {
    data.members.push_back(position);
    index->addPoints(data.members.size() - 1, data.members.size() - 1);
  }

  Dataset data;
  std::unique_ptr<Index> index;
};

LoopDetector::LoopDetector(LoopDetectorConfig config) : config_(std::move(config)) {}
LoopDetector::~LoopDetector() = default;
LoopDetector::LoopDetector(LoopDetector&&) noexcept = default;
LoopDetector& LoopDetector::operator=(LoopDetector&&) noexcept = default;

LoopDetector::Tree& LoopDetector::tree_of(int label) {
  auto& tree = trees_[tree_key(label)];
  if (!tree) tree = std::make_unique<Tree>(&contexts_, config_.context.rings);
  return *tree;
}

std::optional<LoopCandidate> LoopDetector::best_by_walls(
    std::vector<std::pair<ContextMatch, std::size_t>> matches, std::size_t id,
    const WallImage& walls) const {
  std::sort(matches.begin(), matches.end(),
            [](const auto& a, const auto& b) { return a.first.distance < b.first.distance; });
  if (matches.size() > static_cast<std::size_t>(config_.wall_checks))
    matches.resize(config_.wall_checks);
  std::optional<LoopCandidate> best;
  for (const auto& [m, position] : matches) {
    const double yaw = shift_yaw(m.shift, config_.context);
    const PlaceOffset o = place_offset(walls, walls_[position], yaw, config_.walls);
    if (o.overlap < config_.min_wall_overlap || o.offset.norm() > config_.max_offset_m ||
        o.runner_up > config_.max_runner_up * o.overlap)
      continue;
    if (!best || o.overlap > best->walls.overlap)
      best = LoopCandidate{id, entries_[position].id, m.distance, o.yaw_rad, o};
  }
  return best;
}

std::optional<LoopCandidate> LoopDetector::add_and_query(std::size_t id, double stamp,
                                                         double path_m, int floor_label,
                                                         ScanContext context, WallImage walls) {
  if (config_.use_floor_labels && floor_label == kNoFloorLabel) return std::nullopt;
  // Older keyframes that have left the exclusion window become searchable.
  while (!pending_.empty()) {
    const Entry& e = entries_[pending_.front()];
    if (stamp - e.stamp <= config_.exclude_recent_s || path_m - e.path_m <= config_.exclude_path_m)
      break;
    tree_of(e.label).add(pending_.front());
    pending_.pop_front();
  }
  std::vector<std::pair<ContextMatch, std::size_t>> matches;
  const auto found = trees_.find(tree_key(floor_label));
  if (found != trees_.end() && found->second->data.members.size() > 0) {
    const Tree& tree = *found->second;
    const std::size_t k =
        std::min<std::size_t>(config_.ring_key_neighbours, tree.data.members.size());
    std::vector<std::size_t> nearest(k);
    std::vector<float> squared(k);
    nanoflann::KNNResultSet<float, std::size_t> result(k);
    result.init(nearest.data(), squared.data());
    tree.index->findNeighbors(result, context.ring_key.data(), nanoflann::SearchParams());
    for (std::size_t n = 0; n < result.size(); ++n) {
      const std::size_t position = tree.data.members[nearest[n]];
      const ContextMatch m = compare(context, contexts_[position], config_.context);
      if (m.distance <= config_.distance_threshold) matches.push_back({m, position});
    }
  }
  std::optional<LoopCandidate> best = best_by_walls(std::move(matches), id, walls);
  entries_.push_back({id, stamp, path_m, floor_label});
  contexts_.push_back(std::move(context));
  walls_.push_back(std::move(walls));
  pending_.push_back(entries_.size() - 1);
  return best;
}

}  // namespace munes::loop
