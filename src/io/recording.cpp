#include "munes/io/recording.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>

#include "munes/core/error.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/bag_file.hpp"
#include "munes/io/input_file.hpp"
#include "munes/io/mcap_file.hpp"
#include "munes/io/rosbag2_folder.hpp"
#include "munes/io/sqlite_file.hpp"

namespace munes::io {

bool is_mcap_path(const std::string& path) { return path.ends_with(".mcap"); }

std::string ros1_type_name(const std::string& type) {
  const auto at = type.find("/msg/");
  return at == std::string::npos ? type : type.substr(0, at) + "/" + type.substr(at + 5);
}

std::string compression_names(std::vector<std::string> kinds) {
  for (std::string& k : kinds)
    if (k.empty()) k = "none";
  std::sort(kinds.begin(), kinds.end());
  kinds.erase(std::unique(kinds.begin(), kinds.end()), kinds.end());
  if (kinds.size() > 1) kinds.erase(std::remove(kinds.begin(), kinds.end(), "none"), kinds.end());
  std::string out;
  for (const std::string& k : kinds) out += (out.empty() ? "" : ",") + k;
  return out.empty() ? "none" : out;
}

BagDamage& BagDamage::operator+=(const BagDamage& o) {
  skipped_records += o.skipped_records, skipped_chunks += o.skipped_chunks;
  skipped_bytes += o.skipped_bytes, unindexed_chunks += o.unindexed_chunks;
  truncated = truncated || o.truncated;
  missing_files += o.missing_files;
  return *this;
}

std::string BagDamage::summary() const {
  if (!any()) return {};
  std::string s = "damaged bag:";
  if (skipped_records) s += " skipped " + std::to_string(skipped_records) + " damaged records";
  if (skipped_chunks)
    s += ", " + std::to_string(skipped_chunks) + " chunks that do not decompress wholly";
  if (skipped_bytes) s += " (" + std::to_string(skipped_bytes) + " bytes)";
  if (truncated) s += ", the file ends inside a record (cut short?)";
  if (missing_files)
    s += ", " + std::to_string(missing_files) + " files named in metadata.yaml are missing";
  return s;
}

std::unique_ptr<RecordingFile> open_recording(const std::string& path) {
  const std::string name = "bag '" + path + "'";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return std::make_unique<Rosbag2Folder>(path);
  // A bag folder's metadata names the folder.
  if (std::filesystem::path(path).filename() == "metadata.yaml")
    return std::make_unique<Rosbag2Folder>(std::filesystem::path(path).parent_path().string());
  auto source = open_file_source(path);
  std::array<std::uint8_t, 16> head{};
  const std::size_t n = std::min<std::uint64_t>(source->size(), head.size());
  source->read(0, n, head.data());
  const auto starts = [&](std::string_view magic) {
    return n >= magic.size() && std::memcmp(head.data(), magic.data(), magic.size()) == 0;
  };
  if (starts(kMcapMagic)) return std::make_unique<McapFile>(std::move(source), name);
  if (starts(kSqliteMagic)) return std::make_unique<SqliteFile>(path);
  // The ROS1 reader names the version of an older bag.
  if (starts("#ROSBAG")) return std::make_unique<BagFile>(std::move(source), name);
  throw InputError(name +
                   " is not a recording munes reads: a ROS1 bag, an MCAP file or rosbag2's "
                   "SQLite file, or a rosbag2 folder (it begins with none of their magic bytes)");
}

}  // namespace munes::io
