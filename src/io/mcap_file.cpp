// MCAP (mcap.dev/spec): magic, then records, each
//   opcode (u8) | content length (u64) | content
// little-endian; strings and byte arrays carry a u32 length (a chunk's
// records a u64 one), maps and arrays a u32 byte length. Opcodes: 0x01
// header, 0x02 footer, 0x03 schema, 0x04 channel, 0x05 message, 0x06 chunk
// (schemas, channels and messages, maybe compressed), 0x07 message index
// (after its chunk), 0x08 chunk index (summary), 0x0f data end; others are
// skipped, as the specification asks of records a reader does not know.
#include "munes/io/mcap_file.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <unordered_map>

#include "chunked_reading.hpp"
#include "crc32.hpp"
#include "munes/core/error.hpp"
#include "wire_reader.hpp"

namespace munes::io {
namespace {

constexpr std::uint8_t kOpHeader = 0x01, kOpFooter = 0x02, kOpSchema = 0x03, kOpChannel = 0x04,
                       kOpMessage = 0x05, kOpChunk = 0x06, kOpMessageIndex = 0x07,
                       kOpChunkIndex = 0x08, kOpDataEnd = 0x0f;
constexpr std::uint64_t kRecordHead = 9;  // opcode and length
// A chunk is what a writer buffers before compressing (rosbag2: 768 KiB to a
// few MiB); a record other than a chunk holds one message or a definition.
// Longer claims are damage, not memory to allocate.
constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;
constexpr std::uint64_t kMaxRecordBytes = 1ull << 30;
// A chunk's fixed fields before its compression name: three times, a CRC.
constexpr std::uint64_t kChunkFixed = 8 + 8 + 8 + 4;
constexpr std::uint64_t kMessageFixed = 2 + 4 + 8 + 8;  // channel, sequence, log and publish time
constexpr std::uint64_t kFooterRecord = kRecordHead + 8 + 8 + 4;

std::uint64_t le(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = v << 8 | p[i];
  return v;
}

std::uint32_t crc32_of(const std::uint8_t* p, std::size_t n) { return crc32(0, p, n); }

// The fields of one record's content, every read bounded by it.
using Fields = WireReader;

struct MessageRef {
  std::uint64_t time_ns = 0;
  std::uint32_t chunk = kNoChunk;  ///< kNoChunk: a message record in the file itself
  std::uint64_t pos = 0;           ///< its record's offset in the chunk's records or the file
  std::uint16_t channel = 0;
  std::uint64_t seq = 0;
  bool from_index = false;
};

struct Chunk {
  std::uint64_t records_pos = 0;  ///< in the file
  std::uint64_t stored = 0;       ///< bytes of records in the file
  std::uint64_t size = 0;         ///< uncompressed
  std::uint32_t crc = 0;          ///< of the uncompressed records, 0: none
  std::string compression;        ///< "" (none), "zstd", "lz4"
  std::vector<MessageRef> index;  ///< from the message index records after it
  bool indexed = false;
};

bool known_compression(const std::string& c) { return c.empty() || c == "zstd" || c == "lz4"; }

}  // namespace

struct McapFile::Impl {
  std::unique_ptr<ByteSource> src;
  std::string name;
  std::string profile, library;
  std::map<std::uint16_t, std::string> schema_names;
  std::vector<BagConnection> connections;
  std::vector<std::uint16_t> schema_of;  ///< per connection
  std::unordered_map<std::uint32_t, std::size_t> by_id;
  std::vector<Chunk> chunks;
  std::vector<MessageRef> refs;
  std::vector<std::uint64_t> chunk_starts;  ///< from the summary's chunk indexes, sorted
  std::uint64_t data_end = 0;               ///< where the data section's records stop
  bool has_footer = false;
  BagDamage damage;
  std::uint64_t seq = 0;
  ChunkCache cache;
  std::vector<std::uint8_t> stored;  ///< a compressed chunk as read, reused

