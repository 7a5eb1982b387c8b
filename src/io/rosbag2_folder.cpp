#include "munes/io/rosbag2_folder.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>
#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include "munes/core/error.hpp"

namespace munes::io {
namespace fs = std::filesystem;
namespace {

std::string field(const YAML::Node& n, const char* key) {
  return n && n.IsMap() && n[key] && n[key].IsScalar() ? n[key].as<std::string>() : "";
}

bool storage_name(const std::string& name) {
  for (const char* ext : {".mcap", ".db3", ".mcap.zstd", ".db3.zstd"})
    if (name.ends_with(ext)) return true;
  return false;
}

// The split index rosbag2 puts before the extension (`name_12.mcap`), for
// the order of files found without metadata.
long split_index(const std::string& name) {
  static const std::regex index(R"(_(\d+)\.(mcap|db3)(\.zstd)?$)");
  std::smatch m;
  return std::regex_search(name, m, index) ? std::stol(m[1].str()) : -1;
}

constexpr std::array<std::uint8_t, 4> kZstdMagic{0x28, 0xb5, 0x2f, 0xfd};

// A whole file's zstd frame(s) into `to`; false on damage (what came out
// before it stays).
bool decompress_file(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  std::ofstream out(to, std::ios::binary);
  ZSTD_DStream* z = ZSTD_createDStream();
  std::vector<char> ibuf(ZSTD_DStreamInSize()), obuf(ZSTD_DStreamOutSize());
  std::size_t hint = 1;
  bool ok = true;
  while (in && ok) {
    in.read(ibuf.data(), static_cast<std::streamsize>(ibuf.size()));
    ZSTD_inBuffer i{ibuf.data(), static_cast<std::size_t>(in.gcount()), 0};
    while (i.pos < i.size) {
      ZSTD_outBuffer o{obuf.data(), obuf.size(), 0};
      hint = ZSTD_decompressStream(z, &o, &i);
      if (ZSTD_isError(hint)) {
        ok = false;
        break;
      }
      out.write(obuf.data(), static_cast<std::streamsize>(o.pos));
    }
  }
  ZSTD_freeDStream(z);
  return ok && hint == 0 && static_cast<bool>(out);
}

}  // namespace

Rosbag2Metadata read_rosbag2_metadata(const std::string& folder) {
  Rosbag2Metadata m;
  const std::string path = folder + "/metadata.yaml";
  if (!fs::is_regular_file(path)) return m;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError("'" + path + "' is not YAML: " + e.msg);
  }
  const YAML::Node info = root.IsMap() ? root["rosbag2_bagfile_information"] : YAML::Node();
  if (!info || !info.IsMap())
    throw InputError("'" + path + "' is not rosbag2's: no rosbag2_bagfile_information");
  m.present = true;
  try {
    m.version = info["version"] ? info["version"].as<int>() : 0;
    m.storage_identifier = field(info, "storage_identifier");
    m.compression_format = field(info, "compression_format");
    m.compression_mode = field(info, "compression_mode");
    m.ros_distro = field(info, "ros_distro");
    if (const YAML::Node files = info["relative_file_paths"]; files && files.IsSequence())
      for (const YAML::Node& f : files)
        if (f.IsScalar()) m.relative_file_paths.push_back(f.as<std::string>());
    if (const YAML::Node topics = info["topics_with_message_count"]; topics && topics.IsSequence())
      for (const YAML::Node& t : topics) {
        const YAML::Node meta = t.IsMap() ? t["topic_metadata"] : YAML::Node();
        Rosbag2Topic topic{field(meta, "name"), field(meta, "type"),
                           field(meta, "serialization_format"), 0};
        if (t.IsMap() && t["message_count"])
          topic.message_count = t["message_count"].as<std::uint64_t>();
        m.topics.push_back(std::move(topic));
      }
  } catch (const YAML::Exception& e) {
    throw InputError("'" + path + "': a field of the wrong kind: " + e.msg);
  }
  return m;
}

struct Rosbag2Folder::Impl {
  std::string folder;
  Rosbag2Metadata metadata;
  std::vector<std::unique_ptr<RecordingFile>> files;
  std::vector<std::map<std::uint32_t, std::uint32_t>> ids;  ///< per file: its id -> ours
  std::vector<BagConnection> connections;
  BagDamage damage;         ///< the folder's own: missing files, damaged whole-file or message zstd
  mutable BagDamage total;  ///< its own and every file's
  std::vector<std::string> missing;
  fs::path scratch;                   ///< decompressed files
  std::vector<std::uint8_t> message;  ///< a message decompressed

  ~Impl() {
    files.clear();
    std::error_code ec;
    if (!scratch.empty()) fs::remove_all(scratch, ec);
  }
  std::vector<std::string> storage_files() const;
  std::string plain(const std::string& path);
  void add(std::unique_ptr<RecordingFile> file);
  bool unpack(BagMessage& msg);
};

// compression_mode MESSAGE: each message a zstd frame (a CDR message begins
// 00 0x, never with zstd's magic), decoded into `message`; false, counted,
// when it does not decode.
bool Rosbag2Folder::Impl::unpack(BagMessage& msg) {
  if (msg.size < 4 || !std::equal(kZstdMagic.begin(), kZstdMagic.end(), msg.data)) return true;
  const auto size = ZSTD_getFrameContentSize(msg.data, msg.size);
  constexpr unsigned long long kLargest = 1ull << 30;
  std::size_t got = 0;
  if (size != ZSTD_CONTENTSIZE_ERROR && size != ZSTD_CONTENTSIZE_UNKNOWN && size <= kLargest) {
    message.resize(size);
    got = ZSTD_decompress(message.data(), message.size(), msg.data, msg.size);
  }
  if (size > kLargest || ZSTD_isError(got) || got != size) {
    ++damage.skipped_records;
    return false;
  }
  msg.data = message.data();
  msg.size = message.size();
  return true;
}

