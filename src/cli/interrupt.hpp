#pragma once
// SIGINT and SIGTERM while a long command runs: it stops at the next scan
// and leaves complete outputs of what it did (map, odometry) or none
// (simulate), then exits 130 as a shell does for an interrupted program.
#include <csignal>
#include <stdexcept>

namespace munes::cli {

inline volatile std::sig_atomic_t g_interrupt_requested = 0;
inline void request_interrupt(int) { g_interrupt_requested = 1; }

/// Thrown where a command stops on a signal; main() exits 130 on it.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

/// Catches the two signals for its lifetime, then restores what was there.
class InterruptScope {
 public:
  InterruptScope() {
    g_interrupt_requested = 0;
    previous_int_ = std::signal(SIGINT, request_interrupt);
    previous_term_ = std::signal(SIGTERM, request_interrupt);
  }
  ~InterruptScope() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  bool requested() const { return g_interrupt_requested != 0; }

 private:
  void (*previous_int_)(int) = SIG_DFL;
  void (*previous_term_)(int) = SIG_DFL;
};

}  // namespace munes::cli
