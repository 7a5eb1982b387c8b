#pragma once
// A stream's items held back one at a time so that a corrupt stamp costs
// one item: an item whose stamp lies ahead of the next one's, while the
// next follows the last released item, is the odd one out (a bad header),
// not a clock that jumped (after which every item stays ahead). Without
// this, every item after a stamp of 4294967295 s looks like time going
// backwards and is dropped.
#include <optional>
#include <utility>

namespace munes {

template <typename Item>
class StampOutlierFilter {
 public:
  /// The item now released, if any (each push releases the one before).
  std::optional<Item> push(Item item) {
    if (!held_) {
      held_ = std::move(item);
      return std::nullopt;
    }
    if (item.stamp < held_->stamp && (!released_ || item.stamp > *released_)) {
      ++dropped_;
      held_ = std::move(item);
      return std::nullopt;
    }
    std::optional<Item> out = std::move(held_);
    released_ = out->stamp;
    held_ = std::move(item);
    return out;
  }
  /// The last item, at the end of the stream.
  std::optional<Item> finish() {
    std::optional<Item> out = std::move(held_);
    held_.reset();
    return out;
  }
  std::size_t dropped() const { return dropped_; }

 private:
  std::optional<Item> held_;
  std::optional<double> released_;
  std::size_t dropped_ = 0;
};

}  // namespace munes
