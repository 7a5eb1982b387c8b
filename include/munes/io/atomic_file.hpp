#pragma once
#include <string>

namespace munes::io {

/// Writes `content` to `<path>.part` and renames it to `path`, so a failed run
/// never leaves a file that looks whole. Throws InputError if it cannot write.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace munes::io
