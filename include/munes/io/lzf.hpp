#pragma once
// LZF decompression, the codec of PCD's DATA binary_compressed.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace munes::io {

/// Decompresses an LZF stream that must expand to exactly `expected_size`
/// bytes. Throws InputError when the stream is corrupt (a back reference
/// before the start, a run past the end, or the wrong total size).
std::vector<std::uint8_t> lzf_decompress(const std::uint8_t* data, std::size_t size,
                                         std::size_t expected_size);

}  // namespace munes::io
