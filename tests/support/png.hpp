#pragma once
// A PNG reader for screenshots (8-bit RGB or RGBA, not interlaced, as
// Chromium writes them), enough to tell a drawn page from a blank one.
#include <zlib.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace munes::test {

struct Image {
  int width = 0, height = 0;
  std::vector<std::array<std::uint8_t, 3>> rgb;  ///< row-major
};

inline std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
}

/// Empty image (width 0) when the file is not such a PNG.
inline Image read_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> f((std::istreambuf_iterator<char>(in)), {});
  Image img;
  if (f.size() < 8 || f[1] != 'P' || f[2] != 'N' || f[3] != 'G') return img;
  int channels = 0;
  std::vector<std::uint8_t> idat;
  for (std::size_t at = 8; at + 8 <= f.size();) {
    const std::uint32_t n = be32(&f[at]);
    const std::string type(f.begin() + at + 4, f.begin() + at + 8);
    const std::uint8_t* body = &f[at + 8];
    if (at + 12 + n > f.size()) return {};
    if (type == "IHDR") {
      img.width = static_cast<int>(be32(body));
      img.height = static_cast<int>(be32(body + 4));
      if (body[8] != 8 || body[12] != 0 || (body[9] != 2 && body[9] != 6)) return {};
      channels = body[9] == 2 ? 3 : 4;
    } else if (type == "IDAT") {
      idat.insert(idat.end(), body, body + n);
    }
    at += 12 + n;
  }
  if (channels == 0) return {};
  const std::size_t stride = static_cast<std::size_t>(img.width) * channels;
  std::vector<std::uint8_t> raw((stride + 1) * img.height);
  uLongf size = raw.size();
  if (uncompress(raw.data(), &size, idat.data(), idat.size()) != Z_OK || size != raw.size())
    return {};
  std::vector<std::uint8_t> prev(stride, 0), row(stride);
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t filter = raw[y * (stride + 1)];
    const std::uint8_t* src = &raw[y * (stride + 1) + 1];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(channels) ? row[i - channels] : 0;
      const int b = prev[i];
      const int c = i >= static_cast<std::size_t>(channels) ? prev[i - channels] : 0;
      int pred = 0;
      if (filter == 1) pred = a;
      if (filter == 2) pred = b;
      if (filter == 3) pred = (a + b) / 2;
      if (filter == 4) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      row[i] = static_cast<std::uint8_t>(src[i] + pred);
    }
    for (int x = 0; x < img.width; ++x)
      img.rgb.push_back({row[x * channels], row[x * channels + 1], row[x * channels + 2]});
    prev.swap(row);
  }
  return img;
}

}  // namespace munes::test
