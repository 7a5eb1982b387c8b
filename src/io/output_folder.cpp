#include "munes/io/output_folder.hpp"

#include <filesystem>
#include <fstream>

#include "munes/core/error.hpp"

namespace munes::io {
namespace fs = std::filesystem;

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
