#pragma once
// Writes MCAP (mcap.dev/spec) as rosbag2's MCAP storage does: schemas and
// channels before their first message, messages in chunks (zstd, lz4 or
// none) each followed by its message indexes, then a summary (schemas,
// channels, statistics, chunk indexes), its offsets and the footer, every
// CRC filled in. The file is written to `<path>.part` and renamed by
// close(); a writer destroyed without close() removes it.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace munes::io {

enum class McapCompression { kNone, kLz4, kZstd };

struct McapWriterOptions {
  McapCompression compression = McapCompression::kZstd;
  /// Uncompressed bytes of messages a chunk holds before it is written
  /// (rosbag2's default is 768 KiB; one 32-beam scan is about 0.7 MB).
  std::size_t chunk_bytes = 4u << 20;
  std::string profile = "ros2";
  std::string library;
};

class McapWriter {
 public:
  McapWriter(const std::string& path, McapWriterOptions options = {});
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// The schema's id, added once per name (`encoding`: "ros2msg", "ros1msg").
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& text);
  /// The channel's id, added once per topic.
  std::uint16_t add_channel(const std::string& topic, std::uint16_t schema,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const std::vector<std::uint8_t>& data);
  struct ChannelCount {
    std::string topic;
    std::uint16_t schema = 0;
    std::uint64_t messages = 0;
  };
  /// Messages so far per channel id, and their time span [ns].
  const std::map<std::uint16_t, ChannelCount>& counts() const { return counts_; }
  std::uint64_t first_ns() const { return first_ns_; }
  std::uint64_t last_ns() const { return last_ns_; }
  void close();

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, text;
  };
  struct Channel {
    std::uint16_t id, schema;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, compressed, uncompressed;
  };
  void put(const std::vector<std::uint8_t>& bytes);
  void flush_chunk();

  std::string path_, part_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t written_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, ChannelCount> counts_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<std::uint8_t> chunk_;  ///< the open chunk's records, uncompressed
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::uint64_t first_ns_ = 0, last_ns_ = 0, messages_ = 0;
};

}  // namespace munes::io
