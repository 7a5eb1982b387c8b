#pragma once
// What the ROS1 bag and MCAP readers share: both store messages in chunks
// (maybe compressed), each chunk indexed by the records after it, and both
// hand messages over in time order from references found in the structure.
#include <cstdint>
#include <functional>
#include <list>
#include <optional>
#include <queue>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "bag_codec.hpp"
#include "munes/io/recording.hpp"

namespace munes::io {

inline constexpr std::uint32_t kNoChunk = 0xffffffffu;

/// The decompressed chunks recently read, most recent first. A chunk that
/// gave nothing is not tried again; each chunk that did not come out whole
/// is counted once in `damage.skipped_chunks`. The storage of a chunk let go
/// is reused for the next (a chunk is megabytes: fresh memory for each costs
/// a page fault every 4 KiB).
class ChunkCache {
 public:
  using Load = std::function<Decompressed(std::vector<std::uint8_t> reuse)>;
  /// The chunk's bytes (what decoded before any damage), or null.
  /// `load` decompresses it into the storage it is given.
  const std::vector<std::uint8_t>* get(std::uint32_t id, const Load& load, BagDamage& damage) {
    for (auto it = cache_.begin(); it != cache_.end(); ++it)
      if (it->first == id) {
        cache_.splice(cache_.begin(), cache_, it);
        return &cache_.front().second;
      }
    if (broken_.count(id)) return nullptr;
    Decompressed d = load(std::move(spare_));
    spare_.clear();
    if (!d.complete && damaged_.insert(id).second) ++damage.skipped_chunks;
    if (d.bytes.empty()) {
      broken_.insert(id);
      spare_ = std::move(d.bytes);
      return nullptr;
    }
    constexpr std::size_t kCachedChunks = 4;
    if (cache_.size() >= kCachedChunks) {
      spare_ = std::move(cache_.back().second);
      cache_.pop_back();
    }
    cache_.emplace_front(id, std::move(d.bytes));
    return &cache_.front().second;
  }

 private:
  std::list<std::pair<std::uint32_t, std::vector<std::uint8_t>>> cache_;
  std::vector<std::uint8_t> spare_;
  std::unordered_set<std::uint32_t> broken_, damaged_;
};

/// Hands over the messages of `all` that `wants` accepts, earliest first
/// (`later` orders them). `deliver` reads and hands over one, false when
/// its record is not what the reference says; a chunk whose index turns out
/// wrong is then read record by record by `rescan` (nullopt: the chunk is
/// unreadable; what it finds is numbered from `seq`), what its index
/// promised ignored and what was handed over not handed over again. Ref has
/// `chunk` (kNoChunk: in the file), `pos`, `seq` and `from_index`.
template <typename Ref, typename Later>
void read_in_order(const std::vector<Ref>& all, Later later,
                   const std::function<bool(const Ref&)>& wants,
                   const std::function<bool(const Ref&)>& deliver,
                   const std::function<std::optional<std::vector<Ref>>(std::uint32_t)>& rescan,
                   std::uint64_t& seq, BagDamage& damage) {
  std::priority_queue<Ref, std::vector<Ref>, Later> queue(later);
  for (const Ref& r : all)
    if (wants(r)) queue.push(r);
  std::unordered_set<std::uint32_t> rescanned;
  std::unordered_map<std::uint32_t, std::unordered_set<std::uint64_t>> given;
  while (!queue.empty()) {
    const Ref ref = queue.top();
    queue.pop();
    if (ref.from_index && rescanned.count(ref.chunk)) continue;
    if (ref.chunk != kNoChunk && given[ref.chunk].count(ref.pos)) continue;
    if (deliver(ref)) {
      if (ref.chunk != kNoChunk) given[ref.chunk].insert(ref.pos);
      continue;
    }
    std::optional<std::vector<Ref>> found;
    if (ref.from_index) found = rescan(ref.chunk);
    if (!found) {
      ++damage.skipped_records;
      continue;
    }
    rescanned.insert(ref.chunk);
    ++damage.unindexed_chunks;
    for (Ref r : *found)
      if (wants(r)) r.seq = seq++, queue.push(r);
  }
}

}  // namespace munes::io
