#pragma once
// A rosbag2 bag folder: `metadata.yaml` (any version rosbag2 has written,
// the first of 2018 included: a field it lacks is taken as absent) and the
// storage files it names, MCAP or SQLite, read in order as one recording.
// A file named but missing is counted and passed over; a folder without
// `metadata.yaml` is read from the storage files in it, in the order of
// their split index. Files compressed whole (`compression_mode: FILE`, names
// ending `.zstd`) are decompressed to a temporary file; messages compressed
// one by one (`MESSAGE`) are decompressed as they are read.
#include <memory>
#include <string>
#include <vector>

#include "munes/io/recording.hpp"

namespace munes::io {

struct Rosbag2Topic {
  std::string name, type, serialization_format;
  std::uint64_t message_count = 0;
};

/// What metadata.yaml says; `present` false when the folder has none.
struct Rosbag2Metadata {
  bool present = false;
  int version = 0;
  std::string storage_identifier;  ///< "sqlite3", "mcap"
  std::vector<std::string> relative_file_paths;
  std::string compression_format, compression_mode;  ///< "zstd", "FILE" | "MESSAGE"; empty: none
  std::string ros_distro;                            ///< since version 7
  std::vector<Rosbag2Topic> topics;
};

/// Throws InputError (one line naming the file) for a metadata.yaml that is
/// not YAML or not rosbag2's.
Rosbag2Metadata read_rosbag2_metadata(const std::string& folder);

class Rosbag2Folder final : public RecordingFile {
 public:
  /// Throws InputError when the folder holds no storage file munes reads.
  explicit Rosbag2Folder(const std::string& folder);
  ~Rosbag2Folder() override;

  const std::vector<BagConnection>& connections() const override;
  TopicCount count(std::uint32_t connection_id) const override;
  std::uint64_t message_count() const override;
  /// File after file, each in its recorder's time order.
  void read(const std::function<bool(const BagConnection&)>& want,
            const std::function<void(const BagMessage&)>& on_message) override;
  const BagDamage& damage() const override;
  StorageInfo storage() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace munes::io
