#include "munes/config/parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <type_traits>

#include "munes/core/error.hpp"
#include "munes/io/input_file.hpp"

namespace munes::config {
namespace {

// Calls v(key, field, doc) for every parameter of p (parameter_list.inc).
template <typename P, typename Visitor>
void visit(P& p, Visitor&& v) {
#define MUNES_PARAMETER(key, field, doc) v(key, field, doc);
#include "parameter_list.inc"
#undef MUNES_PARAMETER
}

std::string format_value(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);  // shortest exact form
  std::string s(buffer, r.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";  // stays a float
  return s;
}
std::string format_value(bool v) { return v ? "true" : "false"; }
std::string format_value(int v) { return std::to_string(v); }
std::string format_value(std::size_t v) { return std::to_string(v); }
std::string format_value(const std::string& v) { return YAML::Dump(YAML::Node(v)); }
std::string format_value(baro::FloorMethod v) { return baro::to_string(v); }

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream s(key);
  for (std::string part; std::getline(s, part, '.');) parts.push_back(part);
  return parts;
}

[[noreturn]] void bad_value(const std::string& source, const std::string& key,
                            const std::string& want, const YAML::Node& node) {
  throw InputError(source + ": '" + key + "' must be " + want + ", got '" +
                   (node.IsScalar() ? node.Scalar() : std::string("a list or a map")) + "'");
}

template <typename T>
void read_value(const std::string& source, const std::string& key, const YAML::Node& node, T& out) {
  if (!node.IsScalar()) bad_value(source, key, "a value", node);
  try {
    if constexpr (std::is_same_v<T, baro::FloorMethod>) {
      out = baro::parse_floor_method(node.Scalar());
    } else if constexpr (std::is_same_v<T, bool>) {
      out = node.as<bool>();
    } else if constexpr (std::is_same_v<T, double>) {
      out = node.as<double>();
    } else if constexpr (std::is_same_v<T, std::string>) {
      out = node.as<std::string>();
    } else {
      const long long v = node.as<long long>();
      if (v < static_cast<long long>(std::numeric_limits<T>::min()) ||
          static_cast<unsigned long long>(v) > std::numeric_limits<T>::max())
        bad_value(source, key, "an integer in range", node);
      out = static_cast<T>(v);
    }
  } catch (const YAML::Exception&) {
    bad_value(source, key,
              std::is_same_v<T, bool>     ? "true or false"
              : std::is_same_v<T, double> ? "a number"
                                          : "an integer",
              node);
  } catch (const InputError& e) {
    throw InputError(source + ": '" + key + "': " + e.what());
  }
}

// Every value of a YAML tree by its dotted key; an empty section stands as
// itself, so that a misspelt one is still named.
void flatten(const YAML::Node& node, const std::string& prefix,
             std::vector<std::pair<std::string, YAML::Node>>& out) {
  for (const auto& item : node) {
    if (!item.first.IsScalar())
      throw InputError("a key under '" + (prefix.empty() ? std::string("the top") : prefix) +
                       "' is not a name");
    const std::string key = (prefix.empty() ? "" : prefix + ".") + item.first.Scalar();
    if (item.second.IsMap() && item.second.size() > 0)
      flatten(item.second, key, out);
    else
      out.push_back({key, item.second});
  }
}

bool is_section(const std::string& key) {
  for (const std::string& k : keys())
    if (k.rfind(key + ".", 0) == 0) return true;
  return false;
}

}  // namespace

std::string to_yaml(const Parameters& p) {
  std::ostringstream out;
  out << "# munes parameters, every stage's, with the defaults munes ships (the paper's where it\n"
         "# gives one). Read back with --config FILE; a key left out keeps its default; an\n"
         "# unknown key is an error. Units are in the comments ([m], [s], [rad], [deg]).\n"
      << "format: " << kFormat << "\n";
  std::vector<std::string> open;  // the sections of the previous key
  std::map<std::string, bool> closed;
  visit(p, [&](const char* key, const auto& value, const char* doc) {
    const std::vector<std::string> parts = split_key(key);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common])
      ++common;
    for (std::size_t i = common; i < open.size(); ++i) {
      std::string path;
      for (std::size_t j = 0; j <= i; ++j) path += open[j] + ".";
      closed[path] = true;
    }
    open.resize(common);
    for (std::size_t i = common; i + 1 < parts.size(); ++i) {
      open.push_back(parts[i]);
      std::string path;
      for (const std::string& s : open) path += s + ".";
      if (closed.count(path))
        throw std::logic_error("parameter_list.inc: section '" + path + "' is split");
      out << std::string(2 * i, ' ') << parts[i] << ":\n";
    }
    out << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << format_value(value)
        << "  # " << doc << "\n";
  });
  return out.str();
}

Parameters from_yaml(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": not valid YAML (" + e.msg + ", line " +
                     std::to_string(e.mark.line + 1) + ")");
  }
  Parameters p;
  if (root.IsNull()) return p;
  if (!root.IsMap()) throw InputError(source + ": expected a map of sections");
  std::vector<std::pair<std::string, YAML::Node>> values;
  try {
    flatten(root, "", values);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  std::map<std::string, bool> seen;
  for (const auto& entry : values) {
    // Named, not a structured binding: the lambda below captures them (clang 14).
    const std::string& key = entry.first;
    const YAML::Node& node = entry.second;
    if (key == "format") {
      if (node.IsScalar() && node.Scalar() == kFormat) continue;
      bad_value(source, key, kFormat, node);
    }
    if (node.IsMap() && is_section(key)) continue;  // an empty section
    bool found = false;
    visit(p, [&](const char* k, auto& field, const char*) {
      if (found || key != k) return;
      found = true;
      read_value(source, key, node, field);
    });
    if (!found)
      throw InputError(source + ": unknown key '" + key + "' (munes config dump lists every key)");
  }
  return p;
}

Parameters load(const std::string& path) {
  std::ifstream in = io::open_input(path, "config file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return from_yaml(text.str(), path);
}

std::vector<std::string> keys() {
  std::vector<std::string> out;
  Parameters p;
  visit(p, [&](const char* key, const auto&, const char*) { out.push_back(key); });
  return out;
}

}  // namespace munes::config
