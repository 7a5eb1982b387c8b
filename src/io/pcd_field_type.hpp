#pragma once
// Private to src/io: dispatch from a PCD TYPE/SIZE pair to the C++ type.
#include <cstdint>
#include <string>

#include "munes/core/error.hpp"

namespace munes::io::detail {

/// Calls f(T{}) with the C++ type of a PCD field. Throws InputError for a
/// pair PCD does not define.
template <typename F>
decltype(auto) with_field_type(char type, int size, F&& f) {
  switch (type) {
    case 'F':
      if (size == 4) return f(float{});
      if (size == 8) return f(double{});
      break;
    case 'I':
      if (size == 1) return f(std::int8_t{});
      if (size == 2) return f(std::int16_t{});
      if (size == 4) return f(std::int32_t{});
      if (size == 8) return f(std::int64_t{});
      break;
    case 'U':
      if (size == 1) return f(std::uint8_t{});
      if (size == 2) return f(std::uint16_t{});
      if (size == 4) return f(std::uint32_t{});
      if (size == 8) return f(std::uint64_t{});
      break;
    default:
      break;
  }
  throw InputError(std::string("unsupported PCD field type ") + type + " of size " +
                   std::to_string(size));
}

}  // namespace munes::io::detail
