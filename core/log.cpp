#include "core/log.hpp"

#include "core/constants.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <mutex>
#include <sstream>

namespace tidalfrag::log {

namespace {
std::atomic<int> g_level{static_cast<int>(Level::info)};
std::mutex g_mutex;                 // guards the console, the captures and their files
std::vector<Capture*> g_captures;  // innermost last
std::string g_prefix;              // set once, before threads start (set_line_prefix)

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}
}  // namespace

void emit_to_captures(const char* tag, const std::string& message) {
  for (Capture* c : g_captures) c->see(tag, message);
}

namespace {
void emit(Level lvl, const char* tag, const std::string& message) {
  const bool to_console = static_cast<int>(lvl) >= g_level.load();
  const bool to_captures = lvl >= Level::info;  // run.log takes info and above, whatever the console level
  if (!to_console && !to_captures) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  if (to_captures) emit_to_captures(tag, message);
  if (to_console) std::cerr << g_prefix << "[" << tag << "] " << message << std::endl;
}
}  // namespace

Capture::Capture(int fd) : fd_(fd) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_captures.push_back(this);
}

Capture::~Capture() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_captures.erase(std::remove(g_captures.begin(), g_captures.end(), this), g_captures.end());
}

void Capture::record(const std::string& tag, const std::string& message) {
  std::lock_guard<std::mutex> lock(g_mutex);
  see(tag.c_str(), message);
}

std::vector<std::string> Capture::take_warnings() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return std::move(warnings_);
}

void Capture::see(const char* tag, const std::string& message) {
  if (std::string(tag) == "warn") warnings_.push_back(message);
  if (fd_ < 0) return;
  const std::string line = utc_now() + " [" + tag + "] " + message + "\n";
  std::size_t done = 0;
  while (done < line.size()) {  // a full disk loses log lines, never the run
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
}

void set_level(Level level) { g_level = static_cast<int>(level); }
Level level() { return static_cast<Level>(g_level.load()); }
void debug(const std::string& m) { emit(Level::debug, "debug", m); }
void info(const std::string& m) { emit(Level::info, "info", m); }
void warn(const std::string& m) { emit(Level::warn, "warn", m); }
void error(const std::string& m) { emit(Level::error, "error", m); }
void set_line_prefix(const std::string& prefix) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_prefix = prefix;
}
const std::string& line_prefix() { return g_prefix; }
void record(const std::string& m) {
  std::lock_guard<std::mutex> lock(g_mutex);
  emit_to_captures("info", m);
}

}  // namespace tidalfrag::log

namespace tidalfrag {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  char buf[64];
  if (seconds < 60) {
    std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  } else if (seconds < constants::hour) {
    std::snprintf(buf, sizeof buf, "%dm%02ds", int(seconds / 60), int(std::fmod(seconds, 60)));
  } else {
    std::snprintf(buf, sizeof buf, "%dh%02dm", int(seconds / constants::hour), int(std::fmod(seconds, constants::hour) / 60));
  }
  return buf;
}

ProgressReporter::ProgressReporter(std::string label, double interval_seconds, std::string eta_label)
    : label_(std::move(label)),
      interval_(interval_seconds),
      eta_label_(std::move(eta_label)),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_), last_logged_(start_) {}

ProgressReporter::~ProgressReporter() {
  if (!finished_ && terminal_) std::cerr << std::endl;
}

double estimate_remaining(double elapsed, double first_fraction, double fraction) {
  const double done = fraction - first_fraction;
  return done > 1e-9 ? elapsed * (1.0 - fraction) / done : NAN;
}

void ProgressReporter::update(double fraction, const std::string& detail) {
  if (first_fraction_ < 0.0) first_fraction_ = std::max(0.0, fraction);
  const bool console = log::level() <= log::Level::info;
  auto now = std::chrono::steady_clock::now();
  const double since_console = std::chrono::duration<double>(now - last_).count();
  const double since_log = std::chrono::duration<double>(now - last_logged_).count();
  const bool rewrite = console && terminal_ && since_console >= 0.25;  // the line in place
  const bool line_due = since_log >= interval_;                        // a plain line, and run.log's
  if (!rewrite && !line_due) return;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double eta = estimate_remaining(elapsed, first_fraction_, fraction);
  char head[192];
  std::snprintf(head, sizeof head, "%s %5.1f%%  elapsed %s  %s %s  ", label_.c_str(),
                100.0 * std::min(1.0, std::max(0.0, fraction)), format_duration(elapsed).c_str(),
                eta_label_.c_str(), format_duration(eta).c_str());
  if (rewrite) {
    last_ = now;
    std::cerr << '\r' << head << detail << "\033[K" << std::flush;
  }
  if (line_due) {
    last_logged_ = now;
    // On a terminal the console has the rewritten line: run.log alone takes this one.
    if (terminal_ && console) log::record(std::string(head) + detail);
    else log::info(std::string(head) + detail);
  }
}

void ProgressReporter::finish(const std::string& detail) {
  if (finished_) return;
  finished_ = true;
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string line = label_ + " done in " + format_duration(elapsed) + (detail.empty() ? "" : "  " + detail);
  if (terminal_ && log::level() <= log::Level::info) {
    std::cerr << '\r' << line << "\033[K" << std::endl;
    log::record(line);
  } else {
    log::info(line);
  }
}

}  // namespace tidalfrag
