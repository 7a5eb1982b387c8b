#pragma once
// Little-endian fields over a buffer, every read checked against its end:
// a read that does not fit fails and moves nothing. ROS1 messages and bag
// records and MCAP records are all laid out this way (strings with a u32
// length before them).
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

namespace munes::io {

class WireReader {
 public:
  static_assert(std::endian::native == std::endian::little, "munes reads on little-endian hosts");
  WireReader(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  template <typename T>
  bool get(T& v) {
    if (n_ - at_ < sizeof(T)) return false;
    std::memcpy(&v, p_ + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool bytes(std::uint64_t len, const std::uint8_t** where) {
    if (len > n_ - at_) return false;
    *where = p_ + at_;
    at_ += len;
    return true;
  }
  bool text(std::string& s) {
    std::uint32_t len = 0;
    const std::uint8_t* where = nullptr;
    if (!get(len) || !bytes(len, &where)) return false;
    s.assign(reinterpret_cast<const char*>(where), len);
    return true;
  }
  std::size_t at() const { return at_; }
  std::size_t left() const { return n_ - at_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_, at_ = 0;
};

}  // namespace munes::io
