#pragma once
// Progress of the long steps: a bar redrawn in place on a terminal, a few
// plain lines otherwise, nothing with --quiet. Always on stderr, so that
// what a subcommand prints on stdout pipes clean.
#include <unistd.h>

#include <cstdio>
#include <string>

namespace munes::cli {

class Progress {
 public:
  Progress(std::string label, bool quiet)
      : label_(std::move(label)), quiet_(quiet), tty_(isatty(2)) {}

  /// Step `done` of `total`; a terminal sees the bar, a log sees quarters.
  void update(std::size_t done, std::size_t total) {
    if (quiet_ || total == 0) return;
    const int percent = static_cast<int>(100.0 * static_cast<double>(done) / total);
    if (tty_) {
      if (percent == last_percent_) return;
      constexpr int kWidth = 30;
      const int filled = percent * kWidth / 100;
      std::fprintf(stderr, "\r%s [%s%s] %3d%% (%zu / %zu)", label_.c_str(),
                   std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
                   percent, done, total);
      if (done >= total) finish();
    } else if (percent / 25 != last_percent_ / 25 || last_percent_ < 0) {
      std::fprintf(stderr, "%s: %d%% (%zu / %zu)\n", label_.c_str(), percent, done, total);
    }
    last_percent_ = percent;
  }
  /// Ends a bar left short (an interrupted step).
  void finish() {
    if (tty_ && !quiet_ && last_percent_ >= 0 && !finished_) std::fprintf(stderr, "\n");
    finished_ = true;
  }
  /// A line between steps (on a terminal, after the bar is finished).
  void note(const std::string& line) const {
    if (!quiet_) std::fprintf(stderr, "%s\n", line.c_str());
  }

 private:
  std::string label_;
  bool quiet_;
  bool tty_;
  int last_percent_ = -1;
  bool finished_ = false;
};

}  // namespace munes::cli
