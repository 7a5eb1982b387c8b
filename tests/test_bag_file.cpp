// The checked bag reader on sound, compressed, cut, unindexed and damaged
// bags: what rosbag_storage writes reads back exactly, and damage costs the
// damaged messages, not the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "munes/core/error.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/bag_file.hpp"
#include "support/scratch_dir.hpp"
#include "support/small_recording.hpp"

namespace fs = std::filesystem;
using namespace munes;

namespace {

using test::bytes_of;
using test::expect_true_prefixes;
using test::kPressure;
using test::kScans;
using test::make_scan;
using test::Read;
using test::read_all;
using test::write_bytes;

std::string write_bag(const fs::path& dir, const std::string& name,
                      io::BagCompression compression = io::BagCompression::None) {
  return test::write_small_recording((dir / name).string(), compression);
}

std::size_t find(const std::vector<std::uint8_t>& b, const std::string& what,
                 std::size_t from = 0) {
  const auto it = std::search(b.begin() + from, b.end(), what.begin(), what.end());
  return it == b.end() ? std::string::npos : static_cast<std::size_t>(it - b.begin());
}

}  // namespace

TEST(BagFile, CompressedBagsReadLikeTheUncompressedOne) {
  const fs::path& dir = test::scratch_dir("bag_file");
  const Read plain = read_all(write_bag(dir, "none.bag"));
  ASSERT_EQ(plain.scans.size(), std::size_t(kScans));
  ASSERT_EQ(plain.pressure.size(), std::size_t(kPressure));
  for (auto c : {io::BagCompression::Bz2, io::BagCompression::Lz4}) {
    const std::string path = write_bag(dir, "c.bag", c);
    EXPECT_LT(fs::file_size(path), fs::file_size(dir / "none.bag"));
    const Read r = read_all(path);
    EXPECT_TRUE(r.report.warnings.empty()) << r.report.warnings.front();
    ASSERT_EQ(r.scans.size(), plain.scans.size());
    ASSERT_EQ(r.pressure.size(), plain.pressure.size());
    for (std::size_t i = 0; i < r.scans.size(); ++i) {
      EXPECT_EQ(r.scans[i].stamp, plain.scans[i].stamp);
      ASSERT_EQ(r.scans[i].points.size(), plain.scans[i].points.size());
      EXPECT_EQ(r.scans[i].points.back().y, plain.scans[i].points.back().y);
    }
    EXPECT_EQ(r.pressure.back().pressure_pa, plain.pressure.back().pressure_pa);
    const io::BagInfo info = io::read_bag_info(path);
    EXPECT_EQ(info.messages, std::uint64_t(kScans + kPressure));
    EXPECT_TRUE(info.damage.empty());
  }
}

TEST(BagFile, MessagesComeInReceiveTimeOrderWhateverTheWriteOrder) {
  const fs::path& dir = test::scratch_dir("bag_file");
  const std::string path = (dir / "late.bag").string();
  {
    io::BagWriter w(path);
    // A recorder receives a scan 0.1 s after its stamp; pressure is written
    // as it comes, so the file's order is not the time order.
    for (int k = 0; k < 10; ++k) w.write_scan("/velodyne_points", make_scan(10 + k, 10), 10.35 + k);
    for (int k = 0; k < 100; ++k) w.write_pressure("/pressure", {10 + 0.1 * k, 101325, 1});
    w.close();
  }
  std::vector<double> order;
  io::BagFile bag(io::open_file_source(path));
  bag.read([](const io::BagConnection&) { return true; },
           [&](const io::BagMessage& m) { order.push_back(m.time_s); });
  ASSERT_EQ(order.size(), 110u);
  EXPECT_TRUE(std::is_sorted(order.begin(), order.end()));
}

TEST(BagFile, ACutBagGivesWhatWasWrittenBeforeTheCut) {
  const fs::path& dir = test::scratch_dir("bag_file");
  for (auto c : {io::BagCompression::None, io::BagCompression::Lz4}) {
    const std::string whole = write_bag(dir, "whole.bag", c);
    const auto bytes = bytes_of(whole);
    std::size_t previous = 0;
    for (double fraction : {0.2, 0.5, 0.8, 0.97}) {
      auto cut = bytes;
      cut.resize(static_cast<std::size_t>(fraction * bytes.size()));
      const std::string path = (dir / "cut.bag").string();
      write_bytes(path, cut);
      const Read r = read_all(path);
      expect_true_prefixes(r);
      // A cut keeps the messages before it: in an uncompressed chunk all but
      // the one it cuts, in a compressed one all before the chunk it cuts
      // (a chunk is at most 18 of these scans).
      EXPECT_GE(r.scans.size(), previous);
      const bool plain = c == io::BagCompression::None;
      EXPECT_GE(r.scans.size() + (plain ? 2 : 18), static_cast<std::size_t>(fraction * kScans))
          << fraction;
      EXPECT_LE(r.scans.size(), std::size_t(kScans));
      previous = r.scans.size();
      const io::BagInfo info = io::read_bag_info(path);
      EXPECT_FALSE(info.damage.empty());
    }
  }
}

