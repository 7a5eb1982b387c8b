// PointCloud2 decoding on crafted messages: a good cloud reads exactly, and
// fields, rows or sizes that do not fit the message's data are refused with
// a reason instead of read past its end (the crashes a damaged bag caused).
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "munes/io/point_cloud2.hpp"

namespace {

using munes::io::decode_point_cloud2;
using munes::io::PointCloud2View;

// Two points of x y z (float32), ring (uint16), t (uint32 nanoseconds); point_step 18.
struct Cloud {
  std::vector<std::uint8_t> bytes;
  PointCloud2View view;
  Cloud() {
    view.stamp = 100.0;
    view.height = 1;
    view.width = 2;
    view.point_step = 18;
    view.row_step = 36;
    view.fields = {
        {"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"ring", 12, 4, 1}, {"t", 14, 6, 1}};
    for (int i = 0; i < 2; ++i) {
      const float xyz[3] = {1.5f + i, -2.0f, 0.25f};
      const std::uint16_t ring = static_cast<std::uint16_t>(7 + i);
      const std::uint32_t t = 50'000'000u * i;
      const std::size_t at = bytes.size();
      bytes.resize(at + 18);
      std::memcpy(&bytes[at], xyz, 12);
      std::memcpy(&bytes[at + 12], &ring, 2);
      std::memcpy(&bytes[at + 14], &t, 4);
    }
    view.data = bytes.data();
    view.size = bytes.size();
  }
};

TEST(PointCloud2, AGoodCloudReadsExactly) {
  Cloud c;
  munes::Scan scan;
  const auto r = decode_point_cloud2(c.view, scan);
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(scan.points.size(), 2u);
  EXPECT_EQ(scan.points[1].x, 2.5f);
  EXPECT_EQ(scan.points[1].ring, 8);
  EXPECT_FLOAT_EQ(scan.points[1].time, 0.05f);  // integer times are nanoseconds
  EXPECT_TRUE(scan.has_ring);
  EXPECT_FALSE(r.missing_time);
}

TEST(PointCloud2, AFieldOffsetThatWrapsRoundIsNotAField) {
  Cloud c;
  c.view.fields[0].offset = std::numeric_limits<std::uint32_t>::max() - 1;  // + 4 wraps to 2
  munes::Scan scan;
  const auto r = decode_point_cloud2(c.view, scan);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("no x, y, z"), std::string::npos) << r.reason;
  c = Cloud();
  c.view.fields[4].offset = std::numeric_limits<std::uint32_t>::max();  // t out of the point
  EXPECT_TRUE(decode_point_cloud2(c.view, scan).missing_time);
}

TEST(PointCloud2, RowsThatRunPastTheDataAreRefused) {
  munes::Scan scan;
  Cloud c;
  c.view.height = 2;
  c.view.width = 1;
  c.view.row_step = 1000;  // the second row starts far past the 36 bytes
  EXPECT_FALSE(decode_point_cloud2(c.view, scan).ok);
  c = Cloud();
  c.view.height = 2;
  c.view.row_step = 10;  // rows overlapping: shorter than a row of points
  EXPECT_FALSE(decode_point_cloud2(c.view, scan).ok);
  c = Cloud();
  c.view.width = c.view.height = std::numeric_limits<std::uint32_t>::max();
  c.view.point_step = c.view.row_step = std::numeric_limits<std::uint32_t>::max();
  const auto r = decode_point_cloud2(c.view, scan);  // the byte count overflows 64 bits
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("shorter than its rows"), std::string::npos) << r.reason;
  EXPECT_TRUE(scan.points.empty());
  c = Cloud();
  c.view.point_step = 0;
  EXPECT_FALSE(decode_point_cloud2(c.view, scan).ok);
  c = Cloud();
  c.view.size = 35;  // one byte short
  EXPECT_FALSE(decode_point_cloud2(c.view, scan).ok);
}

TEST(PointCloud2, AnEmptyCloudIsAScanOfNoPoints) {
  Cloud c;
  c.view.width = 0;
  c.view.size = 0;
  munes::Scan scan;
  EXPECT_TRUE(decode_point_cloud2(c.view, scan).ok);
  EXPECT_TRUE(scan.points.empty());
  // Found by fuzz_ros_messages: 4e9 rows of no points, walked one by one
  // (seconds under the sanitizers), are no points.
  c.view.height = std::numeric_limits<std::uint32_t>::max();
  EXPECT_TRUE(decode_point_cloud2(c.view, scan).ok);
  EXPECT_TRUE(scan.points.empty());
}

}  // namespace

