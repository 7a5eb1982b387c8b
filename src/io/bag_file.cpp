// ROS bag format 2.0: a "#ROSBAG V2.0\n" line, then records, each
//   header_len (u32) | header fields (u32 len, "name=value") | data_len (u32) | data
// The header's `op` names the record: 0x02 message, 0x03 bag header, 0x04
// index data, 0x05 chunk (records 0x02/0x07, maybe compressed), 0x06 chunk
// info, 0x07 connection. Integers are little-endian, times u32 s + u32 ns.
#include "munes/io/bag_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <list>
#include <map>
#include <optional>
#include <queue>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "chunked_reading.hpp"
#include "munes/core/error.hpp"
#include "munes/io/input_file.hpp"

namespace munes::io {
namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
constexpr std::uint8_t kOpMessage = 0x02, kOpBagHeader = 0x03, kOpIndex = 0x04, kOpChunk = 0x05,
                       kOpChunkInfo = 0x06, kOpConnection = 0x07;
// A record header holds a few short fields; a connection's definition is
// in its data. Longer claims are damage, not a header to allocate.
constexpr std::uint32_t kMaxHeaderBytes = 1u << 16;
// A chunk is what a recorder buffers before writing (768 KiB by default);
// a claim above this is damage, not memory to allocate.
constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;
// How far before an `op=` field a record may start when searching for the
// next record after damage (the fields a writer puts before `op`).
constexpr std::uint64_t kMaxFieldsBeforeOp = 512;

std::uint32_t u32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}
double bag_time(const std::uint8_t* p) { return u32(p) + u32(p + 4) * 1e-9; }

// ------------------------------------------------------------ byte sources

class FileSource final : public ByteSource {
 public:
  FileSource(int fd, std::uint64_t size) : fd_(fd), size_(size) {}
  ~FileSource() override { ::close(fd_); }
  std::uint64_t size() const override { return size_; }
  bool read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const override {
    if (offset > size_ || n > size_ - offset) return false;
    while (n > 0) {
      const ssize_t got = ::pread(fd_, out, n, static_cast<off_t>(offset));
      if (got <= 0) return false;
      out += got;
      offset += static_cast<std::uint64_t>(got);
      n -= static_cast<std::size_t>(got);
    }
    return true;
  }

 private:
  int fd_;
  std::uint64_t size_;
};

