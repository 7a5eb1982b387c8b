#include "munes/io/cdr.hpp"

#include <cmath>

namespace munes::io {

CdrReader::CdrReader(const std::uint8_t* bytes, std::size_t size) {
  if (bytes == nullptr || size < 4 || bytes[0] != 0x00) return;
  // Representation ids (DDS-XTypes 7.6.3.1.2): 0/1 CDR, 6/7 plain CDR2;
  // the odd ones little-endian.
  const std::uint8_t id = bytes[1];
  if (id != 0x00 && id != 0x01 && id != 0x06 && id != 0x07) return;
  big_endian_ = (id & 1) == 0;
  max_align_ = id >= 0x06 ? 4 : 8;
  p_ = bytes + 4;
  n_ = size - 4;
  ok_ = true;
}

bool CdrReader::align(std::size_t size) {
  if (!ok_) return false;
  const std::size_t a = std::min(size, max_align_);
  const std::size_t pad = (a - at_ % a) % a;
  if (pad > n_ - at_) return fail();
  at_ += pad;
  return true;
}

bool CdrReader::bytes(std::uint32_t len, const std::uint8_t** where) {
  if (!ok_ || len > n_ - at_) return fail();
  *where = p_ + at_;
  at_ += len;
  return true;
}

bool CdrReader::text(std::string& s) {
  std::uint32_t len = 0;
  const std::uint8_t* where = nullptr;
  if (!get(len) || !bytes(len, &where)) return false;
  std::size_t chars = len;
  if (chars > 0 && where[chars - 1] == '\0') --chars;
  s.assign(reinterpret_cast<const char*>(where), chars);
  return true;
}

bool CdrReader::header(double& stamp, std::string& frame) {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  if (!get(sec) || !get(nanosec) || !text(frame)) return false;
  stamp = sec + nanosec * 1e-9;
  return true;
}

CdrWriter& CdrWriter::text(std::string_view s) {
  put(static_cast<std::uint32_t>(s.size() + 1));
  out_.insert(out_.end(), s.begin(), s.end());
  out_.push_back(0);
  return *this;
}

CdrWriter& CdrWriter::bytes(const std::uint8_t* data, std::size_t n) {
  out_.insert(out_.end(), data, data + n);
  return *this;
}

CdrWriter& CdrWriter::header(double stamp, std::string_view frame) {
  const double sec = std::floor(stamp);
  auto nanosec = static_cast<std::uint32_t>(std::llround((stamp - sec) * 1e9));
  auto s = static_cast<std::int32_t>(sec);
  if (nanosec >= 1000000000u) ++s, nanosec -= 1000000000u;
  return put(s).put(nanosec).text(frame);
}

}  // namespace munes::io
