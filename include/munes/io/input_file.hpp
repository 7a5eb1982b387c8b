#pragma once
// Opening a user's input file with a one-line error. Only a regular file is
// read: a device (/dev/zero), a FIFO or a folder given where a file belongs
// would read forever, block or fail deep inside a parser.
#include <filesystem>
#include <fstream>
#include <string>

#include "munes/core/error.hpp"

namespace munes::io {

/// InputError naming `what` (e.g. "PCD 'a.pcd'") unless `path` is a regular file.
inline void check_input_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  const std::filesystem::file_status s = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(s)) throw InputError(what + " does not exist");
  if (std::filesystem::is_directory(s)) throw InputError(what + " is a directory");
  if (!std::filesystem::is_regular_file(s))
    throw InputError(what + " is not a regular file (a device or a pipe?)");
}

/// Opens `path` for reading (binary: no newline translation, harmless on POSIX).
inline std::ifstream open_input(const std::string& path, const std::string& what) {
  check_input_file(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what + " cannot be opened");
  return in;
}

}  // namespace munes::io
