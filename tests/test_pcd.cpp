#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "munes/core/error.hpp"
#include "munes/io/lzf.hpp"
#include "munes/io/pcd.hpp"

using namespace munes;
using namespace munes::io;
namespace fs = std::filesystem;

namespace {

const std::string kRoomScan = MUNES_REAL_DATA_DIR "/lidar/vlp16-room.pcd";

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("munes_test_pcd_" + name)).string();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A cloud with every kind of field, including the map writer's `floor`.
PcdCloud mixed_cloud() {
  Scan scan;
  for (int i = 0; i < 50; ++i) {
    PointXYZIRT p;
    p.x = 0.1f * i - 2.3f;
    p.y = std::sin(0.7f * i) * 1e4f;
    p.z = 1.0f / (i + 1);
    p.intensity = static_cast<float>(i % 7) * 13.25f;
    p.ring = static_cast<std::uint16_t>(i % 16);
    p.time = 1e-4f * i + 1e-9f;
    scan.points.push_back(p);
  }
  PcdCloud cloud = pcd_from_scan(scan);
  const auto floor = cloud.add_field("floor", 'I', 4);
  const auto big = cloud.add_field("stamp_ns", 'U', 8);
  const auto pair = cloud.add_field("pair", 'F', 8, 2);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud.set(i, floor, static_cast<double>(i % 5) - 2);
    cloud.set(i, big, 1.0e15 + i);
    cloud.set(i, pair, M_PI * i, 0);
    cloud.set(i, pair, -1.0 / 3.0, 1);
  }
  return cloud;
}

}  // namespace

TEST(Pcd, ReadsTheRealVlp16RoomScan) {
  PcdScanStats stats;
  const Scan scan = read_pcd_scan(kRoomScan, {}, &stats);
  EXPECT_EQ(stats.points_in_file, 14831u);
  EXPECT_EQ(stats.nan_points, 0u);
  ASSERT_EQ(scan.points.size(), 14831u);
  EXPECT_TRUE(scan.has_ring);  // from `channel`
  EXPECT_TRUE(scan.has_time);  // from `time_stamp`, uint32 nanoseconds
  EXPECT_EQ(scan.stamp, 0.0);  // relative stamps stay as they are

  std::set<int> rings;
  std::vector<double> ranges;
  double worst_elevation_error_deg = 0;
  float max_time = 0;
  for (const PointXYZIRT& p : scan.points) {
    rings.insert(p.ring);
    const double range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    ranges.push_back(range);
    // VLP-16 beams sit 2 deg apart from -15 deg; ring r is at -15 + 2 r.
    const double elevation = std::atan2(p.z, std::hypot(p.x, p.y)) * 180 / M_PI;
    worst_elevation_error_deg =
        std::max(worst_elevation_error_deg, std::abs(elevation - (-15.0 + 2 * p.ring)));
    max_time = std::max(max_time, p.time);
    EXPECT_GE(p.time, 0.0f);
  }
  std::set<int> one_to_fifteen;
  for (int r = 1; r <= 15; ++r) one_to_fifteen.insert(r);
  EXPECT_EQ(rings, one_to_fifteen);
  EXPECT_LT(worst_elevation_error_deg, 0.05);
  std::nth_element(ranges.begin(), ranges.begin() + ranges.size() / 2, ranges.end());
  EXPECT_NEAR(ranges[ranges.size() / 2], 1.714, 0.005);
  EXPECT_NEAR(*std::max_element(ranges.begin(), ranges.end()), 14.624, 0.005);
  // Nanoseconds scaled to seconds. This driver stamps each point relative to
  // its UDP packet, not the sweep: a VLP-16 packet spans 24 firings of
  // 55.296 us = 1.327 ms, so no time reaches that.
  EXPECT_LT(max_time, 1.328e-3f);
  EXPECT_GT(max_time, 1.2e-3f);

  // The generic layer sees every field as the file has it.
  const PcdCloud cloud = read_pcd(kRoomScan);
  EXPECT_EQ(cloud.point_step(), 32u);
  ASSERT_TRUE(cloud.find("distance"));
  ASSERT_TRUE(cloud.find("elevation"));
  EXPECT_NEAR(cloud.get(0, *cloud.find("distance")), 0.966, 1e-6);
  EXPECT_NEAR(cloud.get(0, *cloud.find("elevation")), M_PI / 180, 1e-6);  // radians, ring 8
}