class SpanSource final : public ByteSource {
 public:
  SpanSource(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint64_t size() const override { return size_; }
  bool read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const override {
    if (offset > size_ || n > size_ - offset) return false;
    if (n > 0) std::memcpy(out, data_ + offset, n);
    return true;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

class MemorySource final : public ByteSource {
 public:
  explicit MemorySource(std::vector<std::uint8_t> bytes)
      : bytes_(std::move(bytes)), span_(bytes_.data(), bytes_.size()) {}
  std::uint64_t size() const override { return bytes_.size(); }
  bool read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const override {
    return span_.read(offset, n, out);
  }

 private:
  std::vector<std::uint8_t> bytes_;
  SpanSource span_;
};

// ------------------------------------------------------------ record heads

using Fields = std::map<std::string, std::string, std::less<>>;

bool parse_fields(const std::uint8_t* p, std::size_t n, Fields& out) {
  out.clear();
  std::size_t i = 0;
  while (i < n) {
    if (n - i < 4) return false;
    const std::uint32_t len = u32(p + i);
    i += 4;
    if (len > n - i) return false;
    const auto* begin = reinterpret_cast<const char*>(p + i);
    const void* eq = std::memchr(begin, '=', len);
    if (eq == nullptr || eq == begin) return false;
    const auto name_len = static_cast<std::size_t>(static_cast<const char*>(eq) - begin);
    out.emplace(std::string(begin, name_len),
                std::string(begin + name_len + 1, len - name_len - 1));
    i += len;
  }
  return true;
}

bool field_u32(const Fields& f, std::string_view name, std::uint32_t& v) {
  const auto it = f.find(name);
  if (it == f.end() || it->second.size() != 4) return false;
  v = u32(reinterpret_cast<const std::uint8_t*>(it->second.data()));
  return true;
}
bool field_time(const Fields& f, std::string_view name, double& v) {
  const auto it = f.find(name);
  if (it == f.end() || it->second.size() != 8) return false;
  v = bag_time(reinterpret_cast<const std::uint8_t*>(it->second.data()));
  return true;
}

struct RecordHead {
  Fields fields;
  std::uint8_t op = 0;
  std::uint64_t data_pos = 0;
  std::uint32_t data_len = 0;
  std::uint64_t end() const { return data_pos + data_len; }
};

// The head of the record at `pos` of `src`, checked to lie before `limit`
// (its data may run past it: the caller decides what a cut record is worth).
bool read_head(const ByteSource& src, std::uint64_t pos, std::uint64_t limit, RecordHead& h) {
  std::uint8_t len4[4];
  if (pos > limit || limit - pos < 8 || !src.read(pos, 4, len4)) return false;
  const std::uint32_t header_len = u32(len4);
  if (header_len > kMaxHeaderBytes || header_len > limit - pos - 8) return false;
  std::vector<std::uint8_t> header(header_len + 4);
  if (!src.read(pos + 4, header.size(), header.data())) return false;
  if (!parse_fields(header.data(), header_len, h.fields)) return false;
  const auto op = h.fields.find("op");
  if (op == h.fields.end() || op->second.size() != 1) return false;
  h.op = static_cast<std::uint8_t>(op->second[0]);
  h.data_len = u32(header.data() + header_len);
  h.data_pos = pos + 8 + header_len;
  return true;
}

// A head whose fields are those its op needs and whose data fits before
// `limit` (a chunk may be cut by the end of the file).
bool plausible(const RecordHead& h, std::uint64_t limit) {
  std::uint32_t u;
  double t;
  const bool fits = h.end() <= limit;
  switch (h.op) {
    case kOpMessage:
      return fits && field_u32(h.fields, "conn", u) && field_time(h.fields, "time", t);
    case kOpConnection:
      return fits && field_u32(h.fields, "conn", u) && h.fields.count("topic");
    case kOpChunk:
      return h.fields.count("compression") && field_u32(h.fields, "size", u);
    default:
      return fits;
  }
}

// The start of the next plausible record of an op in `ops` after `from`
// (searching for its `op=` field), or `limit` when there is none.
std::uint64_t find_record(const ByteSource& src, std::uint64_t from, std::uint64_t limit,
                          std::string_view ops) {
  constexpr std::size_t kWindow = 1 << 20;
  if (from >= limit) return limit;
  std::vector<std::uint8_t> buf(std::min<std::uint64_t>(kWindow, limit - from) + 8);
  for (std::uint64_t w = from; w + 8 < limit; w += kWindow) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kWindow + 8, limit - w));
    if (!src.read(w, n, buf.data())) return limit;
    for (std::size_t i = 4; i + 4 <= n; ++i) {
      // A field "op=X" is 4 bytes long: its length prefix is 4.
      if (buf[i] != 'o' || buf[i + 1] != 'p' || buf[i + 2] != '=' || u32(&buf[i - 4]) != 4 ||
          ops.find(static_cast<char>(buf[i + 3])) == std::string_view::npos)
        continue;
      const std::uint64_t op_field = w + i - 4;
      if (op_field < from + 4) continue;  // no room for a header length before it
      const std::uint64_t lowest =
          op_field >= from + 4 + kMaxFieldsBeforeOp ? op_field - 4 - kMaxFieldsBeforeOp : from;
      for (std::uint64_t r = op_field - 4;; --r) {
        RecordHead h;
        if (read_head(src, r, limit, h) && plausible(h, limit) && op_field < h.data_pos) return r;
        if (r == lowest) break;
      }
    }
  }
  return limit;
}

// ------------------------------------------------------------ structure

struct MessageRef {
  double time_s;
  std::uint64_t pos;    ///< record start: in the file, or in the decompressed chunk
  std::uint32_t chunk;  ///< kNoChunk: `pos` is in the file
  std::uint32_t conn;
  std::uint64_t seq;        ///< order found, for a stable sort
  bool from_index = false;  ///< taken from the chunk's index, not found in it
};

struct Chunk {
  std::string compression;
  std::uint64_t data_pos = 0;  ///< in the file
  std::uint64_t stored = 0;    ///< bytes in the file (fewer when cut)
  std::uint32_t size = 0;      ///< decompressed bytes its header claims
  bool cut = false;
  std::vector<MessageRef> index;  ///< from its index records
  bool in_file() const { return compression == "none"; }
};

}  // namespace

struct BagFile::Impl {
  std::unique_ptr<ByteSource> src;
  std::string name;
  std::vector<BagConnection> connections;
  std::unordered_map<std::uint32_t, std::size_t> by_id;
  std::vector<Chunk> chunks;
  std::vector<MessageRef> refs;
  BagDamage damage;
  std::uint64_t seq = 0;
  ChunkCache cache;
  std::vector<std::uint8_t> stored;  ///< a compressed chunk as read, reused