TEST(BagFile, ABagWithoutItsIndexReadsWhole) {
  // A recorder killed before closing leaves the chunks (each followed by
  // its index records) but not the index section after them (connections
  // and chunk infos), which the bag header's index_pos points to.
  const fs::path& dir = test::scratch_dir("bag_file");
  for (auto c : {io::BagCompression::None, io::BagCompression::Bz2}) {
    const auto bytes = bytes_of(write_bag(dir, "whole.bag", c));
    const std::size_t field = find(bytes, "index_pos=");
    ASSERT_NE(field, std::string::npos);
    std::uint64_t index_pos = 0;
    std::memcpy(&index_pos, &bytes[field + 10], 8);
    ASSERT_LT(index_pos, bytes.size());
    for (std::uint64_t cut : {index_pos, index_pos + 10}) {
      const std::string path = (dir / "noindex.bag").string();
      write_bytes(path, {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut)});
      const Read r = read_all(path);
      EXPECT_EQ(r.scans.size(), std::size_t(kScans));
      EXPECT_EQ(r.pressure.size(), std::size_t(kPressure));
      expect_true_prefixes(r);
    }
  }
}

TEST(BagFile, AWrongIndexEntryFallsBackToReadingTheChunk) {
  const fs::path& dir = test::scratch_dir("bag_file");
  auto bytes = bytes_of(write_bag(dir, "whole.bag", io::BagCompression::Lz4));
  // Every index entry of the first index record points at offset 0 (the
  // chunk's first record, a connection) or far past the chunk.
  const std::size_t op = find(bytes, std::string("\x04\0\0\0op=\x04", 8));
  ASSERT_NE(op, std::string::npos);
  const std::size_t ver = find(bytes, std::string("ver=", 4), op);
  const std::size_t data = ver + 8 + 4;  // "ver=" + u32, then data_len
  for (int variant = 0; variant < 2; ++variant) {
    auto bad = bytes;
    const std::uint32_t offset = variant == 0 ? 0u : 0x7fffffffu;
    std::memcpy(&bad[data + 8], &offset, 4);
    const std::string path = (dir / "bad.bag").string();
    write_bytes(path, bad);
    const Read r = read_all(path);
    EXPECT_EQ(r.scans.size(), std::size_t(kScans));
    EXPECT_EQ(r.pressure.size(), std::size_t(kPressure));
    expect_true_prefixes(r);
  }
}

TEST(BagFile, RandomDamageCostsOnlyTheDamagedMessages) {
  // Four bytes changed anywhere after the bag header, as a failing disk or
  // a bad copy would: never a crash, and a sound message is never lost for
  // it (an uncompressed chunk's records are read one by one; a compressed
  // chunk can be lost whole).
  const fs::path& dir = test::scratch_dir("bag_file");
  for (auto c : {io::BagCompression::None, io::BagCompression::Lz4}) {
    const auto bytes = bytes_of(write_bag(dir, "whole.bag", c));
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<std::size_t> where(4200, bytes.size() - 4);
    const std::string path = (dir / "damaged.bag").string();
    std::size_t worst_scans = kScans, worst_pressure = kPressure;
    for (int trial = 0; trial < 120; ++trial) {
      auto bad = bytes;
      const std::size_t at = where(rng);
      for (int i = 0; i < 4; ++i) bad[at + i] = static_cast<std::uint8_t>(rng());
      write_bytes(path, bad);
      Read r;
      ASSERT_NO_THROW(r = read_all(path)) << "damage at " << at;
      if (r.scans.size() < std::size_t(kScans) || r.pressure.size() < std::size_t(kPressure)) {
        ASSERT_FALSE(r.report.warnings.empty());
        EXPECT_GT(r.report.skipped_messages, 0u);
      }
      worst_scans = std::min(worst_scans, r.scans.size());
      worst_pressure = std::min(worst_pressure, r.pressure.size());
    }
    // Damage in an uncompressed chunk costs the damaged message; in an LZ4
    // chunk the rest of its block does not decode, so the chunk is lost: a
    // recorder's chunk is 768 KiB, at most 18 scans of 44 kB and the 90
    // pressure samples between them.
    const bool plain = c == io::BagCompression::None;
    EXPECT_GE(worst_scans + (plain ? 1 : 18), std::size_t(kScans));
    EXPECT_GE(worst_pressure + (plain ? 1 : 90), std::size_t(kPressure));
  }
}

