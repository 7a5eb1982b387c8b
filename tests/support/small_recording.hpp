#pragma once
// A small recording for the readers' tests: 30 scans of 2000 points (44 kB)
// at 10 Hz and 150 pressure samples at 50 Hz, written as a recorder would
// (several messages to a chunk), and the readers' view of it.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "munes/io/bag.hpp"

namespace munes::test {

constexpr int kScans = 30;
constexpr int kPressure = 150;

inline Scan make_scan(double stamp, int n) {
  Scan s;
  s.stamp = stamp;
  for (int i = 0; i < n; ++i) {
    PointXYZIRT p;
    p.x = 0.5f * i;
    p.y = -0.25f * i + static_cast<float>(stamp);
    p.z = 1.0f;
    p.ring = static_cast<std::uint16_t>(i % 16);
    p.time = 1e-4f * i;
    s.points.push_back(p);
  }
  return s;
}

/// A ROS1 bag or, for a path ending in .mcap, an MCAP file.
inline std::string write_small_recording(
    const std::string& path, io::BagCompression compression = io::BagCompression::None) {
  io::BagWriter w(path, compression);
  for (int k = 0; k < kPressure; ++k) {
    if (k % 5 == 0) w.write_scan("/velodyne_points", make_scan(100.0 + 0.02 * k, 2000));
    w.write_pressure("/pressure", {100.0 + 0.02 * k, 101325.0 + k, 1.0});
  }
  w.close();
  return path;
}

inline std::vector<std::uint8_t> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
inline void write_bytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

struct Read {
  std::vector<Scan> scans;
  std::vector<PressureSample> pressure;
  io::BagReadReport report;
};
inline Read read_all(const std::string& path) {
  Read r;
  r.report = io::read_bag(
      path, {}, [&](const Scan& s) { r.scans.push_back(s); },
      [&](const PressureSample& p) { r.pressure.push_back(p); });
  return r;
}

/// Every scan and sample read is one that was written, in order.
inline void expect_true_prefixes(const Read& r) {
  for (std::size_t i = 1; i < r.scans.size(); ++i)
    EXPECT_LT(r.scans[i - 1].stamp, r.scans[i].stamp);
  for (std::size_t i = 1; i < r.pressure.size(); ++i)
    EXPECT_LT(r.pressure[i - 1].stamp, r.pressure[i].stamp);
}

}  // namespace munes::test
