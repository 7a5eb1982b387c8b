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
#include "munes/io/point_cloud2.hpp"
#include "munes/io/recording.hpp"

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

/// Every message of a recording decoded as the readers decode it: as a
/// PointCloud2 and as a FluidPressure, in its connection's encoding.
inline void decode_every_message(munes::io::RecordingFile& file) {
  munes::Scan scan;
  for (const auto& c : file.connections()) (void)file.count(c.id);
  file.read([](const munes::io::BagConnection&) { return true; },
            [&](const munes::io::BagMessage& m) {
              const auto encoding = m.connection->encoding;
              std::string why;
              munes::io::PointCloud2View view;
              if (munes::io::parse_point_cloud2(m.data, m.size, view, why, encoding))
                munes::io::decode_point_cloud2(view, scan);
              munes::PressureSample sample;
              munes::io::parse_fluid_pressure(m.data, m.size, sample, why, encoding);
            });
  (void)file.damage().summary();
  (void)file.storage();
}

template <typename F>
void expect_input_error_at_most(F&& f) {
  try {
    f();
  } catch (const munes::InputError&) {
  }
}

}  // namespace munes::fuzz
