#pragma once
// Headless Chromium (Debian's `chromium`) for the report's browser tests:
// WebGL through SwiftShader, since test machines have no GPU.
#include <string>

#include "support/run_cli.hpp"

namespace munes::test {

// A shell line: Chromium with a profile folder of its own, removed after.
// `redirect` is the line's redirection of Chromium's stderr.
inline std::string chromium_command(const std::string& flags, const std::string& page,
                                    const std::string& redirect) {
  return "d=$(mktemp -d); timeout 180 chromium --headless --no-sandbox --disable-dev-shm-usage "
         "--use-angle=swiftshader --enable-unsafe-swiftshader --no-first-run "
         "--user-data-dir=\"$d\" --virtual-time-budget=10000 " +
         flags + " 'file://" + page + "' " + redirect + "; rc=$?; rm -rf \"$d\"; exit $rc";
}

/// The page's DOM after its scripts ran; `fragment` ("#selftest") is appended
/// to its URL. Chromium's log goes to `log`: every console message of the
/// page is a line with "CONSOLE" there (uncaught exceptions too).
inline CliRun chromium_dump_dom(const std::string& page, const std::string& fragment,
                                const std::string& log) {
  return run_shell(
      chromium_command("--dump-dom --enable-logging=stderr --v=0", page + fragment, "2>" + log));
}

/// A screenshot of the page's top `height` pixels.
inline CliRun chromium_screenshot(const std::string& page, const std::string& png, int width,
                                  int height) {
  return run_shell(chromium_command("--screenshot=" + png + " --window-size=" +
                                        std::to_string(width) + "," + std::to_string(height),
                                    page, "2>&1"));
}

}  // namespace munes::test
