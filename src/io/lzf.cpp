#include "munes/io/lzf.hpp"

#include <string>

#include "munes/core/error.hpp"

namespace munes::io {

// An LZF stream is a sequence of chunks, each led by a control byte c:
//   c < 32   : a literal run of c + 1 bytes follows;
//   otherwise: a back reference of length (c >> 5) + 2 (when c >> 5 == 7 the
//              next byte adds to the length) to offset ((c & 31) << 8 | next
//              byte) + 1 bytes behind the output's end. It may overlap itself.
std::vector<std::uint8_t> lzf_decompress(const std::uint8_t* data, std::size_t size,
                                         std::size_t expected_size) {
  std::vector<std::uint8_t> out;
  out.reserve(expected_size);
  std::size_t in = 0;
  auto corrupt = [&](const char* why) {
    return InputError(std::string("corrupt LZF data: ") + why + " at input byte " +
                      std::to_string(in));
  };
  while (in < size) {
    const unsigned control = data[in++];
    if (control < 32) {
      const std::size_t run = control + 1;
      if (in + run > size) throw corrupt("literal run past the end of the input");
      if (out.size() + run > expected_size) throw corrupt("output longer than expected");
      out.insert(out.end(), data + in, data + in + run);
      in += run;
      continue;
    }
    std::size_t length = control >> 5;
    if (length == 7) {
      if (in >= size) throw corrupt("back reference cut off");
      length += data[in++];
    }
    length += 2;
    if (in >= size) throw corrupt("back reference cut off");
    const std::size_t distance = (((control & 31u) << 8) | data[in++]) + 1;
    if (distance > out.size()) throw corrupt("back reference before the start");
    if (out.size() + length > expected_size) throw corrupt("output longer than expected");
    // Byte by byte: the source may overlap the bytes being written.
    std::size_t from = out.size() - distance;
    for (std::size_t k = 0; k < length; ++k) out.push_back(out[from + k]);
  }
  if (out.size() != expected_size)
    throw InputError("corrupt LZF data: expands to " + std::to_string(out.size()) +
                     " bytes, header says " + std::to_string(expected_size));
  return out;
}

}  // namespace munes::io
