// A progress line on stderr for long runs: fraction done, a caller's note and the time left.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

namespace interphase::cli {

class Progress {
 public:
  Progress(bool enabled, std::int64_t total) : enabled_(enabled), total_(total), tty_(::isatty(2) != 0) {}

  /// Shown only once a run has lasted two seconds; refreshed every second on a terminal,
  /// every 15 s otherwise (a log file should not fill with progress lines).
  template <class Note>
  void update(std::int64_t done, Note&& note) {
    if (!enabled_ || (done & 63) != 0) return;
    report(static_cast<double>(done) / static_cast<double>(total_),
           [&] { return "step " + std::to_string(done) + "/" + std::to_string(total_) + ", " + note(); });
  }

  /// The same for a stage measured by a fraction in [0, 1] rather than steps.
  template <class Note>
  void report(double fraction, Note&& note) {
    if (!enabled_) return;
    const auto now = clock::now();
    const double elapsed = seconds(now - start_);
    if (elapsed < 2.0 || seconds(now - last_) < (tty_ ? 1.0 : 15.0)) return;
    last_ = now;
    const std::string left =
        fraction > 0.0 ? format(elapsed * (1.0 - fraction) / fraction) + " left" : "time left unknown";
    std::fprintf(stderr, "%s[%5.1f%%] %s, %s%s", tty_ ? "\r" : "", 100.0 * fraction, note().c_str(), left.c_str(),
                 tty_ ? "   " : "\n");
    std::fflush(stderr);
    shown_ = true;
  }

  void finish() {
    if (shown_ && tty_) std::fprintf(stderr, "\n");
    shown_ = false;
  }

 private:
  using clock = std::chrono::steady_clock;
  static double seconds(clock::duration d) { return std::chrono::duration<double>(d).count(); }
  static std::string format(double s) {
    char buf[32];
    if (s < 90)
      std::snprintf(buf, sizeof buf, "%.0f s", s);
    else if (s < 5400)
      std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
    else
      std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
    return buf;
  }

  bool enabled_;
  std::int64_t total_;
  bool tty_;
  bool shown_ = false;
  clock::time_point start_ = clock::now();
  clock::time_point last_ = start_;
};

}  // namespace interphase::cli
