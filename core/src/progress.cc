#include "panto/core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace panto {

Progress::Progress(std::string label, double total, double quiet_s, double interval_s)
    : label_(std::move(label)),
      total_(total),
      quiet_s_(quiet_s),
      interval_s_(interval_s),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      tty_(::isatty(STDERR_FILENO) != 0) {}

void Progress::Update(double done, const std::string& detail) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!started_) {
    start_done_ = done;
    started_ = true;
  }
  if (elapsed < quiet_s_ || since < (tty_ ? interval_s_ : 10 * interval_s_)) return;
  last_ = now;
  const double fraction = total_ > 0 ? done / total_ : 0.0;
  const double remaining = Remaining(elapsed, start_done_, done, total_);
  std::fprintf(stderr, "%s%s %5.1f%%  %s  elapsed %s, remaining %s%s", tty_ ? "\r" : "",
               label_.c_str(), 100.0 * fraction, detail.c_str(), FormatDuration(elapsed).c_str(),
               FormatDuration(remaining).c_str(), tty_ ? "   " : "\n");
  std::fflush(stderr);
  printed_ = true;
}

double Progress::Remaining(double elapsed_s, double start_done, double done, double total) {
  const double progressed = done - start_done;
  if (progressed <= 0.0 || elapsed_s <= 0.0) return 0.0;
  return std::max(0.0, total - done) * elapsed_s / progressed;
}

std::string Progress::FormatDuration(double seconds) {
  char text[48];
  if (seconds < 120.0) {
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  } else if (seconds < 7200.0) {
    const long s = std::lround(seconds);
    std::snprintf(text, sizeof text, "%ld min %02ld s", s / 60, s % 60);
  } else {
    const long m = std::lround(seconds / 60.0);
    std::snprintf(text, sizeof text, "%ld h %02ld min", m / 60, m % 60);
  }
  return text;
}

void Progress::Finish() {
  if (printed_ && tty_) std::fputc('\n', stderr);
  printed_ = false;
}

}  // namespace panto
