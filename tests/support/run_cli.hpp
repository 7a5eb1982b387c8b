#pragma once
// Runs the munes binary for end-to-end tests. Output is read through a pipe
// (stdout and stderr together), so tests running in parallel never share a
// file.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace munes::test {

struct CliRun {
  int code = -1;
  std::string out;
};

/// A shell command line as it is; its stdout (and what it sends there).
inline CliRun run_shell(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  CliRun r;
  if (!pipe) return r;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline CliRun run_cli(const std::string& args) {
  return run_shell(std::string(MUNES_CLI) + " " + args + " 2>&1");
}

/// building1's elevator scenario at a 2 deg azimuth step into `out` (a ride
/// to compare, small enough to read several times); the simulate exit code.
inline int simulate_short_ride(const std::string& out) {
  return run_cli(
             "simulate -q --building building1 --scenario elevator --seed 3 "
             "--azimuth-step 2.0 --out " +
             out)
      .code;
}

}  // namespace munes::test
