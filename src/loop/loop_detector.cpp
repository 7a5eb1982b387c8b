#include "munes/loop/loop_detector.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>

namespace munes::loop {

const char* to_string(CandidateSource source) {
  return source == CandidateSource::kPosition ? "position" : "scan_context";
}

LoopDescriptor make_loop_descriptor(const std::vector<LevelPoint>& points, double floor_below_m,
                                    const ScanContextConfig& context,
                                    const WallImageConfig& walls) {
  return {make_scan_context(points, floor_below_m, context),
          make_wall_image(points, floor_below_m, walls)};
}

// One floor's ring keys. nanoflann's dynamic index adds points without a
// rebuild (a log-structured forest of static trees).
struct LoopDetector::Tree {
  struct Dataset {
    const std::vector<LoopDescriptor>* descriptors = nullptr;
    std::vector<std::size_t> members;  ///< positions in descriptors, in the order added
    std::size_t kdtree_get_point_count() const { return members.size(); }
    float kdtree_get_pt(std::size_t i, std::size_t d) const {
      return (*descriptors)[members[i]].context.ring_key(static_cast<Eigen::Index>(d));
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Index =
      nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<float, Dataset>,
                                                 Dataset, -1, std::size_t>;

  Tree(const std::vector<LoopDescriptor>* descriptors, int dim) {
    data.descriptors = descriptors;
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
  if (!tree) tree = std::make_unique<Tree>(&descriptors_, config_.context.rings);
  return *tree;
}

void LoopDetector::release(const LoopKeyframe& k) {
  while (!pending_.empty()) {
    const LoopKeyframe& e = entries_[pending_.front()];
    if (k.stamp - e.stamp <= config_.exclude_recent_s ||
        k.path_m - e.path_m <= config_.exclude_path_m)
      break;
    if (by_appearance(e)) tree_of(e.floor_label).add(pending_.front());
    searchable_[tree_key(e.floor_label)].push_back(pending_.front());
    pending_.pop_front();
  }
}

double LoopDetector::search_radius(const LoopKeyframe& older, const LoopKeyframe& k) const {
  return config_.position_floor_m + config_.drift_per_m * std::max(0.0, k.path_m - older.path_m);
}

std::optional<PlaceOffset> LoopDetector::walls_fit(const WallImage& walls, std::size_t position,
                                                   double yaw, CandidateSource source) const {
  const PlaceOffset o = place_offset(walls, descriptors_[position].walls, yaw, config_.walls);
  if (source == CandidateSource::kPosition)
    return o.overlap >= config_.position_min_wall_overlap &&
                   o.offset.norm() <= config_.position_max_offset_m
               ? std::optional<PlaceOffset>(o)
               : std::nullopt;
  if (o.overlap < config_.min_wall_overlap || o.offset.norm() > config_.max_offset_m ||
      !o.peaked(config_.max_runner_up))
    return std::nullopt;
  return o;
}

// The nearest older keyframes of the floor within the drift's reach whose
// walls, turned by the estimates' headings, land where the estimates put
// them (within that reach); the best fit among them.
std::optional<LoopCandidate> LoopDetector::by_position(const LoopKeyframe& k,
                                                       const WallImage& walls) const {
  const auto found = searchable_.find(tree_key(k.floor_label));
  if (found == searchable_.end()) return std::nullopt;
  struct Near {
    double distance, radius;
    std::size_t position;
    bool operator<(const Near& o) const {
      return distance != o.distance ? distance < o.distance : position < o.position;
    }
  };
  std::vector<Near> near;
  for (std::size_t position : found->second) {
    const LoopKeyframe& e = entries_[position];
    const double radius = search_radius(e, k);
    if (radius > config_.max_position_radius_m) continue;
    const double d = (e.position - k.position).norm();
    if (d <= radius) near.push_back({d, radius, position});
  }
  const std::size_t checks = std::min<std::size_t>(config_.position_checks, near.size());
  std::partial_sort(near.begin(), near.begin() + checks, near.end());
  std::optional<LoopCandidate> best;
  for (std::size_t i = 0; i < checks; ++i) {
    const LoopKeyframe& e = entries_[near[i].position];
    const double yaw = std::remainder(k.yaw_rad - e.yaw_rad, 2 * M_PI);
    const std::optional<PlaceOffset> o =
        walls_fit(walls, near[i].position, yaw, CandidateSource::kPosition);
    if (!o) continue;
    // The estimate's offset in the match's levelled frame, against the walls'.
    const Eigen::Vector2d expected = Eigen::Rotation2Dd(-e.yaw_rad) * (k.position - e.position);
    const double radius = near[i].radius;
    if ((o->offset.cast<double>() - expected).norm() > radius) continue;
    if (!best || o->overlap > best->walls.overlap)
      best = LoopCandidate{k.id, e.id, CandidateSource::kPosition, 1.0, o->yaw_rad, *o, radius};
  }
  return best;
}

// The Scan Context candidates by ring key, compared in full, the closest
// checked by their walls; the best fit among them.
std::optional<LoopCandidate> LoopDetector::by_scan_context(const LoopKeyframe& k,
                                                           const LoopDescriptor& d) const {
  const auto found = trees_.find(tree_key(k.floor_label));
  if (found == trees_.end() || found->second->data.members.empty()) return std::nullopt;
  const Tree& tree = *found->second;
  const std::size_t n =
      std::min<std::size_t>(config_.ring_key_neighbours, tree.data.members.size());
  std::vector<std::size_t> nearest(n);
  std::vector<float> squared(n);
  nanoflann::KNNResultSet<float, std::size_t> result(n);
  result.init(nearest.data(), squared.data());
  tree.index->findNeighbors(result, d.context.ring_key.data(), nanoflann::SearchParams());
  std::vector<std::pair<ContextMatch, std::size_t>> matches;
  for (std::size_t i = 0; i < result.size(); ++i) {
    const std::size_t position = tree.data.members[nearest[i]];
    const ContextMatch m = compare(d.context, descriptors_[position].context, config_.context);
    if (m.distance <= config_.distance_threshold) matches.push_back({m, position});
  }
  std::sort(matches.begin(), matches.end(),
            [](const auto& a, const auto& b) { return a.first.distance < b.first.distance; });
  if (matches.size() > static_cast<std::size_t>(config_.wall_checks))
    matches.resize(config_.wall_checks);
  std::optional<LoopCandidate> best;
  for (const auto& [m, position] : matches) {
    const std::optional<PlaceOffset> o = walls_fit(
        d.walls, position, shift_yaw(m.shift, config_.context), CandidateSource::kScanContext);
    if (!o) continue;
    if (!best || o->overlap > best->walls.overlap)
      best = LoopCandidate{k.id,
                           entries_[position].id,
                           CandidateSource::kScanContext,
                           m.distance,
                           o->yaw_rad,
                           *o,
                           search_radius(entries_[position], k)};
  }
  return best;
}

bool LoopDetector::searches(const LoopKeyframe& k) const {
  if (config_.use_floor_labels && k.floor_label == kNoFloorLabel) return false;
  return config_.use_positions || by_appearance(k);
}

std::optional<LoopCandidate> LoopDetector::add_and_query(const LoopKeyframe& k,
                                                         LoopDescriptor descriptor) {
  if (config_.use_floor_labels && k.floor_label == kNoFloorLabel) return std::nullopt;
  release(k);
  std::optional<LoopCandidate> best;
  if (config_.use_positions) best = by_position(k, descriptor.walls);
  if (!best && by_appearance(k)) best = by_scan_context(k, descriptor);
  add(k, std::move(descriptor));
  return best;
}

void LoopDetector::add(const LoopKeyframe& k, LoopDescriptor descriptor) {
  if (config_.use_floor_labels && k.floor_label == kNoFloorLabel) return;
  release(k);
  entries_.push_back(k);
  descriptors_.push_back(std::move(descriptor));
  pending_.push_back(entries_.size() - 1);
}

}  // namespace munes::loop
