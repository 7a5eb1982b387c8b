// MCAP and CDR: what munes writes reads back exactly, in every compression;
// a cut file reads up to the cut, a damaged chunk costs that chunk, a CDR
// message shorter than its lengths costs that message.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "../src/io/crc32.hpp"
#include "munes/core/error.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/cdr.hpp"
#include "munes/io/mcap_file.hpp"
#include "munes/io/mcap_writer.hpp"
#include "munes/io/point_cloud2.hpp"
#include "support/scratch_dir.hpp"
#include "support/small_recording.hpp"

namespace fs = std::filesystem;
using namespace munes;
using test::kPressure;
using test::kScans;
using test::read_all;

namespace {

std::string write_mcap(const std::string& name,
                       io::BagCompression compression = io::BagCompression::Zstd) {
  return test::write_small_recording((test::scratch_dir("mcap") / name).string(), compression);
}

// 60 std_msgs/Int32 messages 0..59, in chunks of about 512 bytes.
std::string write_counts(const std::string& name) {
  const std::string path = (test::scratch_dir("mcap") / name).string();
  io::McapWriter w(path, {io::McapCompression::kZstd, 512, "ros2", "test"});
  const auto schema = w.add_schema("std_msgs/msg/Int32", "ros2msg", "int32 data\n");
  const auto channel = w.add_channel("/n", schema, "cdr");
  for (int k = 0; k < 60; ++k) {
    io::CdrWriter m;
    m.put(std::int32_t{k});
    w.write(channel, 1000 + k, 1000 + k, m.data());
  }
  w.close();
  return path;
}

// The values read, in order; InputError reads as nothing.
std::vector<int> read_counts(const std::vector<std::uint8_t>& bytes,
                             io::BagDamage* damage = nullptr) {
  std::vector<int> got;
  try {
    io::McapFile f(io::memory_source(bytes));
    f.read([](const io::BagConnection&) { return true; },
           [&](const io::BagMessage& m) {
             io::CdrReader r(m.data, m.size);
             std::int32_t v = -1;
             EXPECT_TRUE(r.get(v));
             // A flipped byte inside a value is in a chunk the CRC condemns.
             EXPECT_EQ(m.time_s, (1000 + v) * 1e-9);
             got.push_back(v);
           });
    if (damage) *damage = f.damage();
  } catch (const InputError&) {
  }
  return got;
}

// The top-level records: offset and opcode.
std::vector<std::pair<std::size_t, std::uint8_t>> records(const std::vector<std::uint8_t>& b) {
  std::vector<std::pair<std::size_t, std::uint8_t>> out;
  for (std::size_t at = 8; at + 9 <= b.size() - 8;) {
    std::uint64_t len = 0;
    std::memcpy(&len, &b[at + 1], 8);
    out.push_back({at, b[at]});
    at += 9 + len;
  }
  return out;
}

}  // namespace

TEST(Crc32, TheFoldedCrcIsZlibsOnEveryLengthAndOffset) {
  std::vector<std::uint8_t> b(70000);
  std::uint32_t x = 1;
  for (auto& v : b) v = static_cast<std::uint8_t>((x = x * 1103515245u + 12345u) >> 16);
  for (std::size_t n : {0, 1, 15, 16, 63, 64, 65, 79, 80, 127, 128, 129, 1000, 4096, 65537})
    for (std::size_t off : {0, 1, 3, 7})
      for (std::uint32_t seed : {0u, 0x12345678u})
        EXPECT_EQ(io::crc32(seed, b.data() + off, n),
                  static_cast<std::uint32_t>(::crc32(seed, b.data() + off, static_cast<uInt>(n))))
            << n << " " << off;
}

TEST(Cdr, AlignmentCountsFromAfterTheHeaderInBothByteOrders) {
  // uint8 1, then uint32 2 (3 bytes of padding), then float64 0.5 (at 8).
  const std::vector<std::uint8_t> le = {0, 1, 0, 0, 1, 0, 0, 0, 2,    0,
                                        0, 0, 0, 0, 0, 0, 0, 0, 0xe0, 0x3f};
  const std::vector<std::uint8_t> be = {0, 0, 0,    0,    1, 0, 0, 0, 0, 0,
                                        0, 2, 0x3f, 0xe0, 0, 0, 0, 0, 0, 0};
  for (const auto* bytes : {&le, &be}) {
    io::CdrReader r(bytes->data(), bytes->size());
    std::uint8_t a = 0;
    std::uint32_t b = 0;
    double c = 0;
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r.get(a) && r.get(b) && r.get(c));
    EXPECT_EQ(a, 1);
    EXPECT_EQ(b, 2u);
    EXPECT_EQ(c, 0.5);
    EXPECT_EQ(r.left(), 0u);
    EXPECT_FALSE(r.get(a)) << "past the end";
  }
}

