#pragma once
// A folder of this test process's own under the temporary directory, made
// empty on first use and removed when the process exits: simulated bags are
// hundreds of megabytes, and each test runs in a process of its own.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace munes::test {

inline const std::filesystem::path& scratch_dir(const std::string& name) {
  struct Folder {
    std::filesystem::path path;
    explicit Folder(std::filesystem::path p) : path(std::move(p)) {
      std::filesystem::remove_all(path);
      std::filesystem::create_directories(path);
    }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder folder(std::filesystem::temp_directory_path() /
                             ("munes_" + name + "_" + std::to_string(::getpid())));
  return folder.path;
}

}  // namespace munes::test