  bool read_bytes(std::uint64_t pos, std::uint64_t n, std::vector<std::uint8_t>& out) const {
    if (n > kMaxRecordBytes) return false;
    out.resize(n);
    return src->read(pos, n, out.data());
  }
  void add_schema(Fields f);
  void add_channel(Fields f);
  void read_footer();
  void read_summary(std::uint64_t start, std::uint64_t footer_pos, std::uint32_t crc);
  bool plausible_chunk(std::uint64_t pos, std::uint64_t limit) const;
  std::uint64_t next_chunk(std::uint64_t after, std::uint64_t limit) const;
  void scan_data(std::uint64_t from, std::uint64_t to);
  void add_chunk(std::uint64_t pos, std::uint64_t len);
  void add_message_index(Fields f);
  void scan_records(const std::uint8_t* p, std::size_t n, std::uint32_t chunk,
                    std::vector<MessageRef>& found);
  const std::vector<std::uint8_t>* chunk_bytes(std::uint32_t id);
  void index_chunks();
  bool message_at(const MessageRef& ref, std::vector<std::uint8_t>& file_record,
                  const std::uint8_t** data, std::size_t* size, std::uint64_t* log_time_ns);
};

void McapFile::Impl::add_schema(Fields f) {
  std::uint16_t id = 0;
  std::string type, encoding;
  if (!f.get(id) || !f.text(type) || !f.text(encoding)) {
    ++damage.skipped_records;
    return;
  }
  schema_names.emplace(id, type);
}

void McapFile::Impl::add_channel(Fields f) {
  std::uint16_t id = 0, schema = 0;
  BagConnection c;
  if (!f.get(id) || !f.get(schema) || !f.text(c.topic) || !f.text(c.encoding_name)) {
    ++damage.skipped_records;
    return;
  }
  if (by_id.count(id)) return;  // repeated in a chunk or the summary
  c.id = id;
  c.encoding = c.encoding_name == "cdr" ? MessageEncoding::kCdr : MessageEncoding::kRos1;
  by_id[id] = connections.size();
  connections.push_back(std::move(c));
  schema_of.push_back(schema);
}

// The footer, when the file ends with it and the magic: where the summary
// starts and its CRC.
void McapFile::Impl::read_footer() {
  const std::uint64_t size = src->size();
  data_end = size;
  if (size < kMcapMagic.size() * 2 + kFooterRecord) return;
  std::uint8_t tail[kFooterRecord + 8];
  if (!src->read(size - sizeof tail, sizeof tail, tail)) return;
  if (std::memcmp(tail + kFooterRecord, kMcapMagic.data(), 8) != 0 || tail[0] != kOpFooter ||
      le(tail + 1, 8) != kFooterRecord - kRecordHead)
    return;
  has_footer = true;
  const std::uint64_t footer_pos = size - sizeof tail;
  data_end = footer_pos;
  const std::uint64_t summary = le(tail + 9, 8);
  if (summary >= kMcapMagic.size() && summary < footer_pos)
    read_summary(summary, footer_pos, static_cast<std::uint32_t>(le(tail + 25, 4)));
}

void McapFile::Impl::read_summary(std::uint64_t start, std::uint64_t footer_pos,
                                  std::uint32_t crc) {
  std::vector<std::uint8_t> bytes;
  // The CRC covers the summary and the footer up to its own field.
  if (!read_bytes(start, footer_pos + kRecordHead + 16 - start, bytes)) return;
  if (crc != 0 && crc32_of(bytes.data(), bytes.size()) != crc) {
    ++damage.skipped_records;  // the summary is not trusted; the data section still reads
    return;
  }
  data_end = start;
  const std::size_t n = footer_pos - start;
  for (std::size_t pos = 0; pos + kRecordHead <= n;) {
    const std::uint8_t op = bytes[pos];
    const std::uint64_t len = le(&bytes[pos + 1], 8);
    if (len > n - pos - kRecordHead) break;
    const Fields f(&bytes[pos + kRecordHead], len);
    if (op == kOpSchema) add_schema(f);
    if (op == kOpChannel) add_channel(f);
    if (op == kOpChunkIndex) {
      Fields g = f;
      std::uint64_t t0 = 0, t1 = 0, chunk_pos = 0;
      if (g.get(t0) && g.get(t1) && g.get(chunk_pos)) chunk_starts.push_back(chunk_pos);
    }
    pos += kRecordHead + len;
  }
  std::sort(chunk_starts.begin(), chunk_starts.end());
}

// A chunk record whose fields agree with its length: what the next record
// after damage must look like to be trusted.
bool McapFile::Impl::plausible_chunk(std::uint64_t pos, std::uint64_t limit) const {
  std::uint8_t h[kRecordHead + kChunkFixed + 4 + 4];
  if (pos + sizeof h > limit || !src->read(pos, sizeof h, h) || h[0] != kOpChunk) return false;
  const std::uint64_t len = le(h + 1, 8);
  const std::uint64_t name_len = le(h + kRecordHead + kChunkFixed, 4);
  if (len > limit - pos - kRecordHead || name_len > 4) return false;
  std::uint8_t rest[4 + 8];
  if (!src->read(pos + kRecordHead + kChunkFixed + 4, name_len + 8, rest)) return false;
  const std::string compression(reinterpret_cast<const char*>(rest), name_len);
  const std::uint64_t records = le(rest + name_len, 8);
  return known_compression(compression) && records == len - (kChunkFixed + 4 + name_len + 8) &&
         le(h + kRecordHead + 16, 8) <= kMaxChunkBytes;
}

// The first chunk after `after`: from the summary's chunk indexes, else by
// searching the bytes. `limit` when there is none.
std::uint64_t McapFile::Impl::next_chunk(std::uint64_t after, std::uint64_t limit) const {
  const auto it = std::upper_bound(chunk_starts.begin(), chunk_starts.end(), after);
  if (it != chunk_starts.end() && *it < limit) return *it;
  constexpr std::size_t kWindow = 1 << 20;
  std::vector<std::uint8_t> w;
  for (std::uint64_t from = after + 1; from < limit; from += kWindow) {
    const std::uint64_t n = std::min<std::uint64_t>(kWindow, limit - from);
    w.resize(n);
    if (!src->read(from, n, w.data())) return limit;
    for (std::uint64_t i = 0; i < n; ++i)
      if (w[i] == kOpChunk && plausible_chunk(from + i, limit)) return from + i;
  }
  return limit;
}

void McapFile::Impl::add_chunk(std::uint64_t pos, std::uint64_t len) {
  std::vector<std::uint8_t> head;
  const std::uint64_t head_len = std::min<std::uint64_t>(len, kChunkFixed + 4 + 64 + 8);
  Chunk c;
  std::uint64_t t0 = 0, t1 = 0, records = 0;
  if (read_bytes(pos + kRecordHead, head_len, head)) {
    Fields f(head.data(), head.size());
    if (f.get(t0) && f.get(t1) && f.get(c.size) && f.get(c.crc) && f.text(c.compression) &&
        f.get(records) && records == len - f.at() && known_compression(c.compression) &&
        c.size <= kMaxChunkBytes) {
      c.records_pos = pos + kRecordHead + f.at();
      c.stored = records;
      chunks.push_back(std::move(c));
      return;
    }
  }
  ++damage.skipped_chunks;
}

// A message index follows its chunk: each entry a log time and the record's
// offset in the chunk's uncompressed records.
void McapFile::Impl::add_message_index(Fields f) {
  if (chunks.empty()) return;
  Chunk& c = chunks.back();
  std::uint16_t channel = 0;
  std::uint32_t bytes = 0;
  if (!f.get(channel) || !f.get(bytes) || bytes > f.left() || bytes % 16) {
    ++damage.skipped_records;
    return;
  }
  c.indexed = true;
  for (std::uint32_t i = 0; i < bytes / 16; ++i) {
    MessageRef r;
    f.get(r.time_ns), f.get(r.pos);
    r.chunk = static_cast<std::uint32_t>(chunks.size() - 1);
    r.channel = channel;
    r.from_index = true;
    c.index.push_back(r);
  }
}

void McapFile::Impl::scan_data(std::uint64_t pos, std::uint64_t to) {
  std::vector<std::uint8_t> content;
  std::uint64_t records = 0;
  bool after_chunk = false;  // message indexes belong to the chunk before them
  while (pos + kRecordHead <= to) {
    std::uint8_t h[kRecordHead];
    if (!src->read(pos, kRecordHead, h)) break;
    const std::uint8_t op = h[0];
    const std::uint64_t len = le(h + 1, 8);
    if (len > to - pos - kRecordHead) {
      // Past the end: a file cut there, or a damaged length; the next chunk
      // (if any) is where reading goes on.
      const std::uint64_t next = next_chunk(pos, to);
      if (next >= to && !has_footer) {
        damage.truncated = true;
        break;
      }
      ++damage.skipped_records;
      damage.skipped_bytes += next - pos;
      pos = next;
      after_chunk = false;
      continue;
    }
    ++records;
    if (op == kOpDataEnd) break;
    if (op == kOpChunk) {
      add_chunk(pos, len);
      after_chunk = true;
    } else if (op == kOpMessageIndex && after_chunk &&
               read_bytes(pos + kRecordHead, len, content)) {
      add_message_index(Fields(content.data(), content.size()));
    } else if (op != kOpMessageIndex) {
      after_chunk = false;
      const bool wanted =
          op == kOpHeader || op == kOpSchema || op == kOpChannel || op == kOpMessage;
      if (wanted && !read_bytes(pos + kRecordHead, len, content)) {
        ++damage.skipped_records;
      } else if (op == kOpHeader) {
        Fields f(content.data(), content.size());
        f.text(profile), f.text(library);
      } else if (op == kOpSchema) {
        add_schema(Fields(content.data(), content.size()));
      } else if (op == kOpChannel) {
        add_channel(Fields(content.data(), content.size()));
      } else if (op == kOpMessage && len >= kMessageFixed) {
        MessageRef r;
        r.channel = static_cast<std::uint16_t>(le(content.data(), 2));
        r.time_ns = le(content.data() + 6, 8);
        r.pos = pos;
        refs.push_back(r);
      }
    }
    pos += kRecordHead + len;
  }
  if (records == 0)
    throw InputError(name + " is damaged beyond reading: no record after its magic");
}

// The records inside a chunk's uncompressed bytes.
void McapFile::Impl::scan_records(const std::uint8_t* p, std::size_t n, std::uint32_t chunk,
                                  std::vector<MessageRef>& found) {
  std::size_t pos = 0;
  while (pos + kRecordHead <= n) {
    const std::uint8_t op = p[pos];
    const std::uint64_t len = le(p + pos + 1, 8);
    if (len > n - pos - kRecordHead) {
      ++damage.skipped_records;
      return;
    }
    const std::uint8_t* c = p + pos + kRecordHead;
    if (op == kOpSchema) add_schema(Fields(c, len));
    if (op == kOpChannel) add_channel(Fields(c, len));
    if (op == kOpMessage) {
      if (len < kMessageFixed) {
        ++damage.skipped_records;
      } else {
        MessageRef r;
        r.channel = static_cast<std::uint16_t>(le(c, 2));
        r.time_ns = le(c + 6, 8);
        r.chunk = chunk;
        r.pos = pos;
        found.push_back(r);
      }
    }
    pos += kRecordHead + len;
  }
}

const std::vector<std::uint8_t>* McapFile::Impl::chunk_bytes(std::uint32_t id) {
  return cache.get(
      id,
      [&](std::vector<std::uint8_t> reuse) {
        const Chunk& c = chunks[id];
        Decompressed d;
        if (c.compression.empty()) {  // read in place: no copy
          d.bytes = std::move(reuse);
          d.complete = c.stored == c.size && read_bytes(c.records_pos, c.stored, d.bytes);
          if (!d.complete) d.bytes.clear();
        } else if (c.stored <= kMaxChunkBytes && read_bytes(c.records_pos, c.stored, stored)) {
          d = decompress_chunk(c.compression, stored.data(), stored.size(), c.size,
                               std::move(reuse));
        }
        // A CRC that does not match condemns the whole chunk: which of its
        // bytes are wrong is not known.
        if (d.complete && c.crc != 0 && crc32_of(d.bytes.data(), d.bytes.size()) != c.crc) d = {};
        return d;
      },
      damage);
}

// A chunk whose message indexes name only known channels and fit in it is
// taken at its index; any other is decompressed and read record by record
// (its channels may be inside it).
void McapFile::Impl::index_chunks() {
  for (std::uint32_t id = 0; id < chunks.size(); ++id) {
    const Chunk& c = chunks[id];
    const bool index_fits =
        c.indexed && std::all_of(c.index.begin(), c.index.end(), [&](const MessageRef& r) {
          return r.pos < c.size && c.size - r.pos >= kRecordHead + kMessageFixed &&
                 by_id.count(r.channel);
        });
    if (index_fits) {
      refs.insert(refs.end(), c.index.begin(), c.index.end());
      continue;
    }
    if (!c.indexed) ++damage.unindexed_chunks;
    if (const auto* bytes = chunk_bytes(id)) scan_records(bytes->data(), bytes->size(), id, refs);
  }
  const auto orphan = [&](const MessageRef& r) { return by_id.count(r.channel) == 0; };
  damage.skipped_records +=
      static_cast<std::uint64_t>(std::count_if(refs.begin(), refs.end(), orphan));
  refs.erase(std::remove_if(refs.begin(), refs.end(), orphan), refs.end());
  for (MessageRef& r : refs) r.seq = seq++;
  for (std::size_t i = 0; i < connections.size(); ++i) {
    const auto s = schema_names.find(schema_of[i]);
    connections[i].type = s == schema_names.end() ? "" : s->second;
  }
}

// The message a reference points to, checked against it.
bool McapFile::Impl::message_at(const MessageRef& ref, std::vector<std::uint8_t>& file_record,
                                const std::uint8_t** data, std::size_t* size,
                                std::uint64_t* log_time_ns) {
  const std::uint8_t* p = nullptr;
  std::uint64_t n = 0;
  if (ref.chunk == kNoChunk) {
    std::uint8_t h[kRecordHead];
    if (!src->read(ref.pos, kRecordHead, h)) return false;
    if (!read_bytes(ref.pos, kRecordHead + le(h + 1, 8), file_record)) return false;
    p = file_record.data(), n = file_record.size();
  } else {
    const auto* bytes = chunk_bytes(ref.chunk);
    if (bytes == nullptr || ref.pos >= bytes->size() || bytes->size() - ref.pos < kRecordHead)
      return false;
    p = bytes->data() + ref.pos;
    n = bytes->size() - ref.pos;
  }
  const std::uint64_t len = le(p + 1, 8);
  if (p[0] != kOpMessage || len > n - kRecordHead || len < kMessageFixed ||
      le(p + kRecordHead, 2) != ref.channel)
    return false;
  *data = p + kRecordHead + kMessageFixed;
  *size = len - kMessageFixed;
  *log_time_ns = le(p + kRecordHead + 6, 8);  // the record's, whatever its index said
  return true;
}

McapFile::McapFile(std::unique_ptr<ByteSource> source, std::string name)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.src = std::move(source);
  m.name = std::move(name);
  std::uint8_t magic[8] = {};
  if (m.src->size() < 8 || !m.src->read(0, 8, magic) ||
      std::memcmp(magic, kMcapMagic.data(), 8) != 0)
    throw InputError(m.name + " is not an MCAP file (it does not begin with MCAP's magic)");
  m.read_footer();
  m.scan_data(kMcapMagic.size(), m.data_end);
  // Without its footer the file was cut (a recorder killed): what was
  // after the cut is lost, however whole the records before it are.
  if (!m.has_footer) m.damage.truncated = true;
  m.index_chunks();
}

