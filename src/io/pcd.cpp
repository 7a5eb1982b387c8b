// PCD file reading and writing. Header keywords follow PCL's documentation of
// the format (v0.7; v0.6 files lack VIEWPOINT and may lack COUNT).
#include "munes/io/pcd.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "munes/core/error.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/input_file.hpp"
#include "munes/io/lzf.hpp"
#include "pcd_field_type.hpp"

namespace munes::io {

namespace {

enum class DataKind { kAscii, kBinary, kBinaryCompressed };

struct Header {
  std::vector<std::string> names, types;
  std::vector<int> sizes, counts;
  std::optional<std::size_t> width, height, points;
  std::string viewpoint = "0 0 0 1 0 0 0";
  DataKind kind = DataKind::kBinary;
  std::size_t data_offset = 0;  ///< first byte after the DATA line
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

std::size_t parse_count(std::string_view word, const std::string& where) {
  std::size_t v = 0;
  auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || end != word.data() + word.size())
    throw InputError(where + ": '" + std::string(word) + "' is not a non-negative integer");
  return v;
}

Header parse_header(const std::string& bytes, const std::string& what) {
  Header h;
  bool have_data = false;
  std::size_t pos = 0;
  for (int line_no = 1; pos < bytes.size() && !have_data; ++line_no) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    std::string_view line(bytes.data() + pos, eol - pos);
    pos = eol + 1;
    const std::string where = what + " header line " + std::to_string(line_no);
    if (line.size() > 4096) throw InputError(where + ": too long; not a PCD header");
    const auto words = split_words(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string key(words[0]);
    const std::vector<std::string_view> args(words.begin() + 1, words.end());
    auto counts = [&] {
      std::vector<int> v;
      for (auto w : args) v.push_back(static_cast<int>(parse_count(w, where)));
      return v;
    };
    auto single = [&] {
      if (args.size() != 1) throw InputError(where + ": " + key + " takes one value");
      return parse_count(args[0], where);
    };
    if (key == "VERSION") {
    } else if (key == "FIELDS" || key == "COLUMNS") {
      for (auto w : args) h.names.emplace_back(w);
    } else if (key == "SIZE") {
      h.sizes = counts();
    } else if (key == "TYPE") {
      for (auto w : args) h.types.emplace_back(w);
    } else if (key == "COUNT") {
      h.counts = counts();
    } else if (key == "WIDTH") {
      h.width = single();
    } else if (key == "HEIGHT") {
      h.height = single();
    } else if (key == "POINTS") {
      h.points = single();
    } else if (key == "VIEWPOINT") {
      std::string v;
      for (auto w : args) {
        if (!v.empty()) v += ' ';
        v += w;
      }
      h.viewpoint = v;
    } else if (key == "DATA") {
      if (args.size() != 1) throw InputError(where + ": DATA takes one value");
      if (args[0] == "ascii")
        h.kind = DataKind::kAscii;
      else if (args[0] == "binary")
        h.kind = DataKind::kBinary;
      else if (args[0] == "binary_compressed")
        h.kind = DataKind::kBinaryCompressed;
      else
        throw InputError(where + ": unknown DATA encoding '" + std::string(args[0]) + "'");
      have_data = true;
    } else {
      std::string shown = key.substr(0, 40);
      for (char& c : shown)
        if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
      throw InputError(where + ": unknown keyword '" + shown + "'; not a PCD file?");
    }
  }
  if (!have_data) throw InputError(what + ": header has no DATA line");
  h.data_offset = std::min(pos, bytes.size());
  const std::size_t n = h.names.size();
  if (n == 0) throw InputError(what + ": header has no FIELDS");
  if (h.sizes.size() != n)
    throw InputError(what + ": SIZE has " + std::to_string(h.sizes.size()) + " values for " +
                     std::to_string(n) + " fields");
  if (h.types.empty()) h.types.assign(n, "F");
  if (h.counts.empty()) h.counts.assign(n, 1);
  if (h.types.size() != n || h.counts.size() != n)
    throw InputError(what + ": TYPE or COUNT does not list one value per field");
  if (!h.width && !h.points) throw InputError(what + ": header has neither WIDTH nor POINTS");
  if (!h.height) h.height = 1;
  if (!h.width) h.width = *h.points / std::max<std::size_t>(*h.height, 1);
  if (!h.points) h.points = *h.width * *h.height;
  if (*h.points != *h.width * *h.height)
    throw InputError(what + ": POINTS " + std::to_string(*h.points) + " is not WIDTH * HEIGHT " +
                     std::to_string(*h.width) + " * " + std::to_string(*h.height));
  return h;
}

PcdCloud empty_cloud(const Header& h, const std::string& what) {
  PcdCloud cloud;
  for (std::size_t k = 0; k < h.names.size(); ++k) {
    if (h.types[k].size() != 1) throw InputError(what + ": bad TYPE '" + h.types[k] + "'");
    try {
      cloud.add_field(h.names[k], h.types[k][0], h.sizes[k], h.counts[k]);
    } catch (const InputError& e) {
      throw InputError(what + ": " + e.what());
    }
  }
  return cloud;
}

/// Parses one ascii value into `out` as the field's type. Integer fields
/// also accept integral values written as floats ("3.0").
bool parse_value(std::string_view word, const PcdField& f, std::uint8_t* out) {
  if (!word.empty() && word[0] == '+') word.remove_prefix(1);
  const char* b = word.data();
  const char* e = word.data() + word.size();
  return detail::with_field_type(f.type, f.size, [&](auto tag) {
    using T = decltype(tag);
    T v{};
    auto [end, ec] = std::from_chars(b, e, v);
    if constexpr (!std::is_floating_point_v<T>) {
      if (ec != std::errc() || end != e) {
        double d = 0;
        auto [dend, dec] = std::from_chars(b, e, d);
        if (dec != std::errc() || dend != e || d != std::floor(d) ||
            d < static_cast<double>(std::numeric_limits<T>::lowest()) ||
            d > static_cast<double>(std::numeric_limits<T>::max()))
          return false;
        v = static_cast<T>(d);
        ec = std::errc();
        end = e;
      }
    }
    if (ec != std::errc() || end != e) return false;
    std::memcpy(out, &v, sizeof v);
    return true;
  });
}

void read_ascii(const std::string& bytes, const Header& h, PcdCloud& cloud,
                const std::string& what) {
  std::size_t values_per_point = 0;
  for (int c : h.counts) values_per_point += c;
  std::size_t pos = h.data_offset;
  std::size_t point = 0;
  for (std::size_t line_no = 1; point < cloud.size() && pos < bytes.size(); ++line_no) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    const auto words = split_words(std::string_view(bytes.data() + pos, eol - pos));
    pos = eol + 1;
    if (words.empty() || words[0][0] == '#') continue;
    const std::string where = what + " data line " + std::to_string(line_no);
    if (words.size() != values_per_point)
      throw InputError(where + ": " + std::to_string(words.size()) + " values, expected " +
                       std::to_string(values_per_point));
    std::uint8_t* row = cloud.data().data() + point * cloud.point_step();
    std::size_t w = 0;
    for (const PcdField& f : cloud.fields())
      for (int c = 0; c < f.count; ++c, ++w)
        if (!parse_value(words[w], f, row + f.offset + c * f.size))
          throw InputError(where + ": '" + std::string(words[w]) + "' is not a valid " + f.type +
                           std::to_string(f.size) + " value for field '" + f.name + "'");
    ++point;
  }
  if (point < cloud.size())
    throw InputError(what + ": truncated, ascii data has " + std::to_string(point) +
                     " points, header says " + std::to_string(cloud.size()));
}

void read_binary(const std::string& bytes, const Header& h, PcdCloud& cloud,
                 const std::string& what) {
  const std::size_t need = cloud.data().size();
  const std::size_t have = bytes.size() - h.data_offset;
  if (have < need)
    throw InputError(what + ": truncated, binary data has " + std::to_string(have) +
                     " bytes, header says " + std::to_string(cloud.size()) + " points of " +
                     std::to_string(cloud.point_step()) + " bytes");
  std::memcpy(cloud.data().data(), bytes.data() + h.data_offset, need);
}

// binary_compressed: two uint32 (compressed and raw size), then LZF data that
// expands to the fields one after another (all x, then all y, ...).
void read_compressed(const std::string& bytes, const Header& h, PcdCloud& cloud,
                     const std::string& what) {
  const std::size_t have = bytes.size() - h.data_offset;
  if (have < 8) throw InputError(what + ": truncated, binary_compressed data has no size words");
  std::uint32_t packed_size = 0, raw_size = 0;
  std::memcpy(&packed_size, bytes.data() + h.data_offset, 4);
  std::memcpy(&raw_size, bytes.data() + h.data_offset + 4, 4);
  if (have - 8 < packed_size)
    throw InputError(what + ": truncated, binary_compressed data has " + std::to_string(have - 8) +
                     " bytes, header says " + std::to_string(packed_size));
  if (raw_size != cloud.data().size())
    throw InputError(what + ": binary_compressed data expands to " + std::to_string(raw_size) +
                     " bytes, the fields need " + std::to_string(cloud.data().size()));
  std::vector<std::uint8_t> columns;
  try {
    columns =
        lzf_decompress(reinterpret_cast<const std::uint8_t*>(bytes.data()) + h.data_offset + 8,
                       packed_size, raw_size);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
  const std::size_t n = cloud.size();
  std::size_t column_start = 0;
  for (const PcdField& f : cloud.fields()) {
    const std::size_t width = static_cast<std::size_t>(f.size) * f.count;
    for (std::size_t i = 0; i < n; ++i)
      std::memcpy(cloud.data().data() + i * cloud.point_step() + f.offset,
                  columns.data() + column_start + i * width, width);
    column_start += n * width;
  }
}

void write_ascii_value(std::ostream& out, const PcdField& f, const std::uint8_t* p) {
  char text[64];
  const auto end = detail::with_field_type(f.type, f.size, [&](auto tag) {
    decltype(tag) v;
    std::memcpy(&v, p, sizeof v);
    return std::to_chars(text, text + sizeof text, v).ptr;  // shortest exact form
  });
  out.write(text, end - text);
}

}  // namespace

PcdCloud read_pcd(const std::string& path) {
  const std::string what = "PCD '" + path + "'";
  std::ifstream in = open_input(path, what);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();
  if (bytes.empty()) throw InputError(what + " is empty");

  const Header h = parse_header(bytes, what);
  PcdCloud cloud = empty_cloud(h, what);
  // A garbage POINTS must not make us allocate terabytes; LZF expands at most ~90x.
  if (cloud.point_step() > 0 && *h.points > bytes.size() * 100 / cloud.point_step())
    throw InputError(what + ": truncated, header says " + std::to_string(*h.points) +
                     " points, far more than the file holds");
  cloud.resize(*h.points);
  cloud.width = *h.width;
  cloud.height = *h.height;
  cloud.viewpoint = h.viewpoint;
  switch (h.kind) {
    case DataKind::kAscii:
      read_ascii(bytes, h, cloud, what);
      break;
    case DataKind::kBinary:
      read_binary(bytes, h, cloud, what);
      break;
    case DataKind::kBinaryCompressed:
      read_compressed(bytes, h, cloud, what);
      break;
  }
  return cloud;
}

void write_pcd(const std::string& path, const PcdCloud& cloud, PcdEncoding encoding) {
  if (cloud.fields().empty()) throw InputError("cannot write PCD '" + path + "': no fields");
  const bool organized = cloud.width * cloud.height == cloud.size();
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
    for (const auto& f : cloud.fields()) out << ' ' << f.name;
    out << "\nSIZE";
    for (const auto& f : cloud.fields()) out << ' ' << f.size;
    out << "\nTYPE";
    for (const auto& f : cloud.fields()) out << ' ' << f.type;
    out << "\nCOUNT";
    for (const auto& f : cloud.fields()) out << ' ' << f.count;
    out << "\nWIDTH " << (organized ? cloud.width : cloud.size()) << "\nHEIGHT "
        << (organized ? cloud.height : 1) << "\nVIEWPOINT " << cloud.viewpoint << "\nPOINTS "
        << cloud.size() << "\nDATA " << (encoding == PcdEncoding::kAscii ? "ascii" : "binary")
        << "\n";
    if (encoding == PcdEncoding::kBinary) {
      out.write(reinterpret_cast<const char*>(cloud.data().data()),
                static_cast<std::streamsize>(cloud.data().size()));
      return;
    }
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const std::uint8_t* row = cloud.data().data() + i * cloud.point_step();
      bool first = true;
      for (const auto& f : cloud.fields())
        for (int c = 0; c < f.count; ++c) {
          if (!first) out.put(' ');
          first = false;
          write_ascii_value(out, f, row + f.offset + c * f.size);
        }
      out.put('\n');
    }
  });
}

}  // namespace munes::io