TEST(Pcd, AsciiAndBinaryRoundTripsAreExact) {
  const PcdCloud original = mixed_cloud();
  for (auto encoding : {PcdEncoding::kAscii, PcdEncoding::kBinary}) {
    const std::string path = temp_path("roundtrip.pcd");
    write_pcd(path, original, encoding);
    EXPECT_FALSE(fs::exists(path + ".part"));
    const PcdCloud back = read_pcd(path);
    ASSERT_EQ(back.fields().size(), original.fields().size());
    for (std::size_t k = 0; k < back.fields().size(); ++k) {
      EXPECT_EQ(back.fields()[k].name, original.fields()[k].name);
      EXPECT_EQ(back.fields()[k].type, original.fields()[k].type);
      EXPECT_EQ(back.fields()[k].count, original.fields()[k].count);
    }
    EXPECT_EQ(back.data(), original.data()) << "encoding " << static_cast<int>(encoding);
    EXPECT_EQ(back.get(1, *back.find("floor")), -1.0);
    EXPECT_EQ(back.get(7, *back.find("stamp_ns")), 1.0e15 + 7);
    fs::remove(path);
  }
}

TEST(Pcd, ScanRoundTripKeepsRingAndTimeFlags) {
  Scan scan;
  scan.has_time = false;
  scan.points.push_back({1.5f, -2.25f, 0.125f, 42.0f, 7, 0.0f});
  const std::string path = temp_path("scan.pcd");
  write_pcd(path, pcd_from_scan(scan), PcdEncoding::kAscii);
  const Scan back = read_pcd_scan(path);
  fs::remove(path);
  ASSERT_EQ(back.points.size(), 1u);
  EXPECT_TRUE(back.has_ring);
  EXPECT_FALSE(back.has_time);
  EXPECT_EQ(back.points[0].x, 1.5f);
  EXPECT_EQ(back.points[0].y, -2.25f);
  EXPECT_EQ(back.points[0].intensity, 42.0f);
  EXPECT_EQ(back.points[0].ring, 7);
}

TEST(Pcd, NanPointsAreCountedAndDroppedOrKept) {
  const std::string path = temp_path("nan.pcd");
  write_text(path,
             "VERSION .7\nFIELDS x y z timestamp\nSIZE 4 4 4 8\nTYPE F F F F\nCOUNT 1 1 1 1\n"
             "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n"
             "1 2 3 1700000000.25\nnan nan nan 1700000000.5\n4 5 6 1700000000.125\n");
  PcdScanStats stats;
  const Scan dropped = read_pcd_scan(path, {}, &stats);
  EXPECT_EQ(stats.nan_points, 1u);
  ASSERT_EQ(dropped.points.size(), 2u);
  EXPECT_FALSE(dropped.has_ring);
  // Absolute stamps become offsets from the smallest one, which is the scan stamp.
  EXPECT_DOUBLE_EQ(dropped.stamp, 1700000000.125);
  EXPECT_FLOAT_EQ(dropped.points[0].time, 0.125f);
  EXPECT_FLOAT_EQ(dropped.points[1].time, 0.0f);
  const Scan kept = read_pcd_scan(path, {.keep_nan = true}, &stats);
  EXPECT_EQ(stats.nan_points, 1u);
  EXPECT_EQ(kept.points.size(), 3u);
  EXPECT_TRUE(std::isnan(kept.points[1].x));
  fs::remove(path);
}

TEST(Pcd, ReadsVersion06HeaderWithoutCountAndViewpoint) {
  const std::string path = temp_path("v06.pcd");
  write_text(path,
             "# .PCD v.6\nVERSION .6\nFIELDS x y z ring\nSIZE 4 4 4 2\nTYPE F F F U\n"
             "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 4\n5 6 7 8.0\n");
  const Scan scan = read_pcd_scan(path);
  fs::remove(path);
  ASSERT_EQ(scan.points.size(), 2u);
  EXPECT_EQ(scan.points[1].ring, 8);
  EXPECT_EQ(scan.points[1].z, 7.0f);
}

