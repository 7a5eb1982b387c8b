#pragma once
// Writing a file so that a failed run never leaves one that looks whole.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace munes::io {

/// Writes `path` through a temporary `<path>.part` in the same folder: `fill`
/// writes the content, and the temporary is renamed to `path` only when every
/// write succeeded. Throws InputError naming the path when it cannot write;
/// exceptions from `fill` remove the temporary and propagate.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& fill);
/// The same for content already in memory.
void write_file_atomically(const std::string& path, const std::string& content);

/// Refuses to write `path` when it names something other than a regular
/// file (a device such as /dev/full, a FIFO, a folder: renaming over it
/// would replace it) or the same file as one of `inputs`. InputError names
/// `what` (the option) and the path.
void check_output_file(const std::string& path, const std::vector<std::string>& inputs = {},
                       const std::string& what = "output");

}  // namespace munes::io
