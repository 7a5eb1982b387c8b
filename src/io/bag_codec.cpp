#include "bag_codec.hpp"

#include <bzlib.h>
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>

namespace munes::io {
namespace {

// The output grows as data decodes, so a damaged size claim costs nothing
// until bytes really come out.
constexpr std::size_t kGrowth = 1 << 20;

std::size_t grow(std::vector<std::uint8_t>& out, std::size_t used, std::size_t expected) {
  out.resize(std::min(expected, std::max(out.size(), used + kGrowth)));
  return out.size() - used;
}

Decompressed bz2(const std::uint8_t* data, std::size_t size, std::size_t expected,
                 std::vector<std::uint8_t> buffer) {
  Decompressed out;
  out.bytes = std::move(buffer);
  out.bytes.clear();
  bz_stream s{};
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) return {};
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(data));
  // bzlib counts in unsigned int: feed it in pieces it can count.
  std::size_t in_left = size, used = 0;
  int rc = BZ_OK;
  while (used < expected) {
    const unsigned in_now = static_cast<unsigned>(std::min<std::size_t>(in_left, 1u << 30));
    const unsigned room = static_cast<unsigned>(grow(out.bytes, used, expected));
    s.avail_in = in_now;
    s.avail_out = room;
    s.next_out = reinterpret_cast<char*>(out.bytes.data() + used);
    rc = BZ2_bzDecompress(&s);
    in_left -= in_now - s.avail_in;
    used += room - s.avail_out;
    const bool progress = s.avail_in != in_now || s.avail_out != room;
    if (rc != BZ_OK || !progress) break;
  }
  BZ2_bzDecompressEnd(&s);
  out.bytes.resize(used);
  out.complete = rc == BZ_STREAM_END && used == expected;
  return out;
}

Decompressed lz4(const std::uint8_t* data, std::size_t size, std::size_t expected,
                 std::vector<std::uint8_t> buffer) {
  Decompressed out;
  out.bytes = std::move(buffer);
  out.bytes.clear();
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return {};
  std::size_t in_pos = 0, used = 0, hint = 1;
  while (hint != 0 && in_pos < size && used < expected) {
    std::size_t in_n = size - in_pos, out_n = grow(out.bytes, used, expected);
    hint = LZ4F_decompress(ctx, out.bytes.data() + used, &out_n, data + in_pos, &in_n, nullptr);
    if (LZ4F_isError(hint)) break;
    in_pos += in_n;
    used += out_n;
    if (in_n == 0 && out_n == 0) break;  // no progress: damaged or cut short
  }
  LZ4F_freeDecompressionContext(ctx);
  out.bytes.resize(used);
  out.complete = !LZ4F_isError(hint) && used == expected;
  return out;
}

Decompressed zstd(const std::uint8_t* data, std::size_t size, std::size_t expected,
                  std::vector<std::uint8_t> buffer) {
  Decompressed out;
  out.bytes = std::move(buffer);
  out.bytes.clear();
  // One frame that says its size, as MCAP writers make a chunk: decoded in
  // one call straight into its place. Anything else (several frames, no
  // size, damage) streams, keeping what decoded before the damage.
  struct Context {
    ZSTD_DCtx* ctx = ZSTD_createDCtx();
    ~Context() { ZSTD_freeDCtx(ctx); }
  };
  thread_local Context one_shot;
  // A size claimed far beyond what the input can hold (zstd's ratio on
  // sensor data is a few) is not allocated at once: streaming grows the
  // output only as bytes come out.
  constexpr std::size_t kLargestRatio = 256;
  if (one_shot.ctx && expected <= kLargestRatio * size &&
      ZSTD_getFrameContentSize(data, size) == expected &&
      ZSTD_findFrameCompressedSize(data, size) == size) {
    out.bytes.resize(expected);
    const std::size_t n = ZSTD_decompressDCtx(one_shot.ctx, out.bytes.data(), expected, data, size);
    if (!ZSTD_isError(n) && n == expected) {
      out.complete = true;
      return out;
    }
    out.bytes.clear();
  }
  ZSTD_DStream* ctx = ZSTD_createDStream();
  if (ctx == nullptr) return {};
  ZSTD_inBuffer in{data, size, 0};
  std::size_t used = 0, hint = 1;
  while (hint != 0 && used < expected) {
    const std::size_t room = grow(out.bytes, used, expected);
    ZSTD_outBuffer o{out.bytes.data() + used, room, 0};
    const std::size_t in_before = in.pos;
    hint = ZSTD_decompressStream(ctx, &o, &in);
    used += o.pos;
    if (ZSTD_isError(hint) || (o.pos == 0 && in.pos == in_before)) break;  // damaged or cut
  }
  ZSTD_freeDStream(ctx);
  out.bytes.resize(used);
  out.complete = !ZSTD_isError(hint) && used == expected;
  return out;
}

}  // namespace

Decompressed decompress_chunk(const std::string& compression, const std::uint8_t* data,
                              std::size_t size, std::size_t expected,
                              std::vector<std::uint8_t> buffer) {
  if (compression == "none") {
    Decompressed out;
    out.bytes = std::move(buffer);
    out.bytes.assign(data, data + std::min(size, expected));
    out.complete = size == expected;
    return out;
  }
  if (compression == "bz2") return bz2(data, size, expected, std::move(buffer));
  if (compression == "lz4") return lz4(data, size, expected, std::move(buffer));
  if (compression == "zstd") return zstd(data, size, expected, std::move(buffer));
  return {};
}

}  // namespace munes::io
