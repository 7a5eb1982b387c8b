#include "munes/io/text_file.hpp"

#include <filesystem>
#include <fstream>

#include "munes/core/error.hpp"

namespace munes::io {
namespace fs = std::filesystem;

void write_text_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write '" + path + "'");
    out << content;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError("cannot write '" + path + "' (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError("cannot write '" + path + "': " + ec.message());
  }
}

void ensure_writable_folder(const std::string& path) {
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec))
    throw InputError("output folder '" + path + "' is a file");
  fs::create_directories(path, ec);
  if (ec) throw InputError("cannot create output folder '" + path + "': " + ec.message());
  const fs::path probe = fs::path(path) / ".munes-write-test";
  {
    std::ofstream out(probe);
    if (!out) throw InputError("output folder '" + path + "' is not writable");
  }
  fs::remove(probe, ec);
}

}  // namespace munes::io
