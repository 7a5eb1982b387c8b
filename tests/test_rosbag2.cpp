// rosbag2 bag folders of SQLite files, written by a writer independent of
// munes (tests/support/bag_to_rosbag2.py: Python's sqlite3, CDR packed by
// hand): split in three, with the tables of three eras of rosbag2, every
// metadata version, compressed by file or by message, left with a
// write-ahead log; read exactly as the ROS1 bag they came from, and never
// changed by reading.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "munes/core/error.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/rosbag2_folder.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"
#include "support/small_recording.hpp"

namespace fs = std::filesystem;
using namespace munes;
using test::run_cli;
using test::run_shell;

namespace {

const fs::path& dir() { return test::scratch_dir("rosbag2"); }

// The ROS1 bag `bag` as a rosbag2 folder `name` (options of the writer).
std::string to_rosbag2(const std::string& bag, const std::string& name,
                       const std::string& options = "") {
  const std::string out = (dir() / name).string();
  fs::remove_all(out);
  const auto r =
      run_shell("/usr/bin/python3 " + std::string(MUNES_SOURCE_DIR) +
                "/tests/support/bag_to_rosbag2.py " + bag + " " + out + " " + options + " 2>&1");
  EXPECT_EQ(r.code, 0) << r.out;
  return out;
}

const std::string& small_bag() {
  static const std::string path = test::write_small_recording((dir() / "small.bag").string());
  return path;
}

void expect_same(const test::Read& a, const test::Read& b) {
  ASSERT_EQ(a.scans.size(), b.scans.size());
  ASSERT_EQ(a.pressure.size(), b.pressure.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    EXPECT_EQ(a.scans[i].stamp, b.scans[i].stamp);
    ASSERT_EQ(a.scans[i].points.size(), b.scans[i].points.size());
    EXPECT_EQ(a.scans[i].points.back().y, b.scans[i].points.back().y);
  }
  for (std::size_t i = 0; i < a.pressure.size(); ++i)
    EXPECT_EQ(a.pressure[i].pressure_pa, b.pressure[i].pressure_pa);
}

}  // namespace

TEST(Rosbag2, ASplitSqliteFolderMapsExactlyAsItsRos1Bag) {
  const std::string run = (dir() / "run").string();
  ASSERT_EQ(munes::test::simulate_short_ride(run), 0);
  const std::string bag = run + "/run.bag";
  const std::string folder = to_rosbag2(bag, "run_rosbag2", "--splits 3");
  ASSERT_TRUE(fs::exists(folder + "/run_rosbag2_2.db3"));
  ASSERT_EQ(run_cli("odometry -q --bag " + bag + " --out " + run + "/ros1.tum").code, 0);
  ASSERT_EQ(run_cli("odometry -q --bag " + folder + " --out " + run + "/ros2.tum").code, 0);
  EXPECT_EQ(test::bytes_of(run + "/ros1.tum"), test::bytes_of(run + "/ros2.tum"));
  const auto baro = run_cli("baro --json --bag " + bag);
  ASSERT_FALSE(nlohmann::json::parse(baro.out)["transitions"].empty()) << "a ride to compare";
  EXPECT_EQ(run_cli("baro --json --bag " + folder).out, baro.out);
  EXPECT_EQ(run_cli("baro --json --bag " + folder + "/metadata.yaml").out, baro.out);
}

TEST(Rosbag2, EveryMetadataVersionAndCompressionReadsTheSame) {
  const test::Read ros1 = test::read_all(small_bag());
  for (const char* options :
       {"--metadata 1", "--metadata 5", "--metadata 9", "--metadata none", "--compression file",
        "--compression message --metadata 9", "--splits 1"}) {
    SCOPED_TRACE(options);
    const std::string folder = to_rosbag2(small_bag(), "variant", options);
    const test::Read r = test::read_all(folder);
    EXPECT_TRUE(r.report.warnings.empty()) << r.report.warnings.front();
    expect_same(r, ros1);
    const io::BagInfo info = io::read_bag_info(folder);
    EXPECT_EQ(info.storage.format, "sqlite3");
    ASSERT_EQ(info.topics.size(), 2u);
    EXPECT_EQ(info.topics[0].count, std::uint64_t(test::kPressure));
    EXPECT_EQ(info.topics[1].type, "sensor_msgs/msg/PointCloud2");
  }
}

TEST(Rosbag2, AWriteAheadLogIsReadAndNothingIsChanged) {
  const std::string folder = to_rosbag2(small_bag(), "wal", "--wal");
  const std::string last = folder + "/wal_2.db3";
  ASSERT_GT(fs::file_size(last + "-wal"), 0u);
  const auto db = test::bytes_of(last), wal = test::bytes_of(last + "-wal");
  expect_same(test::read_all(folder), test::read_all(small_bag()));
  EXPECT_EQ(test::bytes_of(last), db);
  EXPECT_EQ(test::bytes_of(last + "-wal"), wal);
  EXPECT_FALSE(fs::exists(last + "-shm"));
}

TEST(Rosbag2, AMissingFileCostsItsMessagesAndIsSaid) {
  const std::string folder = to_rosbag2(small_bag(), "missing", "--splits 3");
  fs::remove(folder + "/missing_1.db3");
  const test::Read r = test::read_all(folder);
  test::expect_true_prefixes(r);
  EXPECT_GT(r.scans.size(), 0u);
  EXPECT_LT(r.scans.size(), std::size_t(test::kScans));
  ASSERT_FALSE(r.report.warnings.empty());
  EXPECT_NE(r.report.warnings.back().find("1 files named in metadata.yaml are missing"),
            std::string::npos)
      << r.report.warnings.back();
  for (int k : {0, 2}) fs::remove(folder + "/missing_" + std::to_string(k) + ".db3");
  EXPECT_THROW(io::read_bag_info(folder), InputError);
}

TEST(Rosbag2, ACutOrDamagedSqliteFileNeverCrashes) {
  const std::string folder = to_rosbag2(small_bag(), "cut", "--splits 1");
  const std::string db = folder + "/cut_0.db3";
  const auto bytes = test::bytes_of(db);
  for (double fraction : {0.02, 0.3, 0.6, 0.9}) {
    auto cut = bytes;
    cut.resize(static_cast<std::size_t>(fraction * bytes.size()));
    test::write_bytes(db, cut);
    try {
      const test::Read r = test::read_all(folder);
      EXPECT_LE(r.scans.size(), std::size_t(test::kScans));
      test::expect_true_prefixes(r);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("cut_0.db3"), std::string::npos) << e.what();
    }
  }
  auto flipped = bytes;
  for (std::size_t at = 100; at < flipped.size(); at += 4093) flipped[at] ^= 0x5a;
  test::write_bytes(db, flipped);
  try {
    test::read_all(folder);
  } catch (const InputError&) {
  }
}

TEST(Rosbag2, AFolderWithoutRecordingsOrWithBadMetadataIsOneLine) {
  const fs::path empty = dir() / "empty";
  fs::create_directories(empty);
  const auto r = run_cli("bag info " + empty.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("holds no storage file munes reads"), std::string::npos) << r.out;
  std::ofstream(empty / "metadata.yaml") << "rosbag2_bagfile_information: [1, 2\n";
  const auto bad = run_cli("bag info " + empty.string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("metadata.yaml' is not YAML"), std::string::npos) << bad.out;
  EXPECT_EQ(std::count(bad.out.begin(), bad.out.end(), '\n'), 1) << bad.out;
}