TEST(Cdr, PlainCdr2AlignsEightByteFieldsToFour) {
  // uint32 7 then float64 0.5 right after it (XCDR2's largest alignment is 4).
  const std::vector<std::uint8_t> b = {0, 7, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xe0, 0x3f};
  io::CdrReader r(b.data(), b.size());
  std::uint32_t n = 0;
  double x = 0;
  ASSERT_TRUE(r.ok() && r.get(n) && r.get(x));
  EXPECT_EQ(x, 0.5);
}

TEST(Cdr, StringsLengthsAndUnknownHeadersAreChecked) {
  io::CdrWriter w;
  w.text("velodyne").put(std::uint32_t{9});
  const auto bytes = w.data();
  io::CdrReader r(bytes.data(), bytes.size());
  std::string s;
  std::uint32_t v = 0;
  ASSERT_TRUE(r.text(s) && r.get(v));
  EXPECT_EQ(s, "velodyne");
  EXPECT_EQ(v, 9u);
  for (std::size_t n = 0; n + 1 < bytes.size(); ++n) {  // every cut fails
    io::CdrReader cut(bytes.data(), n);
    EXPECT_FALSE(cut.text(s) && cut.get(v)) << n;
  }
  const std::vector<std::uint8_t> parameter_list = {0, 3, 0, 0, 1, 0, 0, 0};
  EXPECT_FALSE(io::CdrReader(parameter_list.data(), parameter_list.size()).ok());
}

TEST(McapFile, EveryCompressionReadsBackWhatWasWritten) {
  const test::Read ros1 =
      read_all(test::write_small_recording((test::scratch_dir("mcap") / "ros1.bag").string()));
  for (auto c : {io::BagCompression::None, io::BagCompression::Lz4, io::BagCompression::Zstd}) {
    const std::string path = write_mcap("run.mcap", c);
    const test::Read r = read_all(path);
    EXPECT_TRUE(r.report.warnings.empty()) << r.report.warnings.front();
    ASSERT_EQ(r.scans.size(), std::size_t(kScans));
    ASSERT_EQ(r.pressure.size(), std::size_t(kPressure));
    for (std::size_t i = 0; i < r.scans.size(); ++i) {
      EXPECT_EQ(r.scans[i].stamp, ros1.scans[i].stamp);
      ASSERT_EQ(r.scans[i].points.size(), ros1.scans[i].points.size());
      EXPECT_EQ(r.scans[i].points.back().y, ros1.scans[i].points.back().y);
      EXPECT_EQ(r.scans[i].points.back().time, ros1.scans[i].points.back().time);
      EXPECT_EQ(r.scans[i].frame_id, "velodyne");
    }
    for (std::size_t i = 0; i < r.pressure.size(); ++i)
      EXPECT_EQ(r.pressure[i].pressure_pa, ros1.pressure[i].pressure_pa);
    const io::BagInfo info = io::read_bag_info(path);
    EXPECT_EQ(info.messages, std::uint64_t(kScans + kPressure));
    EXPECT_EQ(info.storage.format, "mcap");
    EXPECT_EQ(info.storage.profile, "ros2");
    EXPECT_EQ(info.storage.compression, c == io::BagCompression::None  ? "none"
                                        : c == io::BagCompression::Lz4 ? "lz4"
                                                                       : "zstd");
    ASSERT_EQ(info.topics.size(), 2u);
    EXPECT_EQ(info.topics[1].type, "sensor_msgs/msg/PointCloud2");
    EXPECT_TRUE(info.damage.empty());
  }
}

