#pragma once
#include <string>

namespace munes::io {

/// Writes `content` to `path` through a temporary file and a rename, so a
/// reader never sees a half-written file. Throws InputError naming the path.
void write_text_atomic(const std::string& path, const std::string& content);

/// Creates a folder (and parents) and checks a file can be written in it.
void ensure_writable_folder(const std::string& path);

}  // namespace munes::io