  void scan_file();
  void add_connection(const RecordHead& h, const ByteSource& s);
  void add_chunk(const RecordHead& h);
  void add_index(const RecordHead& h, std::uint32_t chunk);
  void scan_records(const ByteSource& s, std::uint64_t from, std::uint64_t to, std::uint32_t chunk,
                    std::vector<MessageRef>& out);
  void index_chunks();
  const std::vector<std::uint8_t>* chunk_bytes(std::uint32_t chunk);
  bool message_at(const MessageRef& ref, RecordHead& h, std::vector<std::uint8_t>& data);
};

void BagFile::Impl::add_connection(const RecordHead& h, const ByteSource& s) {
  std::uint32_t id = 0;
  if (!field_u32(h.fields, "conn", id)) return void(++damage.skipped_records);
  if (by_id.count(id)) return;  // each connection is written in a chunk and in the index
  std::vector<std::uint8_t> data(h.data_len);
  Fields f;
  if (!s.read(h.data_pos, data.size(), data.data()) || !parse_fields(data.data(), data.size(), f))
    return void(++damage.skipped_records);
  BagConnection c;
  c.id = id;
  c.topic = h.fields.find("topic")->second;
  auto get = [&](const char* key) {
    const auto it = f.find(key);
    return it == f.end() ? std::string() : it->second;
  };
  c.type = get("type");
  c.md5sum = get("md5sum");
  c.callerid = get("callerid");
  c.latching = get("latching") == "1";
  by_id.emplace(id, connections.size());
  connections.push_back(std::move(c));
}

void BagFile::Impl::add_chunk(const RecordHead& h) {
  Chunk c;
  c.compression = h.fields.find("compression")->second;
  field_u32(h.fields, "size", c.size);
  c.data_pos = h.data_pos;
  c.cut = h.end() > src->size();
  c.stored = c.cut ? src->size() - h.data_pos : h.data_len;
  chunks.push_back(std::move(c));
}

// Index data (op 0x04, version 1): `count` entries of time (8 bytes) and
// the offset (u32) of a message record in the chunk's decompressed data.
void BagFile::Impl::add_index(const RecordHead& h, std::uint32_t chunk) {
  std::uint32_t ver = 0, conn = 0, count = 0;
  if (!field_u32(h.fields, "ver", ver) || !field_u32(h.fields, "conn", conn) ||
      !field_u32(h.fields, "count", count) || ver != 1 || std::uint64_t(count) * 12 != h.data_len)
    return void(++damage.skipped_records);
  std::vector<std::uint8_t> data(h.data_len);
  if (!src->read(h.data_pos, data.size(), data.data())) return void(++damage.skipped_records);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::uint8_t* e = data.data() + 12 * std::size_t(i);
    chunks[chunk].index.push_back({bag_time(e), u32(e + 8), chunk, conn, 0, true});
  }
}

// Every message and connection record in [from, to) of `s`, passing over
// damaged bytes to the next record that reads.
void BagFile::Impl::scan_records(const ByteSource& s, std::uint64_t from, std::uint64_t to,
                                 std::uint32_t chunk, std::vector<MessageRef>& out) {
  std::uint64_t pos = from;
  while (pos + 8 <= to) {
    RecordHead h;
    if (!read_head(s, pos, to, h) || !plausible(h, to)) {
      const std::uint64_t next = find_record(s, pos + 1, to, "\x02\x07");
      ++damage.skipped_records;
      damage.skipped_bytes += next - pos;
      pos = next;
      continue;
    }
    if (h.op == kOpMessage) {
      MessageRef r{0, pos, chunk, 0, 0};
      field_u32(h.fields, "conn", r.conn);
      field_time(h.fields, "time", r.time_s);
      out.push_back(r);
    } else if (h.op == kOpConnection) {
      add_connection(h, s);
    }
    pos = h.end();
  }
}

