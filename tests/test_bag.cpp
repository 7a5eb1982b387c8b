#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "munes/core/error.hpp"
#include "munes/io/bag.hpp"

namespace fs = std::filesystem;
using namespace munes;

namespace {

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("munes_test_bag_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Scan make_scan(double stamp, int n) {
  Scan s;
  s.stamp = stamp;
  for (int i = 0; i < n; ++i) {
    PointXYZIRT p;
    p.x = 0.5f * i;
    p.y = -0.25f * i;
    p.z = 0.125f + i;
    p.intensity = static_cast<float>(i % 100);
    p.ring = static_cast<std::uint16_t>(i % 16);
    p.time = 1e-4f * i;
    s.points.push_back(p);
  }
  return s;
}

}  // namespace

TEST(Bag, WriteThenReadKeepsEveryField) {
  const fs::path dir = temp_dir("roundtrip");
  const std::string path = (dir / "run.bag").string();
  {
    io::BagWriter w(path);
    for (int k = 0; k < 3; ++k)
      w.write_scan("/velodyne_points", make_scan(100.0 + 0.1 * k, 50 + k));
    for (int k = 0; k < 10; ++k)
      w.write_pressure("/pressure", {100.0 + 0.02 * k, 101325.0 + k, 6.25});
    w.close();
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".part"));

  std::vector<Scan> scans;
  std::vector<PressureSample> pressure;
  auto report = io::read_bag(
      path, {}, [&](const Scan& s) { scans.push_back(s); },
      [&](const PressureSample& p) { pressure.push_back(p); });
  ASSERT_EQ(scans.size(), 3u);
  ASSERT_EQ(pressure.size(), 10u);
  EXPECT_TRUE(report.warnings.empty());
  for (int k = 0; k < 3; ++k) {
    const Scan ref = make_scan(100.0 + 0.1 * k, 50 + k);
    EXPECT_NEAR(scans[k].stamp, ref.stamp, 1e-9);
    EXPECT_EQ(scans[k].frame_id, "velodyne");
    ASSERT_EQ(scans[k].points.size(), ref.points.size());
    EXPECT_TRUE(scans[k].has_ring);
    EXPECT_TRUE(scans[k].has_time);
    for (size_t i = 0; i < ref.points.size(); ++i) {
      EXPECT_EQ(scans[k].points[i].x, ref.points[i].x);
      EXPECT_EQ(scans[k].points[i].y, ref.points[i].y);
      EXPECT_EQ(scans[k].points[i].z, ref.points[i].z);
      EXPECT_EQ(scans[k].points[i].intensity, ref.points[i].intensity);
      EXPECT_EQ(scans[k].points[i].ring, ref.points[i].ring);
      EXPECT_EQ(scans[k].points[i].time, ref.points[i].time);
    }
  }
  EXPECT_NEAR(pressure[3].stamp, 100.06, 1e-9);
  EXPECT_DOUBLE_EQ(pressure[3].pressure_pa, 101328.0);
  EXPECT_DOUBLE_EQ(pressure[3].variance, 6.25);

  const io::BagInfo info = io::read_bag_info(path);
  EXPECT_EQ(info.messages, 13u);
  ASSERT_EQ(info.topics.size(), 2u);
  EXPECT_EQ(info.topics[0].topic, "/pressure");
  EXPECT_EQ(info.topics[0].type, "sensor_msgs/FluidPressure");
  EXPECT_EQ(info.topics[0].count, 10u);
  EXPECT_NEAR(info.topics[0].rate_hz(), 50.0, 1e-6);
  EXPECT_EQ(info.topics[1].type, "sensor_msgs/PointCloud2");
  EXPECT_NEAR(info.duration(), 0.2, 1e-9);
}

TEST(Bag, WriterDestroyedWithoutCloseLeavesNoFile) {
  const fs::path dir = temp_dir("abandon");
  const std::string path = (dir / "run.bag").string();
  {
    io::BagWriter w(path);
    w.write_scan("/velodyne_points", make_scan(1.0, 10));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".part"));
}

TEST(Bag, MissingFileIsInputError) {
  EXPECT_THROW(io::read_bag_info("/nonexistent/dir/x.bag"), InputError);
}

TEST(Bag, ATruncatedFileReadsItsBeginningAndSaysSo) {
  const fs::path dir = temp_dir("truncated");
  const std::string path = (dir / "run.bag").string();
  {
    io::BagWriter w(path);
    for (int k = 0; k < 20; ++k) w.write_scan("/velodyne_points", make_scan(1.0 + k, 1000));
    w.close();
  }
  const auto size = fs::file_size(path);
  fs::resize_file(path, size / 3);
  const io::BagInfo info = io::read_bag_info(path);
  EXPECT_NE(info.damage.find("the file ends inside a record"), std::string::npos) << info.damage;
  std::vector<double> stamps;
  const io::BagReadReport report = io::read_bag(
      path, {}, [&](const Scan& s) { stamps.push_back(s.stamp); }, nullptr);
  // A third of the file: six of the 20 scans whole, the seventh cut.
  ASSERT_EQ(stamps.size(), 6u);
  for (std::size_t k = 0; k < stamps.size(); ++k) EXPECT_DOUBLE_EQ(stamps[k], 1.0 + k);
  ASSERT_FALSE(report.warnings.empty());
  // Not a bag at all.
  std::ofstream(dir / "text.bag") << "hello\n";
  EXPECT_THROW(io::read_bag_info((dir / "text.bag").string()), InputError);
}

TEST(Bag, UnwritableFolderIsInputError) {
  EXPECT_THROW(io::BagWriter("/proc/munes_cannot_write/run.bag"), InputError);
}