TEST(McapFile, ACutFileReadsUpToTheCutAndSaysSo) {
  const auto bytes = test::bytes_of(write_mcap("whole.mcap"));
  const std::string path = (test::scratch_dir("mcap") / "cut.mcap").string();
  std::size_t previous = 0;
  for (double fraction : {0.1, 0.4, 0.7, 0.95, 0.999}) {
    auto cut = bytes;
    cut.resize(static_cast<std::size_t>(fraction * bytes.size()));
    test::write_bytes(path, cut);
    const test::Read r = read_all(path);
    test::expect_true_prefixes(r);
    EXPECT_GE(r.scans.size(), previous) << fraction;
    EXPECT_LE(r.scans.size(), std::size_t(kScans));
    previous = r.scans.size();
    EXPECT_FALSE(io::read_bag_info(path).damage.empty()) << fraction;
  }
  EXPECT_GE(previous, std::size_t(kScans) - 6) << "a 4 MiB chunk holds about 90 of these scans";
}

TEST(McapFile, AnyCutOrFlippedByteNeverCrashes) {
  // Every cut, and a byte flipped every 97 bytes, reads without a crash, a
  // hang or a message that was not written.
  const auto bytes = test::bytes_of(write_counts("small.mcap"));
  EXPECT_EQ(read_counts(bytes).size(), 60u);
  for (std::size_t cut = 0; cut < bytes.size(); cut += 7)
    EXPECT_LE(read_counts({bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut)}).size(),
              60u);
  for (std::size_t at = 8; at < bytes.size(); at += 97) {
    auto flipped = bytes;
    flipped[at] ^= 0x5a;
    EXPECT_LE(read_counts(flipped).size(), 60u);
  }
}

TEST(McapFile, ADamagedChunkCostsThatChunkAlone) {
  const auto bytes = test::bytes_of(write_counts("chunks.mcap"));
  std::vector<std::size_t> chunks;
  for (const auto& [at, op] : records(bytes))
    if (op == 0x06) chunks.push_back(at);
  ASSERT_GE(chunks.size(), 4u);
  // A byte of the third chunk's records changed: its CRC no longer holds.
  auto bad = bytes;
  bad[chunks[2] + 9 + 40] ^= 0xff;
  io::BagDamage damage;
  const std::vector<int> got = read_counts(bad, &damage);
  EXPECT_EQ(damage.skipped_chunks, 1u);
  // What is lost is one run of values: the chunk's (512 bytes, 14 messages).
  constexpr std::size_t kPerChunk = 14;
  EXPECT_GE(got.size(), 60 - kPerChunk);
  EXPECT_LT(got.size(), 60u);
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
  std::size_t gaps = 0;
  for (std::size_t i = 1; i < got.size(); ++i) gaps += got[i] != got[i - 1] + 1;
  EXPECT_EQ(gaps, 1u);
  // Its length changed instead: the summary's chunk index says where the
  // next chunk starts.
  bad = bytes;
  bad[chunks[2] + 8] ^= 0x40;
  damage = {};
  EXPECT_GE(read_counts(bad, &damage).size(), 60 - kPerChunk);
  EXPECT_GT(damage.skipped_bytes, 0u);
}

TEST(McapFile, AMessageIndexPointingAnywhereCostsNothingButThatChunksIndex) {
  // Offsets past the chunk, at its end and near 2^64 (where a sum wraps).
  for (std::uint64_t offset : {std::uint64_t{1} << 40, std::uint64_t{490}, ~std::uint64_t{0} - 3}) {
    auto bytes = test::bytes_of(write_counts("index.mcap"));
    for (const auto& [at, op] : records(bytes))
      if (op == 0x07) {  // the first message index: channel u16, u32 length, (time, offset)...
        std::memcpy(&bytes[at + 9 + 2 + 4 + 8], &offset, 8);
        break;
      }
    const std::vector<int> got = read_counts(bytes);
    EXPECT_EQ(got.size(), 60u) << offset;
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
  }
}

TEST(McapFile, ACdrMessageShorterThanItsLengthsIsSkippedAndCounted) {
  const std::string path = (test::scratch_dir("mcap") / "short.mcap").string();
  {
    io::McapWriter w(path);
    const auto schema = w.add_schema("sensor_msgs/msg/FluidPressure", "ros2msg", "");
    const auto channel = w.add_channel("/pressure", schema, "cdr");
    io::CdrWriter good;
    good.header(5.0, "baro").put(101325.0).put(1.0);
    w.write(channel, 5000000000, 5000000000, good.data());
    auto cut = good.data();
    cut.resize(cut.size() - 3);
    w.write(channel, 6000000000, 6000000000, cut);
    w.close();
  }
  const test::Read r = read_all(path);
  ASSERT_EQ(r.pressure.size(), 1u);
  EXPECT_EQ(r.pressure[0].stamp, 5.0);
  EXPECT_EQ(r.pressure[0].pressure_pa, 101325.0);
  EXPECT_EQ(r.report.skipped_messages, 1u);
}

