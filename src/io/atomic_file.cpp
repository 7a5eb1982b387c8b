#include "munes/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "munes/core/error.hpp"

namespace munes::io {
namespace fs = std::filesystem;

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& fill) {
  const std::string part = path + ".part";
  std::error_code ec;
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write '" + path + "': " + std::strerror(errno));
    try {
      fill(out);
    } catch (...) {
      out.close();
      fs::remove(part, ec);
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      fs::remove(part, ec);
      throw InputError("cannot write '" + path + "': write failed (disk full?)");
    }
  }
  fs::rename(part, path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(part, ec);
    throw InputError("cannot write '" + path + "': " + why);
  }
}

void write_file_atomically(const std::string& path, const std::string& content) {
  write_file_atomically(path, [&](std::ostream& out) { out << content; });
}

}  // namespace munes::io
