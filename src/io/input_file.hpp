#pragma once
// Private to src/io: opening a user's input file with a one-line error.
#include <filesystem>
#include <fstream>
#include <string>

#include "munes/core/error.hpp"

namespace munes::io::detail {

/// Opens `path` for reading (binary: no newline translation, harmless on
/// POSIX). `what` names the file in errors, e.g. "PCD 'a.pcd'".
inline std::ifstream open_input(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(what + " does not exist");
  if (std::filesystem::is_directory(path, ec)) throw InputError(what + " is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what + " cannot be opened");
  return in;
}

}  // namespace munes::io::detail
