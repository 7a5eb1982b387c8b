#include "munes/io/mcap_writer.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "crc32.hpp"
#include "munes/core/error.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/mcap_file.hpp"

namespace munes::io {
namespace {

constexpr std::uint8_t kOpHeader = 0x01, kOpFooter = 0x02, kOpSchema = 0x03, kOpChannel = 0x04,
                       kOpMessage = 0x05, kOpChunk = 0x06, kOpMessageIndex = 0x07,
                       kOpChunkIndex = 0x08, kOpStatistics = 0x0b, kOpSummaryOffset = 0x0e,
                       kOpDataEnd = 0x0f;

// One record's content, little-endian, and then the record itself.
class Content {
 public:
  template <typename T>
  Content& num(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
      b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }
  Content& text(const std::string& s) {
    num(static_cast<std::uint32_t>(s.size()));
    b_.insert(b_.end(), s.begin(), s.end());
    return *this;
  }
  Content& raw(const std::uint8_t* p, std::size_t n) {
    b_.insert(b_.end(), p, p + n);
    return *this;
  }
  Content& raw(const std::vector<std::uint8_t>& v) { return raw(v.data(), v.size()); }
  /// A map or array: its bytes prefixed by their u32 length.
  Content& prefixed(const Content& inner) {
    num(static_cast<std::uint32_t>(inner.b_.size()));
    return raw(inner.b_);
  }
  std::vector<std::uint8_t> record(std::uint8_t op) const {
    Content r;
    r.num(op).num(static_cast<std::uint64_t>(b_.size())).raw(b_);
    return std::move(r.b_);
  }
  std::size_t size() const { return b_.size(); }
  const std::vector<std::uint8_t>& bytes() const { return b_; }

 private:
  std::vector<std::uint8_t> b_;
};

std::uint32_t crc_add(std::uint32_t crc, const std::vector<std::uint8_t>& b) {
  return crc32(crc, b.data(), b.size());
}

std::vector<std::uint8_t> compress(McapCompression c, const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out;
  if (c == McapCompression::kZstd) {
    out.resize(ZSTD_compressBound(in.size()));
    // Level 1: a recorder's choice, fast enough to keep up with a LiDAR.
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 1);
    if (ZSTD_isError(n)) throw std::runtime_error("zstd compression failed");
    out.resize(n);
  } else if (c == McapCompression::kLz4) {
    out.resize(LZ4F_compressFrameBound(in.size(), nullptr));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), nullptr);
    if (LZ4F_isError(n)) throw std::runtime_error("lz4 compression failed");
    out.resize(n);
  } else {
    out = in;
  }
  return out;
}

const char* compression_name(McapCompression c) {
  return c == McapCompression::kZstd ? "zstd" : c == McapCompression::kLz4 ? "lz4" : "";
}

std::vector<std::uint8_t> magic() { return {kMcapMagic.begin(), kMcapMagic.end()}; }

}  // namespace

McapWriter::McapWriter(const std::string& path, McapWriterOptions options)
    : path_(path), part_(path + ".part"), options_(std::move(options)) {
  check_output_file(path, {}, "bag");
  file_ = std::fopen(part_.c_str(), "wb");
  if (file_ == nullptr)
    throw InputError("cannot write bag '" + path + "': " + std::strerror(errno));
  put(magic());
  put(Content().text(options_.profile).text(options_.library).record(kOpHeader));
}

McapWriter::~McapWriter() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  std::error_code ec;
  std::filesystem::remove(part_, ec);
}

void McapWriter::put(const std::vector<std::uint8_t>& bytes) {
  if (file_ == nullptr) throw std::logic_error("McapWriter: write after close");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    throw InputError("cannot write bag '" + path_ + "': " + std::strerror(errno));
  // The data section's CRC runs from the magic to the data end record.
  data_crc_ = crc_add(data_crc_, bytes);
  written_ += bytes.size();
}

namespace {
std::vector<std::uint8_t> schema_record(std::uint16_t id, const std::string& name,
                                        const std::string& encoding, const std::string& text) {
  return Content()
      .num(id)
      .text(name)
      .text(encoding)
      .num(static_cast<std::uint32_t>(text.size()))
      .raw(reinterpret_cast<const std::uint8_t*>(text.data()), text.size())
      .record(kOpSchema);
}
std::vector<std::uint8_t> channel_record(std::uint16_t id, std::uint16_t schema,
                                         const std::string& topic, const std::string& encoding,
                                         const std::map<std::string, std::string>& metadata) {
  Content meta;
  for (const auto& [k, v] : metadata) meta.text(k).text(v);
  return Content().num(id).num(schema).text(topic).text(encoding).prefixed(meta).record(kOpChannel);
}
}  // namespace

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& text) {
  for (const Schema& s : schemas_)
    if (s.name == name) return s.id;
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0: no schema
  schemas_.push_back({id, name, encoding, text});
  put(schema_record(id, name, encoding, text));
  return id;
}

std::uint16_t McapWriter::add_channel(const std::string& topic, std::uint16_t schema,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  for (const Channel& c : channels_)
    if (c.topic == topic) return c.id;
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back({id, schema, topic, message_encoding, metadata});
  counts_[id] = {topic, schema, 0};
  put(channel_record(id, schema, topic, message_encoding, metadata));
  return id;
}

