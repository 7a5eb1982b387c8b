#pragma once
// CRC-32 (IEEE 802.3, reflected; zlib's and MCAP's), with zlib's calling
// convention: crc32(0, p, n), or a running value. Where the processor has
// carry-less multiplication (PCLMULQDQ, x86-64 since 2010) the bulk is folded
// 64 bytes at a time (Gopal et al., "Fast CRC Computation for Generic
// Polynomials Using PCLMULQDQ", Intel 2009); zlib's table method computes the
// rest and everything elsewhere. An MCAP reader checks the CRC of every byte
// it reads, so this is as fast as the bytes come off the page cache.
#include <cstddef>
#include <cstdint>

namespace munes::io {

std::uint32_t crc32(std::uint32_t crc, const std::uint8_t* p, std::size_t n);

}  // namespace munes::io
