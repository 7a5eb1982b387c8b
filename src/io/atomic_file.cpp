#include "munes/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "munes/core/error.hpp"

namespace munes::io {
namespace fs = std::filesystem;

void check_output_file(const std::string& path, const std::vector<std::string>& inputs,
                       const std::string& what) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw InputError(what + " '" + path + "' exists and is not a regular file");
  for (const std::string& input : inputs)
    if (!input.empty() && fs::equivalent(path, input, ec))
      throw InputError(what + " '" + path + "' is an input: it would be overwritten");
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& fill) {
  check_output_file(path);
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
