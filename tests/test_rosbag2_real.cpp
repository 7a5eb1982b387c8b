// Recordings written by rosbag2 itself (its own test fixtures, copied into
// tests/data/real/rosbag2/, README there): MCAP by libmcap 0.8 and 1.1 and by
// the Go writer with zstd chunks, SQLite from rosbag2's eras, metadata
// versions 4-8, split folders, folders without metadata, single files.
// `bag info` lists exactly the topics, types and counts rosbag2 recorded (its
// metadata.yaml, or SQLite and Foxglove's @mcap/core where it wrote none);
// reading leaves the files as they were; a topic of another type given as
// the scan or pressure topic is one line.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using munes::test::run_cli;
using munes::test::run_shell;

namespace {

const fs::path kRosbag2 = fs::path(MUNES_REAL_DATA_DIR) / "rosbag2";

// topic -> (type, count)
using Topics = std::map<std::string, std::pair<std::string, std::uint64_t>>;

struct Listing {
  Topics topics;
  std::uint64_t messages = 0;
};

Listing bag_info(const fs::path& path) {
  const auto r = run_cli("bag info --json " + path.string());
  EXPECT_EQ(r.code, 0) << r.out;
  Listing l;
  if (r.code != 0) return l;
  const auto info = nlohmann::json::parse(r.out);
  for (const auto& t : info["topics"])
    l.topics[t["topic"]] = {t["type"], t["count"].get<std::uint64_t>()};
  l.messages = info["messages"];
  return l;
}

// What rosbag2 wrote in the folder's metadata.yaml.
Listing recorded_metadata(const fs::path& folder) {
  const YAML::Node info =
      YAML::LoadFile((folder / "metadata.yaml").string())["rosbag2_bagfile_information"];
  Listing l;
  for (const auto& t : info["topics_with_message_count"])
    l.topics[t["topic_metadata"]["name"].as<std::string>()] = {
        t["topic_metadata"]["type"].as<std::string>(), t["message_count"].as<std::uint64_t>()};
  l.messages = info["message_count"].as<std::uint64_t>();
  return l;
}

// Per topic, the messages of the .db3 files, counted by SQLite itself.
Listing counted_by_sqlite(const std::vector<fs::path>& files) {
  std::string list;
  for (const auto& f : files) list += " '" + f.string() + "'";
  const auto r = run_shell(
      "/usr/bin/python3 -c \"import sqlite3, sys, json; c = {}\n"
      "for f in sys.argv[1:]:\n"
      "  db = sqlite3.connect('file:' + f + '?immutable=1', uri=True)\n"
      "  for n, t, k in db.execute('SELECT name, type, (SELECT count(*) FROM messages m WHERE "
      "m.topic_id = t.id) FROM topics t'):\n"
      "    c.setdefault(n, [t, 0]); c[n][1] += k\n"
      "print(json.dumps(c))\"" +
      list);
  EXPECT_EQ(r.code, 0) << r.out;
  Listing l;
  if (r.code != 0) return l;
  const auto counts = nlohmann::json::parse(r.out);
  for (const auto& [name, tc] : counts.items()) {
    l.topics[name] = {tc[0], tc[1].get<std::uint64_t>()};
    l.messages += tc[1].get<std::uint64_t>();
  }
  return l;
}

std::vector<fs::path> files_named(const fs::path& folder, const std::string& extension) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().extension() == extension) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Every file of the folder with its size and time, to see that reading changed nothing.
std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> snapshot(const fs::path& d) {
  std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> s;
  for (const auto& e : fs::recursive_directory_iterator(d))
    if (e.is_regular_file()) s[e.path().string()] = {e.file_size(), e.last_write_time()};
  return s;
}

void expect_same(const Listing& got, const Listing& want) {
  EXPECT_EQ(got.messages, want.messages);
  EXPECT_EQ(got.topics.size(), want.topics.size());
  for (const auto& [topic, type_count] : want.topics) {
    SCOPED_TRACE(topic);
    ASSERT_TRUE(got.topics.count(topic));
    EXPECT_EQ(got.topics.at(topic), type_count);
  }
}

}  // namespace

