// Progress reporting as a callback: the library says what it is doing, the
// tool decides whether and how to show it (on stderr, only on a terminal).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <string>

namespace geotet {

struct ProgressEvent {
  std::string phase;       // "reading", "refinement", "exude", ...
  double fraction = -1.0;  // 0..1, or -1 when unknown; 0 starts a phase, 1 ends it
  std::string detail;      // counts and the like
};

using ProgressCallback = std::function<void(const ProgressEvent&)>;

// Calls the callback when there is one.
inline void report(const ProgressCallback& callback, std::string phase, double fraction = -1.0,
                   std::string detail = {}) {
  if (callback) callback(ProgressEvent{std::move(phase), fraction, std::move(detail)});
}

// What a long computation publishes while it runs, for a ticker on another
// thread to draw (mesher/live_progress.hpp). Relaxed atomics: the numbers
// are for a person to watch, never for a decision.
struct LiveCounts {
  std::atomic<std::size_t> vertices{0}, tetrahedra{0};
  std::atomic<std::size_t> done{0}, total{0};  // steps of the current stage, when they can be counted
  std::atomic<const char*> stage{nullptr};     // a string literal naming the stage, or null
  void reset() {
    vertices = tetrahedra = done = total = 0;
    stage = nullptr;
  }
};

// For loops over many items: passes the fraction done on to the callback at
// most every `interval` seconds, looking at the clock every `every`-th call
// (a power of two; 1 for a library's own progress events). A phase it showed
// ends at 100% when it goes out of scope, unless an exception is on its way.
// Not copyable: one phase, one owner.
class ThrottledProgress {
 public:
  ThrottledProgress(ProgressCallback callback, std::string phase, std::uint32_t every = 4096, double interval = 0.2)
      : callback_(std::move(callback)),
        phase_(std::move(phase)),
        mask_(every - 1),
        interval_(interval),
        last_(std::chrono::steady_clock::now()),
        exceptions_(std::uncaught_exceptions()) {}
  ~ThrottledProgress() {
    if (shown_ && std::uncaught_exceptions() == exceptions_) callback_(ProgressEvent{phase_, 1.0, {}});
  }
  ThrottledProgress(const ThrottledProgress&) = delete;
  ThrottledProgress& operator=(const ThrottledProgress&) = delete;

  void update(std::uint64_t done, std::uint64_t total) {
    if (!callback_ || (++calls_ & mask_) != 0 || total == 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    shown_ = true;
    // Never 0 or 1: those start and end a phase.
    const double f = static_cast<double>(done) / static_cast<double>(total);
    callback_(ProgressEvent{phase_, f <= 0 ? 1e-6 : f >= 1 ? 0.999 : f, {}});
  }

 private:
  ProgressCallback callback_;  // empty: nothing to do
  std::string phase_;
  std::uint32_t mask_;
  double interval_;
  std::chrono::steady_clock::time_point last_;
  std::uint32_t calls_ = 0;
  int exceptions_;
  bool shown_ = false;
};

}  // namespace geotet