namespace {

// ROS1 wire format, little-endian.
struct Wire {
  std::vector<std::uint8_t> b;
  template <typename T>
  Wire& put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof v);
    return *this;
  }
  Wire& text(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
    return *this;
  }
};

// The serialised form of Cloud(): header, 2 x 1 points, five fields, 36 data bytes.
Wire serialised_cloud() {
  const Cloud c;
  Wire w;
  w.put<std::uint32_t>(3).put<std::uint32_t>(100).put<std::uint32_t>(500000000).text("velodyne");
  w.put<std::uint32_t>(1).put<std::uint32_t>(2).put<std::uint32_t>(5);
  for (const auto& f : c.view.fields)
    w.text(f.name).put<std::uint32_t>(f.offset).put<std::uint8_t>(f.datatype).put<std::uint32_t>(1);
  w.put<std::uint8_t>(0).put<std::uint32_t>(18).put<std::uint32_t>(36).put<std::uint32_t>(36);
  w.b.insert(w.b.end(), c.bytes.begin(), c.bytes.end());
  w.put<std::uint8_t>(1);
  return w;
}

TEST(PointCloud2Wire, ASerialisedCloudParsesAndDecodes) {
  const Wire w = serialised_cloud();
  munes::io::PointCloud2View view;
  std::string why;
  ASSERT_TRUE(munes::io::parse_point_cloud2(w.b.data(), w.b.size(), view, why)) << why;
  EXPECT_DOUBLE_EQ(view.stamp, 100.5);
  EXPECT_EQ(view.frame_id, "velodyne");
  munes::Scan scan;
  ASSERT_TRUE(decode_point_cloud2(view, scan).ok);
  EXPECT_EQ(scan.points.size(), 2u);
  EXPECT_EQ(scan.points[0].x, 1.5f);
}

TEST(PointCloud2Wire, DamagedLengthsAndTruncationAreRefused) {
  const Wire good = serialised_cloud();
  munes::io::PointCloud2View view;
  std::string why;
  for (std::size_t n = 0; n < good.b.size(); ++n)  // every truncation
    EXPECT_FALSE(munes::io::parse_point_cloud2(good.b.data(), n, view, why)) << n;
  // A length field set to 0xffffffff anywhere it stands: the frame id, the
  // field count, a field's name, the data.
  for (std::size_t at : {std::size_t{12}, std::size_t{32}, std::size_t{36}}) {
    Wire bad = good;
    for (int k = 0; k < 4; ++k) bad.b[at + k] = 0xff;
    EXPECT_FALSE(munes::io::parse_point_cloud2(bad.b.data(), bad.b.size(), view, why)) << at;
    EXPECT_NE(why.find("damaged"), std::string::npos);
  }
}

TEST(PointCloud2Wire, FluidPressureParsesAndATruncatedOneIsRefused) {
  Wire w;
  w.put<std::uint32_t>(0).put<std::uint32_t>(7).put<std::uint32_t>(0).text("baro");
  w.put<double>(101325.0).put<double>(6.25);
  munes::PressureSample s;
  std::string why;
  ASSERT_TRUE(munes::io::parse_fluid_pressure(w.b.data(), w.b.size(), s, why));
  EXPECT_EQ(s.stamp, 7.0);
  EXPECT_EQ(s.pressure_pa, 101325.0);
  EXPECT_EQ(s.variance, 6.25);
  EXPECT_FALSE(munes::io::parse_fluid_pressure(w.b.data(), w.b.size() - 1, s, why));
}

}  // namespace

