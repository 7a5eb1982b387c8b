#pragma once
// A fixed-size array of zero bytes. Large ones are fresh anonymous memory
// that the kernel zeroes as it is touched (in 2 MB huge pages where allowed),
// so a search over a million nodes pays for the parts it visits, not for
// clearing the whole array, and its first (cold) query does not fault on
// every 4 kB page it visits.
#include <cstddef>
#include <type_traits>
#include <utility>

namespace munes::planning {

namespace detail {
void* allocate_zeroed(std::size_t bytes);
void free_zeroed(void* p, std::size_t bytes);
}  // namespace detail

template <class T>
class ZeroedArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  ZeroedArray() = default;
  explicit ZeroedArray(std::size_t n)
      : data_(static_cast<T*>(detail::allocate_zeroed(n * sizeof(T)))), size_(n) {}
  ZeroedArray(ZeroedArray&& o) noexcept
      : data_(std::exchange(o.data_, nullptr)), size_(std::exchange(o.size_, 0)) {}
  ZeroedArray& operator=(ZeroedArray&& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    return *this;
  }
  ~ZeroedArray() { detail::free_zeroed(data_, size_ * sizeof(T)); }

  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  std::size_t size() const { return size_; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace munes::planning