TEST(Pcd, DecompressesBinaryCompressedData) {
  // Two points of fields x (F4) and ring (U2), stored column by column.
  const float xs[2] = {1.5f, -3.0f};
  const std::uint16_t rings[2] = {5, 5};
  std::vector<std::uint8_t> raw(12);
  std::memcpy(raw.data(), xs, 8);
  std::memcpy(raw.data() + 8, rings, 4);
  // LZF: a literal run of 10 bytes then one of 2 (a back reference copies at least 3).
  std::vector<std::uint8_t> lzf = {9};
  lzf.insert(lzf.end(), raw.begin(), raw.begin() + 10);
  lzf.push_back(1);
  lzf.push_back(raw[10]);
  lzf.push_back(raw[11]);
  ASSERT_EQ(lzf_decompress(lzf.data(), lzf.size(), 12), raw);

  std::string file =
      "VERSION 0.7\nFIELDS x ring\nSIZE 4 2\nTYPE F U\nCOUNT 1 1\nWIDTH 2\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), 12};
  file.append(reinterpret_cast<const char*>(sizes), 8);
  file.append(lzf.begin(), lzf.end());
  const std::string path = temp_path("compressed.pcd");
  write_text(path, file);
  const PcdCloud cloud = read_pcd(path);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.get(0, 0), 1.5);
  EXPECT_EQ(cloud.get(1, 0), -3.0);
  EXPECT_EQ(cloud.get(1, 1), 5.0);

  write_text(path, file.substr(0, file.size() - 3));
  EXPECT_THROW(read_pcd(path), InputError);
  fs::remove(path);
}

TEST(Lzf, OverlappingBackReferenceRepeatsARun) {
  // "ab" then a reference 2 back of length 6 -> "abababab".
  const std::vector<std::uint8_t> lzf = {1, 'a', 'b', 4 << 5, 1};
  const auto out = lzf_decompress(lzf.data(), lzf.size(), 8);
  EXPECT_EQ(std::string(out.begin(), out.end()), "abababab");
  // A reference before the start and a wrong total size are errors, not crashes.
  const std::vector<std::uint8_t> bad = {0, 'a', 1 << 5, 5};
  EXPECT_THROW(lzf_decompress(bad.data(), bad.size(), 4), InputError);
  EXPECT_THROW(lzf_decompress(lzf.data(), lzf.size(), 9), InputError);
}

TEST(Pcd, BadFilesGiveOneLineInputErrors) {
  auto message = [](const std::string& path) -> std::string {
    try {
      read_pcd(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message(temp_path("missing.pcd")).find("does not exist"), std::string::npos);

  const std::string path = temp_path("bad.pcd");
  const std::string real = read_text(kRoomScan);
  write_text(path, real.substr(0, real.size() - 100));  // truncated binary data
  EXPECT_NE(message(path).find("truncated"), std::string::npos);

  write_text(path, "hello world\n\x01\x02 garbage");
  EXPECT_NE(message(path).find("unknown keyword 'hello'"), std::string::npos);

  write_text(path, std::string(3000, '\x7f'));
  EXPECT_NE(message(path), "no error");

  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n";
  write_text(path, header + "POINTS 2\nDATA ascii\n1 2 3\n");
  EXPECT_NE(message(path).find("truncated"), std::string::npos);
  write_text(path, header + "POINTS 2\nDATA ascii\n1 2 3\n4 5\n");
  EXPECT_NE(message(path).find("data line 2"), std::string::npos);
  write_text(path, header + "POINTS 2\nDATA ascii\n1 2 3\n4 5 oops\n");
  EXPECT_NE(message(path).find("'oops'"), std::string::npos);
  write_text(path, header + "POINTS 3\nDATA binary\n");
  EXPECT_NE(message(path).find("WIDTH * HEIGHT"), std::string::npos);
  write_text(path, header + "POINTS 2\nDATA lzma\n");
  EXPECT_NE(message(path).find("lzma"), std::string::npos);
  write_text(path, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n0 0 0");
  EXPECT_NE(message(path).find("size 3"), std::string::npos);
  write_text(path, "VERSION 0.7\nFIELDS a\nSIZE 4\nWIDTH 99999999999\nDATA binary\n");
  EXPECT_NE(message(path).find("truncated"), std::string::npos);

  write_text(path, "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nWIDTH 1\nDATA ascii\n1 2\n");
  EXPECT_THROW(read_pcd_scan(path), InputError);  // no z
  for (const std::string& m : {message(path + ".none"), message(path)})
    EXPECT_EQ(m.find('\n'), std::string::npos);
  fs::remove(path);
}
