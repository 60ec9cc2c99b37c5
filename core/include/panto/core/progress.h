// A live progress line for long runs, on stderr. Silent for runs shorter than `quiet_s`, so
// quick runs and tests print nothing; on a terminal the line is redrawn in place, elsewhere a
// new line is printed at most every `interval_s`.
#pragma once

#include <chrono>
#include <string>

namespace panto {

class Progress {
 public:
  Progress(std::string label, double total, double quiet_s = 1.0, double interval_s = 0.5);
  // `done` in the same units as `total`; `detail` is appended (e.g. "x = 412 m").
  void Update(double done, const std::string& detail = "");
  // Ends the line if anything was printed.
  void Finish();

  // Seconds left, from the rate of progress since this process started: `start_done` is the
  // progress at that moment (non-zero for a resumed run, whose earlier part took no time here).
  static double Remaining(double elapsed_s, double start_done, double done, double total);
  // "42.0 s", "12 min 05 s" or "1 h 02 min": long runs are read in minutes, not seconds.
  static std::string FormatDuration(double seconds);

 private:
  std::string label_;
  double total_;
  double quiet_s_, interval_s_;
  double start_done_ = 0.0;
  bool started_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
  bool tty_ = false;
};

}  // namespace panto
