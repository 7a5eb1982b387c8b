#pragma once
// A checked reader of the ROS bag format 2.0 (wiki.ros.org/Bags/Format/2.0),
// ROS-free. rosbag_storage trusts the lengths it reads and crashed on a few
// changed bytes, so reading is ours: every length is checked against the
// file's real size before a byte is copied, a damaged record or chunk is
// skipped and counted and the rest of the file still read, and the bag's
// index is a shortcut, never a requirement (a recorder killed before it
// wrote the index leaves a bag that still reads).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace munes::io {

/// Random access to the bytes of a bag: a file or, for tests and fuzzing,
/// memory.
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

struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;  ///< e.g. sensor_msgs/PointCloud2
  std::string md5sum;
  std::string callerid;
  bool latching = false;
};

/// One message as the bag stores it: receive time, connection, serialised
/// bytes (valid only during the callback).
struct BagMessage {
  double time_s = 0;  ///< bag receive time [s]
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
  bool any() const { return skipped_records || skipped_chunks || skipped_bytes || truncated; }
  /// One line for the user, empty when nothing was wrong.
  std::string summary() const;
};

class BagFile {
 public:
  /// Reads the bag's structure (record heads, connections, the index or a
  /// scan of the chunks where it is missing or damaged). Throws InputError
  /// for a file that is not a ROS bag 2.0.
  explicit BagFile(std::unique_ptr<ByteSource> source, std::string name = "bag");
  ~BagFile();
  BagFile(const BagFile&) = delete;
  BagFile& operator=(const BagFile&) = delete;

  const std::vector<BagConnection>& connections() const;
  /// Messages per connection id and their time span, from the structure.
  struct TopicCount {
    std::uint64_t count = 0;
    double first_s = 0, last_s = 0;
  };
  TopicCount count(std::uint32_t connection_id) const;
  std::uint64_t message_count() const;

  /// Calls on_message for every message of a connection `want` accepts, in
  /// receive-time order (file order among equal times). A message whose
  /// record turns out damaged is skipped and counted in damage().
  void read(const std::function<bool(const BagConnection&)>& want,
            const std::function<void(const BagMessage&)>& on_message);

  const BagDamage& damage() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace munes::io