// The files to read: metadata's (a path that does not resolve in the folder
// is tried by its name alone: early releases wrote it with the folder's),
// else the storage files found, by split index.
std::vector<std::string> Rosbag2Folder::Impl::storage_files() const {
  std::vector<std::string> out;
  if (metadata.present && !metadata.relative_file_paths.empty()) {
    for (const std::string& p : metadata.relative_file_paths) {
      fs::path f = fs::path(folder) / p;
      if (!fs::exists(f)) f = fs::path(folder) / fs::path(p).filename();
      out.push_back(f.string());
    }
    return out;
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file() && storage_name(e.path().filename().string()))
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) {
    const long ia = split_index(a), ib = split_index(b);
    return ia != ib ? ia < ib : a < b;
  });
  return out;
}

// A file compressed whole, decompressed into the scratch folder.
std::string Rosbag2Folder::Impl::plain(const std::string& path) {
  if (!path.ends_with(".zstd")) return path;
  if (scratch.empty()) {
    scratch = fs::temp_directory_path() / ("munes_rosbag2_" + std::to_string(::getpid()) + "_" +
                                           std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    fs::create_directories(scratch);
  }
  const std::string name = fs::path(path).filename().string();
  const std::string to = (scratch / name.substr(0, name.size() - 5)).string();
  if (!decompress_file(path, to)) damage.truncated = true;  // what decompressed is read
  return to;
}

void Rosbag2Folder::Impl::add(std::unique_ptr<RecordingFile> file) {
  std::map<std::uint32_t, std::uint32_t> mine;
  for (const BagConnection& c : file->connections()) {
    auto same = std::find_if(connections.begin(), connections.end(), [&](const BagConnection& o) {
      return o.topic == c.topic && o.type == c.type;
    });
    if (same == connections.end()) {
      BagConnection ours = c;
      ours.id = static_cast<std::uint32_t>(connections.size());
      connections.push_back(ours);
      same = connections.end() - 1;
    }
    mine[c.id] = same->id;
  }
  ids.push_back(std::move(mine));
  files.push_back(std::move(file));
}

Rosbag2Folder::Rosbag2Folder(const std::string& folder) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.folder = folder;
  m.metadata = read_rosbag2_metadata(folder);
  for (const std::string& path : m.storage_files()) {
    if (!fs::is_regular_file(path)) {
      m.missing.push_back(fs::path(path).filename().string());
      ++m.damage.missing_files;
      continue;
    }
    m.add(open_recording(m.plain(path)));
  }
  if (m.files.empty())
    throw InputError("bag folder '" + folder + "' holds no storage file munes reads (.mcap, .db3)" +
                     (m.missing.empty()
                          ? std::string()
                          : ": metadata.yaml names " + m.missing.front() + ", which is missing"));
}

Rosbag2Folder::~Rosbag2Folder() = default;

const std::vector<BagConnection>& Rosbag2Folder::connections() const { return impl_->connections; }
const BagDamage& Rosbag2Folder::damage() const {
  impl_->total = impl_->damage;
  for (const auto& f : impl_->files) impl_->total += f->damage();
  return impl_->total;
}

std::uint64_t Rosbag2Folder::message_count() const {
  std::uint64_t n = 0;
  for (const auto& f : impl_->files) n += f->message_count();
  return n;
}

Rosbag2Folder::TopicCount Rosbag2Folder::count(std::uint32_t connection_id) const {
  TopicCount sum;
  for (std::size_t i = 0; i < impl_->files.size(); ++i)
    for (const auto& [theirs, ours] : impl_->ids[i]) {
      if (ours != connection_id) continue;
      const TopicCount c = impl_->files[i]->count(theirs);
      if (c.count == 0) continue;
      sum.first_s = sum.count ? std::min(sum.first_s, c.first_s) : c.first_s;
      sum.last_s = sum.count ? std::max(sum.last_s, c.last_s) : c.last_s;
      sum.count += c.count;
    }
  return sum;
}

StorageInfo Rosbag2Folder::storage() const {
  StorageInfo s = impl_->files.front()->storage();
  for (const auto& f : impl_->files)
    if (s.ros_distro.empty()) s.ros_distro = f->storage().ros_distro;
  const Rosbag2Metadata& md = impl_->metadata;
  if (!md.storage_identifier.empty()) s.format = md.storage_identifier;
  if (!md.compression_format.empty())
    s.compression = md.compression_format + " (" + md.compression_mode + ")";
  if (!md.ros_distro.empty()) s.ros_distro = md.ros_distro;
  return s;
}

void Rosbag2Folder::read(const std::function<bool(const BagConnection&)>& want,
                         const std::function<void(const BagMessage&)>& on_message) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < m.files.size(); ++i) {
    RecordingFile& f = *m.files[i];
    const auto& ids = m.ids[i];
    f.read([&](const BagConnection& c) { return want(m.connections[ids.at(c.id)]); },
           [&](const BagMessage& msg) {
             BagMessage ours = msg;
             ours.connection = &m.connections[ids.at(msg.connection->id)];
             if (m.unpack(ours)) on_message(ours);
           });
  }
}

}  // namespace munes::io