void McapWriter::write(std::uint16_t channel, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, const std::vector<std::uint8_t>& data) {
  ChannelCount& n = counts_.at(channel);
  const std::uint32_t sequence = static_cast<std::uint32_t>(n.messages++);
  if (chunk_.empty()) chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  first_ns_ = messages_ ? std::min(first_ns_, log_time_ns) : log_time_ns;
  last_ns_ = messages_ ? std::max(last_ns_, log_time_ns) : log_time_ns;
  ++messages_;
  chunk_index_[channel].push_back({log_time_ns, chunk_.size()});
  const auto rec = Content()
                       .num(channel)
                       .num(sequence)
                       .num(log_time_ns)
                       .num(publish_time_ns)
                       .raw(data)
                       .record(kOpMessage);
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  const std::vector<std::uint8_t> stored = compress(options_.compression, chunk_);
  ChunkIndex ix{chunk_start_ns_, chunk_end_ns_, written_, 0, {}, 0, stored.size(), chunk_.size()};
  const std::uint32_t crc = crc_add(0, chunk_);
  Content chunk;
  chunk.num(chunk_start_ns_).num(chunk_end_ns_).num(static_cast<std::uint64_t>(chunk_.size()));
  chunk.num(crc).text(compression_name(options_.compression));
  chunk.num(static_cast<std::uint64_t>(stored.size())).raw(stored);
  const auto record = chunk.record(kOpChunk);
  ix.length = record.size();
  put(record);
  const std::uint64_t index_start = written_;
  for (const auto& [channel, entries] : chunk_index_) {
    Content list;
    for (const auto& [t, offset] : entries) list.num(t).num(offset);
    ix.index_offsets[channel] = written_;
    put(Content().num(channel).prefixed(list).record(kOpMessageIndex));
  }
  ix.index_length = written_ - index_start;
  chunk_indexes_.push_back(std::move(ix));
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::close() {
  if (file_ == nullptr) return;
  flush_chunk();
  put(Content().num(data_crc_).record(kOpDataEnd));
  // The summary: each group's records, then where each group starts.
  std::vector<std::uint8_t> summary;
  std::vector<std::vector<std::uint8_t>> offsets;
  const std::uint64_t summary_start = written_;
  const auto group = [&](std::uint8_t op, const std::vector<std::vector<std::uint8_t>>& records) {
    if (records.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const auto& r : records) summary.insert(summary.end(), r.begin(), r.end());
    offsets.push_back(Content()
                          .num(op)
                          .num(start)
                          .num(static_cast<std::uint64_t>(summary_start + summary.size() - start))
                          .record(kOpSummaryOffset));
  };
  std::vector<std::vector<std::uint8_t>> schemas, channels, chunks;
  for (const Schema& s : schemas_)
    schemas.push_back(schema_record(s.id, s.name, s.encoding, s.text));
  for (const Channel& c : channels_)
    channels.push_back(channel_record(c.id, c.schema, c.topic, c.encoding, c.metadata));
  Content per_channel;
  for (const auto& [id, n] : counts_) per_channel.num(id).num(n.messages);
  const auto statistics = Content()
                              .num(messages_)
                              .num(static_cast<std::uint16_t>(schemas_.size()))
                              .num(static_cast<std::uint32_t>(channels_.size()))
                              .num(std::uint32_t{0})
                              .num(std::uint32_t{0})
                              .num(static_cast<std::uint32_t>(chunk_indexes_.size()))
                              .num(first_ns_)
                              .num(last_ns_)
                              .prefixed(per_channel)
                              .record(kOpStatistics);
  for (const ChunkIndex& ix : chunk_indexes_) {
    Content index_offsets;
    for (const auto& [id, at] : ix.index_offsets) index_offsets.num(id).num(at);
    chunks.push_back(Content()
                         .num(ix.start_ns)
                         .num(ix.end_ns)
                         .num(ix.offset)
                         .num(ix.length)
                         .prefixed(index_offsets)
                         .num(ix.index_length)
                         .text(compression_name(options_.compression))
                         .num(ix.compressed)
                         .num(ix.uncompressed)
                         .record(kOpChunkIndex));
  }
  group(kOpSchema, schemas);
  group(kOpChannel, channels);
  group(kOpStatistics, {statistics});
  group(kOpChunkIndex, chunks);
  const std::uint64_t offsets_start = summary_start + summary.size();
  for (const auto& o : offsets) summary.insert(summary.end(), o.begin(), o.end());
  // The footer, its CRC covering the summary, its offsets and the footer's
  // own bytes before the CRC.
  Content footer;
  footer.num(kOpFooter).num(std::uint64_t{8 + 8 + 4}).num(summary_start).num(offsets_start);
  std::uint32_t crc = crc_add(0, summary);
  crc = crc_add(crc, footer.bytes());
  footer.num(crc);
  put(summary);
  put(footer.bytes());
  put(magic());
  const bool flushed = std::fflush(file_) == 0;
  std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  if (!flushed) {
    std::filesystem::remove(part_, ec);
    throw InputError("cannot finish bag '" + path_ + "': " + std::strerror(errno));
  }
  std::filesystem::rename(part_, path_, ec);
  if (ec) throw InputError("cannot write bag '" + path_ + "': " + ec.message());
}

}  // namespace munes::io
