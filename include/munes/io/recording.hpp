#pragma once
// What every recording munes reads offers, whatever its storage: a ROS1 bag
// (bag_file.hpp), an MCAP file (mcap_file.hpp), a rosbag2 folder. Each
// reader checks every length against the real size before a byte is
// copied, skips and counts a damaged record or chunk, and reads the rest.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "munes/io/point_cloud2.hpp"

namespace munes::io {

/// Random access to the bytes of a recording: a file or, for tests and
/// fuzzing, memory.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  /// Reads n bytes at offset into out; false when they are not all there.
  virtual bool read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const = 0;
};

/// Throws InputError for a file that cannot be opened.
std::unique_ptr<ByteSource> open_file_source(const std::string& path);
std::unique_ptr<ByteSource> memory_source(std::vector<std::uint8_t> bytes);

/// A topic as one recorder wrote it (a ROS1 connection, an MCAP channel).
struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;  ///< as recorded: sensor_msgs/PointCloud2 or sensor_msgs/msg/PointCloud2
  std::string md5sum;
  std::string callerid;
  bool latching = false;
  MessageEncoding encoding = MessageEncoding::kRos1;
  /// The message encoding as recorded ("ros1", "cdr", ...); a topic munes
  /// cannot decode is listed but not read.
  std::string encoding_name = "ros1";
};

/// `sensor_msgs/msg/PointCloud2` and `sensor_msgs/PointCloud2` are one type.
std::string ros1_type_name(const std::string& type);

/// One message as the recording stores it: the recorder's time, the
/// connection, the serialised bytes (valid only during the callback).
struct BagMessage {
  double time_s = 0;  ///< the recorder's receive (log) time [s]
  const BagConnection* connection = nullptr;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// What was wrong with a file and what it cost.
struct BagDamage {
  std::uint64_t skipped_records = 0;   ///< damaged records passed over
  std::uint64_t skipped_chunks = 0;    ///< chunks that did not decompress or parse
  std::uint64_t skipped_bytes = 0;     ///< bytes passed over to find the next record
  std::uint64_t unindexed_chunks = 0;  ///< chunks read without (or despite) their index
  bool truncated = false;              ///< the last record ends past the end of the file
  std::uint64_t missing_files = 0;     ///< files a bag folder's metadata names that are not there
  bool any() const {
    return skipped_records || skipped_chunks || skipped_bytes || truncated || missing_files;
  }
  BagDamage& operator+=(const BagDamage& o);
  /// One line for the user, empty when nothing was wrong.
  std::string summary() const;
};

/// How a recording is stored, for `bag info`.
struct StorageInfo {
  std::string format;       ///< "ros1", "mcap", "sqlite3"
  std::string compression;  ///< chunks' or files' compression: "none", "lz4", "zstd", "bz2", mixed
                            ///< "lz4,zstd"
  std::string profile;      ///< MCAP's profile ("ros1", "ros2"), else empty
  std::string ros_distro;   ///< where the recorder wrote it, else empty
  std::string library;      ///< the writer, where recorded
};

/// The distinct compressions of a file's chunks, as StorageInfo names them
/// ("" and "none" are "none"; "none" beside others is left out).
std::string compression_names(std::vector<std::string> kinds);

class RecordingFile {
 public:
  virtual ~RecordingFile() = default;
  virtual const std::vector<BagConnection>& connections() const = 0;
  /// Messages per connection id and their time span, from the structure.
  struct TopicCount {
    std::uint64_t count = 0;
    double first_s = 0, last_s = 0;
  };
  virtual TopicCount count(std::uint32_t connection_id) const = 0;
  virtual std::uint64_t message_count() const = 0;
  /// Calls on_message for every message of a connection `want` accepts, in
  /// the recorder's time order. A message whose record turns out damaged is
  /// skipped and counted in damage().
  virtual void read(const std::function<bool(const BagConnection&)>& want,
                    const std::function<void(const BagMessage&)>& on_message) = 0;
  virtual const BagDamage& damage() const = 0;
  virtual StorageInfo storage() const = 0;
};

/// Opens a recording by its content: a ROS1 bag, an MCAP file, rosbag2's
/// SQLite file, or a rosbag2 folder (the folder or its metadata.yaml).
/// Throws InputError naming what the path is when it is none of them.
std::unique_ptr<RecordingFile> open_recording(const std::string& path);

}  // namespace munes::io
