#include "munes/io/atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "munes/core/error.hpp"

namespace munes::io {

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string part = path + ".part";
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write " + path);
    out << content;
    out.flush();
    if (!out) {
      out.close();
      std::remove(part.c_str());
      throw InputError("cannot write " + path);
    }
  }
  std::error_code ec;
  std::filesystem::rename(part, path, ec);
  if (ec) {
    std::remove(part.c_str());
    throw InputError("cannot write " + path + ": " + ec.message());
  }
}

}  // namespace munes::io