TEST(Rosbag2Real, BagInfoListsExactlyWhatRosbag2Recorded) {
  const auto before = snapshot(kRosbag2);
  std::map<int, int> versions;
  int folders = 0;
  for (const auto& e : fs::recursive_directory_iterator(kRosbag2)) {
    if (e.path().filename() != "metadata.yaml") continue;
    const fs::path folder = e.path().parent_path();
    SCOPED_TRACE(folder.string());
    expect_same(bag_info(folder), recorded_metadata(folder));
    expect_same(bag_info(e.path()), recorded_metadata(folder));
    ++versions[YAML::LoadFile(e.path().string())["rosbag2_bagfile_information"]["version"]
                   .as<int>()];
    ++folders;
  }
  EXPECT_GE(folders, 14);
  for (int v : {4, 5, 6, 7, 8}) EXPECT_TRUE(versions.count(v)) << "metadata version " << v;
  EXPECT_EQ(snapshot(kRosbag2), before) << "reading changed a recording";
}

TEST(Rosbag2Real, FoldersWithoutMetadataReadAsSqliteCountsThem) {
  const fs::path sqlite = kRosbag2 / "sqlite3-py" / "multiple_files_no_metadata";
  const fs::path mcap = kRosbag2 / "mcap-py" / "multiple_files_no_metadata";
  ASSERT_FALSE(fs::exists(sqlite / "metadata.yaml"));
  const auto files = files_named(sqlite, ".db3");
  ASSERT_EQ(files.size(), 3u);
  const Listing want = counted_by_sqlite(files);
  ASSERT_GT(want.messages, 0u);
  expect_same(bag_info(sqlite), want);
  // The same recording in rosbag2's MCAP storage, also split in three.
  expect_same(bag_info(mcap), want);
}

TEST(Rosbag2Real, SingleFilesReadAsTheirIndependentReadersCountThem) {
  const fs::path db3 = kRosbag2 / "single" / "topics_and_services.db3";
  expect_same(bag_info(db3), counted_by_sqlite({db3}));

  const std::string node_dir = std::string(MUNES_SOURCE_DIR) + "/tests/node";
  ASSERT_TRUE(fs::exists(node_dir + "/node_modules/@mcap/core"))
      << "the tests' npm packages are missing: run scripts/setup";
  const fs::path mcap = kRosbag2 / "single" / "only_services.mcap";
  const auto r = run_shell("node " + node_dir + "/read_mcap.mjs " + mcap.string() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto peer = nlohmann::json::parse(r.out);
  Listing want;
  for (const auto& [topic, t] : peer["topics"].items()) {
    want.topics[topic] = {t["schema"], t["messages"].get<std::uint64_t>()};
    want.messages += t["messages"].get<std::uint64_t>();
  }
  ASSERT_GT(want.messages, 0u);
  expect_same(bag_info(mcap), want);
}

TEST(Rosbag2Real, AnotherTypeOnTheScanOrPressureTopicIsOneLine) {
  const auto scan = run_cli("odometry -q --bag " + (kRosbag2 / "mcap-tests" / "cdr_test").string() +
                            " --scan-topic /test_topic --out " +
                            (fs::temp_directory_path() / "munes_never_written.tum").string());
  EXPECT_NE(scan.code, 0);
  EXPECT_NE(scan.out.find("/test_topic is test_msgs/msg/BasicTypes"), std::string::npos)
      << scan.out;
  EXPECT_EQ(std::count(scan.out.begin(), scan.out.end(), '\n'), 1) << scan.out;

  const auto pressure = run_cli("baro --bag " + (kRosbag2 / "sqlite3-py" / "talker").string() +
                                " --pressure-topic /topic");
  EXPECT_NE(pressure.code, 0);
  EXPECT_NE(pressure.out.find("/topic is std_msgs/msg/String"), std::string::npos) << pressure.out;
  EXPECT_EQ(std::count(pressure.out.begin(), pressure.out.end(), '\n'), 1) << pressure.out;
}