void BagFile::Impl::scan_file() {
  std::uint32_t last_chunk = kNoChunk;  // index records belong to the chunk just before
  std::uint64_t pos = kMagic.size();
  const std::uint64_t size = src->size();
  std::uint64_t records = 0;
  while (pos + 8 <= size) {
    RecordHead h;
    if (!read_head(*src, pos, size, h) || !plausible(h, size)) {
      const std::uint64_t next = find_record(*src, pos + 1, size, "\x02\x05\x07");
      ++damage.skipped_records;
      damage.skipped_bytes += next - pos;
      pos = next;
      last_chunk = kNoChunk;
      continue;
    }
    switch (h.op) {
      case kOpChunk:
        if (h.end() > size) {
          // Cut by the end of the file (a recorder killed while writing) or
          // its length damaged: a compressed chunk gives what decompresses,
          // the records of a chunk in the file are read one by one.
          damage.truncated = true;
          if (h.fields.find("compression")->second != "none") add_chunk(h);
          pos = find_record(*src, h.data_pos, size, "\x02\x05\x07");
          last_chunk = kNoChunk;
          continue;
        }
        add_chunk(h);
        last_chunk = static_cast<std::uint32_t>(chunks.size() - 1);
        break;
      case kOpIndex:
        if (last_chunk != kNoChunk) add_index(h, last_chunk);
        break;
      case kOpConnection:
        add_connection(h, *src);
        break;
      case kOpMessage: {
        // A message outside a chunk: one whose chunk's head was damaged.
        std::vector<MessageRef> found;
        scan_records(*src, pos, h.end(), kNoChunk, found);
        refs.insert(refs.end(), found.begin(), found.end());
        break;
      }
      case kOpBagHeader:
      case kOpChunkInfo:
      default:
        break;
    }
    ++records;
    pos = h.end();
  }
  if (pos < size) {  // bytes too few for a record: the file was cut
    damage.truncated = true;
    damage.skipped_bytes += size - pos;
  }
  if (records == 0 && size > kMagic.size())
    throw InputError(name + " is damaged beyond reading: no record after its '#ROSBAG V2.0' line");
}

const std::vector<std::uint8_t>* BagFile::Impl::chunk_bytes(std::uint32_t id) {
  return cache.get(
      id,
      [&](std::vector<std::uint8_t> reuse) {
        const Chunk& c = chunks[id];
        Decompressed d;
        if (c.size <= kMaxChunkBytes && c.stored <= kMaxChunkBytes) {
          stored.resize(c.stored);
          if (src->read(c.data_pos, stored.size(), stored.data()))
            d = decompress_chunk(c.compression, stored.data(), stored.size(), c.size,
                                 std::move(reuse));
        }
        return d;  // what decoded before damage is still read
      },
      damage);
}

// Where a chunk's index is missing, or does not fit the chunk, its records
// are found by reading it. A chunk in the file needs no decompression, so
// its records are always read: the index is trusted only where it saves
// decompressing a chunk twice.
void BagFile::Impl::index_chunks() {
  for (std::uint32_t id = 0; id < chunks.size(); ++id) {
    Chunk& c = chunks[id];
    const bool index_fits =
        !c.index.empty() && std::all_of(c.index.begin(), c.index.end(), [&](const MessageRef& r) {
          return r.pos + 8 <= c.size && by_id.count(r.conn);
        });
    if (!c.in_file() && index_fits && !c.cut) {
      refs.insert(refs.end(), c.index.begin(), c.index.end());
      continue;
    }
    if (!c.in_file()) ++damage.unindexed_chunks;
    std::vector<MessageRef> found;
    if (c.in_file()) {
      scan_records(*src, c.data_pos, c.data_pos + c.stored, id, found);
    } else if (const auto* bytes = chunk_bytes(id)) {
      const SpanSource s(bytes->data(), bytes->size());
      scan_records(s, 0, bytes->size(), id, found);
    }
    if (c.in_file())
      for (MessageRef& r : found) r.chunk = kNoChunk;  // positions are in the file
    refs.insert(refs.end(), found.begin(), found.end());
  }
  // A message of a connection whose record was lost cannot be decoded.
  const auto orphan = [&](const MessageRef& r) { return by_id.count(r.conn) == 0; };
  const auto orphans = std::count_if(refs.begin(), refs.end(), orphan);
  damage.skipped_records += static_cast<std::uint64_t>(orphans);
  refs.erase(std::remove_if(refs.begin(), refs.end(), orphan), refs.end());
  for (MessageRef& r : refs) r.seq = seq++;
}

// The message record a reference points to, checked against the reference.
bool BagFile::Impl::message_at(const MessageRef& ref, RecordHead& h,
                               std::vector<std::uint8_t>& data) {
  const ByteSource* s = src.get();
  std::optional<SpanSource> span;
  if (ref.chunk != kNoChunk) {
    const auto* bytes = chunk_bytes(ref.chunk);
    if (bytes == nullptr) return false;
    span.emplace(bytes->data(), bytes->size());
    s = &*span;
  }
  std::uint32_t conn = 0;
  double t = 0;
  if (!read_head(*s, ref.pos, s->size(), h) || h.op != kOpMessage || h.end() > s->size() ||
      !field_u32(h.fields, "conn", conn) || conn != ref.conn || !field_time(h.fields, "time", t))
    return false;
  data.resize(h.data_len);
  return s->read(h.data_pos, data.size(), data.data());
}

