#include "crc32.hpp"

#include <zlib.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>

namespace munes::io {
namespace {

// zlib on the register as it is (zlib inverts it on the way in and out).
std::uint32_t table_crc(std::uint32_t reg, const std::uint8_t* p, std::size_t n) {
  std::uint32_t crc = ~reg;
  while (n > 0) {
    const auto now = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = static_cast<std::uint32_t>(::crc32(crc, p, now));
    p += now, n -= now;
  }
  return ~crc;
}

#if defined(__x86_64__)
// The register folded over n bytes (n >= 64, a multiple of 16). Constants
// for the reflected polynomial 0x1DB710641: x^(4*128+32), x^(4*128-32)
// mod P (fold by 64 bytes); x^(128+32), x^(128-32) (by 16); x^64 (64 to
// 32 bits); and Barrett's mu and P.
#define MUNES_PCLMUL __attribute__((target("pclmul,sse4.1")))

MUNES_PCLMUL inline __m128i load(const std::uint8_t* at) {
  return _mm_loadu_si128(reinterpret_cast<const __m128i*>(at));
}
// x's low half times k's low, its high half times k's high.
MUNES_PCLMUL inline __m128i fold(__m128i x, __m128i k) {
  return _mm_xor_si128(_mm_clmulepi64_si128(x, k, 0x00), _mm_clmulepi64_si128(x, k, 0x11));
}

MUNES_PCLMUL std::uint32_t folded_crc(std::uint32_t reg, const std::uint8_t* p, std::size_t n) {
  const __m128i k1k2 = _mm_set_epi64x(0x1c6e41596, 0x154442bd4);
  const __m128i k3k4 = _mm_set_epi64x(0x0ccaa009e, 0x1751997d0);
  const __m128i k5 = _mm_set_epi64x(0, 0x163cd6124);
  const __m128i mask32 = _mm_set_epi32(0, 0, 0, -1);
  const __m128i mu_p = _mm_set_epi64x(0x1f7011641, 0x1db710641);

  __m128i x1 = _mm_xor_si128(load(p), _mm_cvtsi32_si128(static_cast<int>(reg)));
  __m128i x2 = load(p + 16), x3 = load(p + 32), x4 = load(p + 48);
  p += 64, n -= 64;
  for (; n >= 64; p += 64, n -= 64) {
    x1 = _mm_xor_si128(fold(x1, k1k2), load(p));
    x2 = _mm_xor_si128(fold(x2, k1k2), load(p + 16));
    x3 = _mm_xor_si128(fold(x3, k1k2), load(p + 32));
    x4 = _mm_xor_si128(fold(x4, k1k2), load(p + 48));
  }
  x1 = _mm_xor_si128(fold(x1, k3k4), x2);
  x1 = _mm_xor_si128(fold(x1, k3k4), x3);
  x1 = _mm_xor_si128(fold(x1, k3k4), x4);
  for (; n >= 16; p += 16, n -= 16) x1 = _mm_xor_si128(fold(x1, k3k4), load(p));
  // 128 bits to 64 (appending 32 zero bits), then to 32.
  x1 = _mm_xor_si128(_mm_srli_si128(x1, 8), _mm_clmulepi64_si128(x1, k3k4, 0x10));
  x1 = _mm_xor_si128(_mm_srli_si128(x1, 4),
                     _mm_clmulepi64_si128(_mm_and_si128(x1, mask32), k5, 0x00));
  // Barrett reduction, bit-reflected.
  __m128i t = _mm_clmulepi64_si128(_mm_and_si128(x1, mask32), mu_p, 0x10);
  t = _mm_clmulepi64_si128(_mm_and_si128(t, mask32), mu_p, 0x00);
  return static_cast<std::uint32_t>(_mm_extract_epi32(_mm_xor_si128(x1, t), 1));
}

bool has_pclmul() {
  static const bool yes = __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("sse4.1");
  return yes;
}
#endif

}  // namespace

std::uint32_t crc32(std::uint32_t crc, const std::uint8_t* p, std::size_t n) {
  std::uint32_t reg = ~crc;
#if defined(__x86_64__)
  if (n >= 64 && has_pclmul()) {
    const std::size_t bulk = n & ~std::size_t{15};
    reg = folded_crc(reg, p, bulk);
    p += bulk, n -= bulk;
  }
#endif
  return ~table_crc(reg, p, n);
}

}  // namespace munes::io