namespace {

// Three points of x y z (float32) and a time field `name` of `datatype`
// (6 UINT32, 7 FLOAT32, 8 FLOAT64) holding `times`, stamped `stamp`.
struct TimedCloud {
  std::vector<std::uint8_t> bytes;
  PointCloud2View view;
  TimedCloud(double stamp, const char* name, std::uint8_t datatype,
             const std::vector<double>& times) {
    const std::uint32_t size = datatype == 8 ? 8 : 4;
    view.stamp = stamp;
    view.height = 1;
    view.width = static_cast<std::uint32_t>(times.size());
    view.point_step = 12 + size;
    view.row_step = view.point_step * view.width;
    view.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {name, 12, datatype, 1}};
    bytes.resize(view.row_step);
    for (std::size_t i = 0; i < times.size(); ++i) {
      std::uint8_t* p = &bytes[i * view.point_step];
      const float xyz[3] = {1.0f * i, 2.0f, 3.0f};
      std::memcpy(p, xyz, 12);
      if (datatype == 8) std::memcpy(p + 12, &times[i], 8);
      if (datatype == 7) {
        const auto f = static_cast<float>(times[i]);
        std::memcpy(p + 12, &f, 4);
      }
      if (datatype == 6) {
        const auto u = static_cast<std::uint32_t>(times[i]);
        std::memcpy(p + 12, &u, 4);
      }
    }
    view.data = bytes.data();
    view.size = bytes.size();
  }
  munes::Scan decode() const {
    munes::Scan scan;
    EXPECT_TRUE(decode_point_cloud2(view, scan).ok);
    return scan;
  }
};

void expect_sweep_from(const munes::Scan& scan, double first_s) {
  EXPECT_NEAR(scan.stamp, first_s, 1e-6);
  ASSERT_TRUE(scan.has_time);
  ASSERT_EQ(scan.points.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(scan.points[i].time, 0.05 * i, 1e-6);
}

}  // namespace

TEST(PointCloud2Times, EveryDriversConventionGivesTheSameSweep) {
  // Ours: stamped at the first point, times counting up.
  expect_sweep_from(TimedCloud(100.0, "time", 7, {0, 0.05, 0.1}).decode(), 100.0);
  // Velodyne driver: stamped at the last packet, times negative.
  expect_sweep_from(TimedCloud(100.1, "time", 7, {-0.1, -0.05, 0}).decode(), 100.0);
  // Ouster: `t`, uint32 nanoseconds from the stamp.
  expect_sweep_from(TimedCloud(100.0, "t", 6, {0, 5e7, 1e8}).decode(), 100.0);
  // Hesai: `timestamp`, float64 absolute seconds, whatever the header says.
  const double t0 = 1700000000.25;
  expect_sweep_from(TimedCloud(t0 + 0.1, "timestamp", 8, {t0, t0 + 0.05, t0 + 0.1}).decode(), t0);
  expect_sweep_from(TimedCloud(0.0, "timestamp", 8, {t0, t0 + 0.05, t0 + 0.1}).decode(), t0);
}

TEST(PointCloud2Times, ASpanLongerThanASweepIsNotUsedAndSaysWhy) {
  // Microseconds in a float field: 0.1 s read as 100000 s.
  const TimedCloud c(100.0, "time", 7, {0, 50000, 100000});
  munes::Scan scan;
  const auto decoded = decode_point_cloud2(c.view, scan);
  ASSERT_TRUE(decoded.ok);
  EXPECT_FALSE(scan.has_time);
  EXPECT_NE(decoded.time_unusable.find("longer than a sweep"), std::string::npos);
  EXPECT_DOUBLE_EQ(scan.stamp, 100.0);
  for (const auto& p : scan.points) EXPECT_EQ(p.time, 0.0f);
}
