#pragma once
// A bag read on a thread of its own, its scans and pressure samples handed
// over in bag order through a short queue: decoding the next scan overlaps
// with processing this one (the reader is a third of a mapping run's work).
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <variant>

#include "munes/io/bag.hpp"

namespace munes::cli {

class BagStream {
 public:
  using Item = std::variant<Scan, PressureSample>;

  /// Starts reading; `with_pressure` false skips the pressure topic.
  BagStream(const std::string& path, const io::BagReadOptions& options, bool with_pressure,
            std::size_t capacity = 8)
      : capacity_(capacity) {
    reader_ = std::thread([=, this] {
      try {
        io::BagReadReport report = io::read_bag(
            path, options, [this](const Scan& s) { push(s); },
            with_pressure ? std::function<void(const PressureSample&)>(
                                [this](const PressureSample& p) { push(p); })
                          : nullptr);
        const std::lock_guard<std::mutex> lock(mutex_);
        report_ = std::move(report);
      } catch (const Stopped&) {
      } catch (...) {
        error_ = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
      changed_.notify_all();
    });
  }
  ~BagStream() {
    stop();
    reader_.join();
  }
  BagStream(const BagStream&) = delete;
  BagStream& operator=(const BagStream&) = delete;

  /// The next item; false at the end of the bag (or after stop()). Rethrows
  /// the reader's error there.
  bool next(Item* item) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !queue_.empty() || done_; });
    if (queue_.empty()) {
      if (error_) std::rethrow_exception(error_);
      return false;
    }
    *item = std::move(queue_.front());
    queue_.pop_front();
    changed_.notify_all();
    return true;
  }
  /// Stops reading at the next message.
  void stop() {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    queue_.clear();
    changed_.notify_all();
  }
  /// The reader's report (waits for it to finish; empty after stop()).
  io::BagReadReport report() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return done_; });
    return report_;
  }

 private:
  struct Stopped {};  // not a std::exception: passes the reader's error translation
  void push(Item item) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return queue_.size() < capacity_ || stopped_; });
    if (stopped_) throw Stopped{};
    queue_.push_back(std::move(item));
    changed_.notify_all();
  }

  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Item> queue_;
  bool done_ = false, stopped_ = false;
  std::exception_ptr error_;
  io::BagReadReport report_;
  std::thread reader_;
};

}  // namespace munes::cli