TEST(BagFile, DamagedRecordHeadsAreSkippedAndCounted) {
  const fs::path& dir = test::scratch_dir("bag_file");
  auto bytes = bytes_of(write_bag(dir, "whole.bag"));
  // The header length of the third message record made huge, then of a
  // chunk record: the reader finds the next record and says so.
  std::size_t msg = 0;
  for (int k = 0; k < 3; ++k) msg = find(bytes, std::string("\x04\0\0\0op=\x02", 8), msg + 1);
  const std::size_t msg_start = find(bytes, std::string("\x09\0\0\0conn=", 9), msg - 60) - 4;
  ASSERT_LT(msg_start, msg);
  const std::uint32_t huge = 0xfffffff0u;
  std::memcpy(&bytes[msg_start], &huge, 4);
  const std::size_t chunk = find(bytes, std::string("\x04\0\0\0op=\x05", 8), 5000);
  const std::size_t chunk_start = find(bytes, std::string("compression=", 12), chunk - 40) - 8;
  ASSERT_LT(chunk_start, chunk);
  std::memcpy(&bytes[chunk_start], &huge, 4);
  const std::string path = (dir / "heads.bag").string();
  write_bytes(path, bytes);
  const Read r = read_all(path);
  EXPECT_GE(r.scans.size() + r.pressure.size(), std::size_t(kScans + kPressure) - 1);
  EXPECT_GT(r.report.skipped_messages, 0u);
  ASSERT_FALSE(r.report.warnings.empty());
  EXPECT_NE(r.report.warnings.back().find("damaged bag"), std::string::npos);
}

TEST(BagFile, OtherFilesAndVersionsAreRefusedByName) {
  const fs::path& dir = test::scratch_dir("bag_file");
  const auto expect_error = [&](const std::string& content, const std::string& says) {
    const std::string path = (dir / "x.bag").string();
    write_bytes(path, {content.begin(), content.end()});
    try {
      io::read_bag_info(path);
      ADD_FAILURE() << "no error for " << content;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  expect_error("#ROSBAG V1.2\nsomething", "bag format V1.2 is not supported");
  expect_error("hello\n", "is not a recording munes reads");
  expect_error("", "is not a recording munes reads");
  expect_error("#ROSBAG V2.0\ngarbage and more garbage", "damaged beyond reading");
}

TEST(BagFile, AnEmptyInputIsNotABag) {
  // fuzz_bag's first finding: reading zero bytes of an empty buffer passed
  // a null pointer to memcpy (undefined, caught by UBSan in make asan).
  EXPECT_THROW(io::BagFile(io::memory_source({})), InputError);
}

TEST(BagFile, ABagOfNoRecordsHasNoMessages) {
  auto bag = io::BagFile(
      io::memory_source({'#', 'R', 'O', 'S', 'B', 'A', 'G', ' ', 'V', '2', '.', '0', '\n'}));
  EXPECT_EQ(bag.message_count(), 0u);
  EXPECT_TRUE(bag.connections().empty());
  EXPECT_FALSE(bag.damage().any());
}

TEST(BagFile, SmallBagsOfEveryCompressionReadBackExactly) {
  // Also the fuzzer's seeds (scripts/fuzz sets MUNES_FUZZ_SEEDS): small
  // enough to mutate quickly, with every record kind of the format.
  const fs::path& dir = test::scratch_dir("bag_file");
  const char* seeds = std::getenv("MUNES_FUZZ_SEEDS");
  for (auto [c, name] : {std::pair{io::BagCompression::None, "none.bag"},
                         std::pair{io::BagCompression::Bz2, "bz2.bag"},
                         std::pair{io::BagCompression::Lz4, "lz4.bag"}}) {
    const std::string path = (dir / name).string();
    {
      io::BagWriter w(path, c);
      for (int k = 0; k < 4; ++k) {
        w.write_scan("/velodyne_points", make_scan(5 + 0.1 * k, 3));
        w.write_pressure("/pressure", {5 + 0.1 * k, 101325.0 - k, 1.0});
      }
      w.close();
    }
    const Read r = read_all(path);
    ASSERT_EQ(r.scans.size(), 4u);
    ASSERT_EQ(r.pressure.size(), 4u);
    EXPECT_EQ(r.scans[3].points[2].y, make_scan(5.3, 3).points[2].y);
    EXPECT_EQ(r.pressure[3].pressure_pa, 101322.0);
    if (seeds) fs::copy_file(path, fs::path(seeds) / name, fs::copy_options::overwrite_existing);
  }
}