TEST(McapFile, BothSpellingsOfATypeReadAndAnotherTypeIsListedNotRead) {
  const std::string path = (test::scratch_dir("mcap") / "types.mcap").string();
  const auto write = [&](const std::string& scan_type) {
    io::McapWriter w(path);
    io::CdrWriter p;
    p.header(7.0, "baro").put(100000.0).put(0.0);
    const auto ros1_name = w.add_schema("sensor_msgs/FluidPressure", "ros2msg", "");
    w.write(w.add_channel("/pressure", ros1_name, "cdr"), 7000000000, 7000000000, p.data());
    const auto imu = w.add_schema("sensor_msgs/msg/Imu", "ros2msg", "");
    w.write(w.add_channel("/imu", imu, "cdr"), 7000000000, 7000000000, p.data());
    const auto scan = w.add_schema(scan_type, "ros2msg", "");
    w.write(w.add_channel("/velodyne_points", scan, "cdr"), 7000000000, 7000000000, p.data());
    w.close();
  };
  write("sensor_msgs/PointCloud2");
  const test::Read r = read_all(path);
  ASSERT_EQ(r.pressure.size(), 1u);
  EXPECT_EQ(r.pressure[0].pressure_pa, 100000.0);
  EXPECT_EQ(r.report.skipped_messages, 1u) << "the 'scan' is not a PointCloud2's bytes";
  EXPECT_EQ(io::read_bag_info(path).topics.size(), 3u);
  // The scan topic recorded with another type: one line naming both.
  write("sensor_msgs/msg/Imu");
  try {
    read_all(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--scan-topic /velodyne_points is sensor_msgs/msg/Imu"),
              std::string::npos)
        << e.what();
  }
}

TEST(McapFile, NotAnMcapFileIsOneClearLine) {
  const std::string path = (test::scratch_dir("mcap") / "text.mcap").string();
  test::write_bytes(path, {'h', 'e', 'l', 'l', 'o', '\n'});
  try {
    io::read_bag_info(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a recording munes reads: a ROS1 bag, an MCAP"),
              std::string::npos)
        << e.what();
  }
}

TEST(McapFile, SmallFilesOfEveryCompressionReadBackExactly) {
  // Also the fuzzers' seeds (scripts/fuzz sets MUNES_FUZZ_SEEDS for whole
  // files, MUNES_FUZZ_CDR_SEEDS for single CDR messages).
  const char* seeds = std::getenv("MUNES_FUZZ_SEEDS");
  const char* cdr_seeds = std::getenv("MUNES_FUZZ_CDR_SEEDS");
  for (auto [c, name] : {std::pair{io::BagCompression::None, "none.mcap"},
                         std::pair{io::BagCompression::Lz4, "lz4.mcap"},
                         std::pair{io::BagCompression::Zstd, "zstd.mcap"}}) {
    const std::string path = (test::scratch_dir("mcap") / name).string();
    {
      io::BagWriter w(path, c);
      for (int k = 0; k < 4; ++k) {
        w.write_scan("/velodyne_points", test::make_scan(5 + 0.1 * k, 3));
        w.write_pressure("/pressure", {5 + 0.1 * k, 101325.0 - k, 1.0});
      }
      w.close();
    }
    const test::Read r = read_all(path);
    ASSERT_EQ(r.scans.size(), 4u);
    ASSERT_EQ(r.pressure.size(), 4u);
    EXPECT_EQ(r.scans[3].points[2].y, test::make_scan(5.3, 3).points[2].y);
    EXPECT_EQ(r.pressure[3].pressure_pa, 101322.0);
    if (seeds) fs::copy_file(path, fs::path(seeds) / name, fs::copy_options::overwrite_existing);
    if (cdr_seeds && c == io::BagCompression::None) {
      io::McapFile f(io::open_file_source(path));
      f.read([](const io::BagConnection&) { return true; },
             [&](const io::BagMessage& m) {
               const std::string topic = m.connection->topic.substr(1);
               test::write_bytes((fs::path(cdr_seeds) / ("cdr_" + topic)).string(),
                                 {m.data, m.data + m.size});
             });
    }
  }
}
