#pragma once
// Minimal leveled logging to stderr, and a one-line progress report.
#include <chrono>
#include <string>
#include <vector>

namespace tidalfrag::log {

enum class Level { debug = 0, info = 1, warn = 2, error = 3, quiet = 4 };
void set_level(Level level);
Level level();
void debug(const std::string& message);
void info(const std::string& message);
void warn(const std::string& message);
void error(const std::string& message);
// Only to the captures (run.log), never to the console: a line the console already
// shows in another form (the progress line rewritten in place on a terminal).
void record(const std::string& message);
// Put before every console line from now on, e.g. "[rank 1/4] " under mpirun.
void set_line_prefix(const std::string& prefix);
const std::string& line_prefix();

// Sees every line logged while it lives, at info and above whatever the console level
// (-q included): appends each, with its time, to `fd` when that is >= 0 (a run's
// run.log, opened by the caller, which also closes it), and keeps the warnings for
// take_warnings() (a stage's, recorded in its artifact). Captures nest; each sees
// every line.
class Capture {
 public:
  explicit Capture(int fd = -1);
  ~Capture();
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;
  // A line that never reached the logger (an error the caller is about to report).
  void record(const std::string& tag, const std::string& message);
  std::vector<std::string> take_warnings();

 private:
  friend void emit_to_captures(const char* tag, const std::string& message);
  void see(const char* tag, const std::string& message);
  int fd_;
  std::vector<std::string> warnings_;
};

}  // namespace tidalfrag::log

namespace tidalfrag {

// On a terminal: one line rewritten in place (\r). Otherwise: a plain log line at
// most every `interval` seconds. update() is cheap to call every step. The ETA counts
// only the progress made since the first update, so a run resumed from a checkpoint at
// 40% estimates from its own speed, not from the 40% it did not do. `eta_label` names
// the remaining time, e.g. "cap in" for a run whose 100% is an upper bound.
class ProgressReporter {
 public:
  explicit ProgressReporter(std::string label, double interval_seconds = 10.0, std::string eta_label = "ETA");
  ~ProgressReporter();
  // fraction in [0,1]; detail e.g. "t=-2.1 d  r=4.1e8 m  contacts=5321".
  void update(double fraction, const std::string& detail);
  void finish(const std::string& detail = "");

 private:
  std::string label_;
  double interval_;
  std::string eta_label_;
  bool terminal_;
  bool finished_ = false;
  double first_fraction_ = -1.0;  // fraction at the first update (< 0: none yet)
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;         // last rewrite of the terminal line
  std::chrono::steady_clock::time_point last_logged_;  // last plain line (console and run.log)
};

// Seconds still to go when `elapsed` seconds took the run from `first_fraction` to
// `fraction` of its work; NaN before any progress.
double estimate_remaining(double elapsed, double first_fraction, double fraction);

// Formats seconds as "1h23m", "45.2 s".
std::string format_duration(double seconds);

}  // namespace tidalfrag
