#include "munes/io/sqlite_file.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "munes/core/error.hpp"

namespace munes::io {
namespace fs = std::filesystem;
namespace {

// A path as an SQLite URI's path: '%', '?' and '#' escaped.
std::string uri_path(const std::string& path) {
  std::string out;
  for (const char c : fs::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#') {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", static_cast<unsigned char>(c));
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) s_ = nullptr;
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return s_ != nullptr; }
  /// SQLITE_ROW, SQLITE_DONE or an error.
  int step() { return s_ ? sqlite3_step(s_) : SQLITE_ERROR; }
  std::int64_t integer(int col) const { return sqlite3_column_int64(s_, col); }
  std::string text(int col) const {
    const auto* t = sqlite3_column_text(s_, col);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  const std::uint8_t* blob(int col, std::size_t& size) const {
    size = static_cast<std::size_t>(sqlite3_column_bytes(s_, col));
    return static_cast<const std::uint8_t*>(sqlite3_column_blob(s_, col));
  }

 private:
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace

struct SqliteFile::Impl {
  std::string name;
  sqlite3* db = nullptr;
  fs::path copy;  ///< a folder holding the file and its write-ahead log, when there was one
  std::vector<BagConnection> connections;
  std::map<std::uint32_t, TopicCount> counts;
  std::uint64_t messages = 0;
  std::string ros_distro;
  BagDamage damage;

  ~Impl() {
    sqlite3_close(db);
    std::error_code ec;
    if (!copy.empty()) fs::remove_all(copy, ec);
  }
  void open(const std::string& path);
  void read_structure();
};

void SqliteFile::Impl::open(const std::string& path) {
  std::string uri = "file:" + uri_path(path) + "?immutable=1";
  std::error_code ec;
  if (fs::exists(path + "-wal", ec) && fs::file_size(path + "-wal", ec) > 0) {
    // Immutable, SQLite would not read the log; the log is applied to a
    // copy instead, never to the recording.
    copy = fs::temp_directory_path() / ("munes_db3_" + std::to_string(::getpid()) + "_" +
                                        std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    fs::create_directories(copy, ec);
    const fs::path db_copy = copy / "bag.db3";
    fs::copy_file(path, db_copy, ec);
    if (!ec) fs::copy_file(path + "-wal", db_copy.string() + "-wal", ec);
    if (ec) throw InputError(name + ": cannot copy it and its write-ahead log: " + ec.message());
    uri = "file:" + uri_path(db_copy.string());
  }
  const int rc = sqlite3_open_v2(uri.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
  if (rc != SQLITE_OK)
    throw InputError(name + " cannot be opened as SQLite: " + sqlite3_errstr(rc));
}

void SqliteFile::Impl::read_structure() {
  Statement topics(db, "SELECT id, name, type, serialization_format FROM topics");
  if (!topics.ok())
    throw InputError(name + " is not a rosbag2 SQLite file (no readable 'topics' table: " +
                     sqlite3_errmsg(db) + ")");
  int rc = 0;
  while ((rc = topics.step()) == SQLITE_ROW) {
    BagConnection c;
    c.id = static_cast<std::uint32_t>(topics.integer(0));
    c.topic = topics.text(1);
    c.type = topics.text(2);
    c.encoding_name = topics.text(3);
    c.encoding = c.encoding_name == "cdr" ? MessageEncoding::kCdr : MessageEncoding::kRos1;
    connections.push_back(std::move(c));
  }
  if (rc != SQLITE_DONE) ++damage.skipped_records;
  Statement n(db,
              "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages "
              "GROUP BY topic_id");
  if (!n.ok())
    throw InputError(name + " is not a rosbag2 SQLite file (no readable 'messages' table: " +
                     sqlite3_errmsg(db) + ")");
  while ((rc = n.step()) == SQLITE_ROW) {
    TopicCount& t = counts[static_cast<std::uint32_t>(n.integer(0))];
    t.count = static_cast<std::uint64_t>(n.integer(1));
    t.first_s = n.integer(2) * 1e-9;
    t.last_s = n.integer(3) * 1e-9;
    messages += t.count;
  }
  // A damaged page: what the count found stands, the read says what it lost.
  if (rc != SQLITE_DONE) damage.truncated = true;
  Statement distro(db, "SELECT ros_distro FROM schema");  // since Humble
  if (distro.ok() && distro.step() == SQLITE_ROW) ros_distro = distro.text(0);
}

SqliteFile::SqliteFile(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->name = "bag '" + path + "'";
  impl_->open(path);
  impl_->read_structure();
}

SqliteFile::~SqliteFile() = default;

const std::vector<BagConnection>& SqliteFile::connections() const { return impl_->connections; }
const BagDamage& SqliteFile::damage() const { return impl_->damage; }
std::uint64_t SqliteFile::message_count() const { return impl_->messages; }

SqliteFile::TopicCount SqliteFile::count(std::uint32_t connection_id) const {
  const auto it = impl_->counts.find(connection_id);
  return it == impl_->counts.end() ? TopicCount{} : it->second;
}

StorageInfo SqliteFile::storage() const { return {"sqlite3", "none", "", impl_->ros_distro, ""}; }

void SqliteFile::read(const std::function<bool(const BagConnection&)>& want,
                      const std::function<void(const BagMessage&)>& on_message) {
  Impl& m = *impl_;
  std::map<std::int64_t, const BagConnection*> wanted;
  for (const BagConnection& c : m.connections)
    if (want(c)) wanted[c.id] = &c;
  if (wanted.empty()) return;
  Statement rows(m.db, "SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id");
  if (!rows.ok()) {
    m.damage.truncated = true;
    return;
  }
  int rc = 0;
  std::uint64_t read = 0;
  while ((rc = rows.step()) == SQLITE_ROW) {
    ++read;
    const auto it = wanted.find(rows.integer(0));
    if (it == wanted.end()) continue;
    std::size_t size = 0;
    const std::uint8_t* data = rows.blob(2, size);
    on_message({rows.integer(1) * 1e-9, it->second, data, size});
  }
  // SQLite found the file damaged there: what was read stands.
  if (rc != SQLITE_DONE) {
    m.damage.truncated = true;
    m.damage.skipped_records += m.messages > read ? m.messages - read : 0;
  }
}

}  // namespace munes::io
