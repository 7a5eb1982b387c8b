#pragma once
// OMG CDR as ROS 2 serialises messages (rmw over DDS; rosbag2 stores these
// bytes as they came off the wire): a 4-byte encapsulation header, then the
// fields, each aligned to its own size counted from after that header.
// Reading checks every length against the buffer; a read past its end fails
// and leaves the reader failed, so a parse need only test the last result.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace munes::io {

class CdrReader {
 public:
  /// Reads the encapsulation header: CDR (XCDR1, what ROS 2's rmw writes)
  /// or plain CDR2 (XCDR2: 8-byte fields aligned to 4), little- or
  /// big-endian. Anything else (parameter lists, too short) leaves ok() false.
  CdrReader(const std::uint8_t* bytes, std::size_t size);
  bool ok() const { return ok_; }
  std::size_t left() const { return ok_ ? n_ - at_ : 0; }

  template <typename T>
  bool get(T& v) {
    static_assert(std::is_arithmetic_v<T>);
    if (!align(sizeof(T)) || n_ - at_ < sizeof(T)) return fail();
    std::memcpy(&v, p_ + at_, sizeof(T));
    if (big_endian_ && sizeof(T) > 1) reverse_bytes(v);
    at_ += sizeof(T);
    return true;
  }
  /// `len` raw bytes (a uint8 sequence's content, no alignment).
  bool bytes(std::uint32_t len, const std::uint8_t** where);
  /// A string: uint32 length counting its terminating NUL, the characters,
  /// the NUL (tolerated when missing; an empty length reads as "").
  bool text(std::string& s);
  /// std_msgs/msg/Header: builtin_interfaces/Time (int32 sec, uint32
  /// nanosec) and frame_id.
  bool header(double& stamp, std::string& frame);

 private:
  bool align(std::size_t size);
  bool fail() { return ok_ = false; }
  template <typename T>
  static void reverse_bytes(T& v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
  }

  const std::uint8_t* p_ = nullptr;  ///< first byte after the encapsulation header
  std::size_t n_ = 0, at_ = 0;
  std::size_t max_align_ = 8;
  bool big_endian_ = false;
  bool ok_ = false;
};

/// Little-endian CDR (XCDR1), as rmw writes it, with its header.
class CdrWriter {
 public:
  CdrWriter() : out_{0x00, 0x01, 0x00, 0x00} {}
  template <typename T>
  CdrWriter& put(T v) {
    static_assert(std::is_arithmetic_v<T> && std::endian::native == std::endian::little);
    align(sizeof(T));
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
    return *this;
  }
  CdrWriter& text(std::string_view s);
  CdrWriter& bytes(const std::uint8_t* data, std::size_t n);
  CdrWriter& header(double stamp, std::string_view frame);
  const std::vector<std::uint8_t>& data() const { return out_; }
  std::vector<std::uint8_t> take() { return std::move(out_); }

 private:
  void align(std::size_t size) {
    while ((out_.size() - 4) % size) out_.push_back(0);
  }
  std::vector<std::uint8_t> out_;
};

}  // namespace munes::io