McapFile::~McapFile() = default;

const std::vector<BagConnection>& McapFile::connections() const { return impl_->connections; }
const BagDamage& McapFile::damage() const { return impl_->damage; }
std::uint64_t McapFile::message_count() const { return impl_->refs.size(); }

StorageInfo McapFile::storage() const {
  std::vector<std::string> kinds;
  for (const Chunk& c : impl_->chunks) kinds.push_back(c.compression);
  return {"mcap", compression_names(std::move(kinds)), impl_->profile, "", impl_->library};
}

McapFile::TopicCount McapFile::count(std::uint32_t connection_id) const {
  TopicCount c;
  for (const MessageRef& r : impl_->refs) {
    if (r.channel != connection_id) continue;
    const double t = r.time_ns * 1e-9;
    c.first_s = c.count ? std::min(c.first_s, t) : t;
    c.last_s = c.count ? std::max(c.last_s, t) : t;
    ++c.count;
  }
  return c;
}

void McapFile::read(const std::function<bool(const BagConnection&)>& want,
                    const std::function<void(const BagMessage&)>& on_message) {
  Impl& m = *impl_;
  const auto later = [](const MessageRef& a, const MessageRef& b) {
    return a.time_ns != b.time_ns ? a.time_ns > b.time_ns : a.seq > b.seq;
  };
  std::vector<bool> wanted(m.connections.size());
  for (std::size_t i = 0; i < wanted.size(); ++i) wanted[i] = want(m.connections[i]);
  const auto wants = [&](const MessageRef& r) {
    return m.by_id.count(r.channel) && wanted[m.by_id.at(r.channel)];
  };
  std::vector<std::uint8_t> record;
  read_in_order<MessageRef>(
      m.refs, later, wants,
      [&](const MessageRef& ref) {
        const std::uint8_t* data = nullptr;
        std::size_t size = 0;
        std::uint64_t log_time_ns = 0;
        if (!m.message_at(ref, record, &data, &size, &log_time_ns)) return false;
        on_message({log_time_ns * 1e-9, &m.connections[m.by_id.at(ref.channel)], data, size});
        return true;
      },
      [&](std::uint32_t chunk) -> std::optional<std::vector<MessageRef>> {
        const auto* bytes = m.chunk_bytes(chunk);
        if (bytes == nullptr) return std::nullopt;
        std::vector<MessageRef> found;
        m.scan_records(bytes->data(), bytes->size(), chunk, found);
        return found;
      },
      m.seq, m.damage);
}

}  // namespace munes::io
