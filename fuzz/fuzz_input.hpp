#pragma once
// libFuzzer targets' common part: the readers that take a path get the
// input through a file of this process's own; an InputError is the
// expected answer to a bad input, anything else (a crash, another
// exception, a sanitizer report, a hang) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "munes/core/error.hpp"

namespace munes::fuzz {

inline const std::string& input_path(const char* extension) {
  static const std::string path = "/tmp/munes_fuzz_" + std::to_string(::getpid()) + extension;
  return path;
}

inline std::string as_file(const std::uint8_t* data, std::size_t size, const char* extension) {
  const std::string& path = input_path(extension);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

template <typename F>
void expect_input_error_at_most(F&& f) {
  try {
    f();
  } catch (const munes::InputError&) {
  }
}

}  // namespace munes::fuzz
