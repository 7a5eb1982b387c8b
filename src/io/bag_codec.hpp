#pragma once
// Decompression of a bag chunk (bz2, lz4 or zstd), bounded by the size its header
// claims: damaged data yields what decoded before the damage, never more.
#include <cstdint>
#include <string>
#include <vector>

namespace munes::io {

struct Decompressed {
  std::vector<std::uint8_t> bytes;
  bool complete = false;  ///< all `expected` bytes came out without an error
};

/// `compression` is the chunk header's: "none", "bz2", "lz4" (roslz4 and
/// MCAP write the LZ4 frame format) or "zstd". An unknown name gives nothing.
/// `buffer`: storage to reuse for the output (a chunk evicted from a cache).
Decompressed decompress_chunk(const std::string& compression, const std::uint8_t* data,
                              std::size_t size, std::size_t expected,
                              std::vector<std::uint8_t> buffer = {});

}  // namespace munes::io
