#pragma once
#include <string>

namespace munes::io {

/// Creates a folder (and parents) and checks a file can be written in it;
/// InputError naming the folder otherwise.
void ensure_writable_folder(const std::string& path);

}  // namespace munes::io
