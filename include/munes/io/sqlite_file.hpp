#pragma once
// rosbag2's SQLite storage (`.db3`, the default before ROS 2 Iron): tables
// `topics` (id, name, type, serialization_format, ...) and `messages`
// (topic_id, timestamp [ns], data), with or without the later `schema`,
// `metadata` and `message_definitions` tables. The file is opened read-only
// and immutable, so reading never changes it; a bag left with a
// write-ahead log beside it (a recorder killed) is read from a copy of the
// two, so the log's messages are not lost either. A file SQLite finds
// damaged part way through gives what it read before, counted.
#include <memory>
#include <string>

#include "munes/io/recording.hpp"

namespace munes::io {

inline constexpr std::string_view kSqliteMagic{"SQLite format 3\0", 16};

class SqliteFile final : public RecordingFile {
 public:
  /// Throws InputError for a file SQLite cannot open or without rosbag2's
  /// `topics` and `messages` tables.
  explicit SqliteFile(const std::string& path);
  ~SqliteFile() override;
  SqliteFile(const SqliteFile&) = delete;
  SqliteFile& operator=(const SqliteFile&) = delete;

  const std::vector<BagConnection>& connections() const override;
  TopicCount count(std::uint32_t connection_id) const override;
  std::uint64_t message_count() const override;
  /// In timestamp order (row order among equal stamps).
  void read(const std::function<bool(const BagConnection&)>& want,
            const std::function<void(const BagMessage&)>& on_message) override;
  const BagDamage& damage() const override;
  StorageInfo storage() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace munes::io
