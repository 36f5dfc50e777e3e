#include "core/log.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <sstream>

namespace tidalfrag::log {

namespace {
std::atomic<int> g_level{static_cast<int>(Level::info)};
std::mutex g_mutex;

void emit(Level lvl, const char* tag, const std::string& message) {
  if (static_cast<int>(lvl) < g_level.load()) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  std::cerr << "[" << tag << "] " << message << std::endl;
}
}  // namespace

void set_level(Level level) { g_level = static_cast<int>(level); }
Level level() { return static_cast<Level>(g_level.load()); }
void debug(const std::string& m) { emit(Level::debug, "debug", m); }
void info(const std::string& m) { emit(Level::info, "info", m); }
void warn(const std::string& m) { emit(Level::warn, "warn", m); }
void error(const std::string& m) { emit(Level::error, "error", m); }

}  // namespace tidalfrag::log

namespace tidalfrag {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  char buf[64];
  if (seconds < 60) {
    std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  } else if (seconds < 3600) {
    std::snprintf(buf, sizeof buf, "%dm%02ds", int(seconds / 60), int(std::fmod(seconds, 60)));
  } else {
    std::snprintf(buf, sizeof buf, "%dh%02dm", int(seconds / 3600), int(std::fmod(seconds, 3600) / 60));
  }
  return buf;
}

ProgressReporter::ProgressReporter(std::string label, double interval_seconds, std::string eta_label)
    : label_(std::move(label)),
      interval_(interval_seconds),
      eta_label_(std::move(eta_label)),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressReporter::~ProgressReporter() {
  if (!finished_ && terminal_) std::cerr << std::endl;
}

double estimate_remaining(double elapsed, double first_fraction, double fraction) {
  const double done = fraction - first_fraction;
  return done > 1e-9 ? elapsed * (1.0 - fraction) / done : NAN;
}

void ProgressReporter::update(double fraction, const std::string& detail) {
  if (first_fraction_ < 0.0) first_fraction_ = std::max(0.0, fraction);
  if (log::level() > log::Level::info) return;
  auto now = std::chrono::steady_clock::now();
  double since_last = std::chrono::duration<double>(now - last_).count();
  double min_interval = terminal_ ? 0.25 : interval_;
  if (since_last < min_interval) return;
  last_ = now;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double eta = estimate_remaining(elapsed, first_fraction_, fraction);
  char head[192];
  std::snprintf(head, sizeof head, "%s %5.1f%%  elapsed %s  %s %s  ", label_.c_str(),
                100.0 * std::min(1.0, std::max(0.0, fraction)), format_duration(elapsed).c_str(),
                eta_label_.c_str(), format_duration(eta).c_str());
  if (terminal_) {
    std::cerr << '\r' << head << detail << "\033[K" << std::flush;
  } else {
    log::info(std::string(head) + detail);
  }
}

void ProgressReporter::finish(const std::string& detail) {
  if (finished_) return;
  finished_ = true;
  if (log::level() > log::Level::info) return;
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string line = label_ + " done in " + format_duration(elapsed) + (detail.empty() ? "" : "  " + detail);
  if (terminal_) std::cerr << '\r' << line << "\033[K" << std::endl;
  else log::info(line);
}

}  // namespace tidalfrag
