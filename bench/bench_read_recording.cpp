// Reads a recording whole, as `munes map` does (every scan decoded into
// points, every pressure sample), and prints what it read: for timing the
// readers of each format as whole processes, e.g.
//   /usr/bin/time -v build/bin/bench_read_recording runs/b1/run.bag
//   /usr/bin/time -v build/bin/bench_read_recording runs/b1-mcap/run.mcap
#include <cstdio>
#include <exception>

#include "munes/io/bag.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bench_read_recording RECORDING\n");
    return 2;
  }
  try {
    std::size_t scans = 0, points = 0, pressure = 0;
    const auto report = munes::io::read_bag(
        argv[1], {},
        [&](const munes::Scan& s) {
          ++scans;
          points += s.points.size();
        },
        [&](const munes::PressureSample&) { ++pressure; });
    std::printf("scans %zu points %zu pressure %zu warnings %zu\n", scans, points, pressure,
                report.warnings.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_read_recording: %s\n", e.what());
    return 1;
  }
}