// ------------------------------------------------------------ public

std::unique_ptr<ByteSource> open_file_source(const std::string& path) {
  check_input_file(path, "bag '" + path + "'");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError("bag '" + path + "' cannot be opened: " + std::strerror(errno));
  const off_t size = ::lseek(fd, 0, SEEK_END);
  if (size < 0) {
    ::close(fd);
    throw InputError("bag '" + path + "' cannot be read");
  }
  return std::make_unique<FileSource>(fd, static_cast<std::uint64_t>(size));
}

std::unique_ptr<ByteSource> memory_source(std::vector<std::uint8_t> bytes) {
  return std::make_unique<MemorySource>(std::move(bytes));
}

BagFile::BagFile(std::unique_ptr<ByteSource> source, std::string name)
    : impl_(std::make_unique<Impl>()) {
  impl_->src = std::move(source);
  impl_->name = std::move(name);
  const std::uint64_t size = impl_->src->size();
  std::string head(kMagic.size(), '\0');
  const bool whole = impl_->src->read(0, std::min<std::uint64_t>(size, head.size()),
                                      reinterpret_cast<std::uint8_t*>(head.data()));
  if (!whole || size < kMagic.size() || head != kMagic) {
    const std::string first = head.substr(0, head.find('\n'));
    if (head.rfind("#ROSBAG V", 0) == 0)
      throw InputError(impl_->name + ": bag format " + first.substr(8) +
                       " is not supported (only 2.0, what ROS1 writes since 2010)");
    throw InputError(impl_->name + " is not a ROS bag (it does not begin with '#ROSBAG V2.0')");
  }
  impl_->scan_file();
  impl_->index_chunks();
}

BagFile::~BagFile() = default;

const std::vector<BagConnection>& BagFile::connections() const { return impl_->connections; }
const BagDamage& BagFile::damage() const { return impl_->damage; }

StorageInfo BagFile::storage() const {
  std::vector<std::string> kinds;
  for (const Chunk& c : impl_->chunks) kinds.push_back(c.compression);
  return {"ros1", compression_names(std::move(kinds)), "", "", ""};
}
std::uint64_t BagFile::message_count() const { return impl_->refs.size(); }

BagFile::TopicCount BagFile::count(std::uint32_t connection_id) const {
  TopicCount c;
  for (const MessageRef& r : impl_->refs) {
    if (r.conn != connection_id) continue;
    c.first_s = c.count ? std::min(c.first_s, r.time_s) : r.time_s;
    c.last_s = c.count ? std::max(c.last_s, r.time_s) : r.time_s;
    ++c.count;
  }
  return c;
}

void BagFile::read(const std::function<bool(const BagConnection&)>& want,
                   const std::function<void(const BagMessage&)>& on_message) {
  Impl& m = *impl_;
  const auto later = [](const MessageRef& a, const MessageRef& b) {
    return a.time_s != b.time_s ? a.time_s > b.time_s : a.seq > b.seq;
  };
  std::vector<bool> wanted(m.connections.size());
  for (std::size_t i = 0; i < wanted.size(); ++i) wanted[i] = want(m.connections[i]);
  const auto wants = [&](const MessageRef& r) {
    return m.by_id.count(r.conn) && wanted[m.by_id.at(r.conn)];
  };
  RecordHead h;
  std::vector<std::uint8_t> data;
  read_in_order<MessageRef>(
      m.refs, later, wants,
      [&](const MessageRef& ref) {
        if (!m.message_at(ref, h, data)) return false;
        double t = ref.time_s;
        field_time(h.fields, "time", t);
        on_message({t, &m.connections[m.by_id.at(ref.conn)], data.data(), data.size()});
        return true;
      },
      [&](std::uint32_t chunk) -> std::optional<std::vector<MessageRef>> {
        const auto* bytes = m.chunk_bytes(chunk);
        if (bytes == nullptr) return std::nullopt;
        std::vector<MessageRef> found;
        const SpanSource s(bytes->data(), bytes->size());
        m.scan_records(s, 0, bytes->size(), chunk, found);
        return found;
      },
      m.seq, m.damage);
}

}  // namespace munes::io
