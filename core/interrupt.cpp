#include "core/interrupt.hpp"

#include <signal.h>
#include <string.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>

namespace tidalfrag {

namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4000;
// 0 free, 1 being filled or cleared, 2 holds a path the handler may unlink.
std::atomic<int> g_state[kSlots];
char g_paths[kSlots][kPathBytes];
char g_stage[128];

void write_all(const char* text) {
  std::size_t n = ::strlen(text);
  while (n > 0) {
    ssize_t w = ::write(2, text, n);
    if (w <= 0) return;
    text += w;
    n -= static_cast<std::size_t>(w);
  }
}

extern "C" void tidalfrag_interrupt_handler(int signal) {
  // Only async-signal-safe calls: unlink, write, signal, raise.
  int removed = 0;
  for (int i = 0; i < kSlots; ++i)
    if (g_state[i].load() == 2 && ::unlink(g_paths[i]) == 0) ++removed;
  write_all(signal == SIGINT ? "tidalfrag: interrupted (SIGINT)" : "tidalfrag: terminated (SIGTERM)");
  if (g_stage[0]) {
    write_all(" during stage '");
    write_all(g_stage);
    write_all("'");
  }
  write_all(removed > 0 ? "; nothing committed, its temporary files removed\n" : "; nothing half-written left\n");
  ::signal(signal, SIG_DFL);
  ::raise(signal);
}

volatile sig_atomic_t g_deferred_signal = 0;
struct sigaction g_before_int, g_before_term;

extern "C" void tidalfrag_deferring_handler(int signal) { g_deferred_signal = signal; }

}  // namespace

InterruptDeferral::InterruptDeferral() {
  g_deferred_signal = 0;
  struct sigaction action {};
  action.sa_handler = tidalfrag_deferring_handler;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &g_before_int);
  ::sigaction(SIGTERM, &action, &g_before_term);
}

InterruptDeferral::~InterruptDeferral() {
  ::sigaction(SIGINT, &g_before_int, nullptr);
  ::sigaction(SIGTERM, &g_before_term, nullptr);
}

int InterruptDeferral::pending() const { return g_deferred_signal; }

void install_interrupt_cleanup() {
  struct sigaction action {};
  action.sa_handler = tidalfrag_interrupt_handler;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

void set_interrupted_stage(const std::string& stage) {
  const std::size_t n = std::min(stage.size(), sizeof g_stage - 1);
  g_stage[0] = 0;
  std::memcpy(g_stage, stage.data(), n);
  g_stage[n] = 0;
}

TemporaryGuard::TemporaryGuard(const std::filesystem::path& path) {
  const std::string& text = path.native();
  if (text.size() >= kPathBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_state[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(g_paths[i], text.c_str(), text.size() + 1);
      g_state[i].store(2);
      slot_ = i;
      return;
    }
  }
}

TemporaryGuard::~TemporaryGuard() { release(); }

TemporaryGuard::TemporaryGuard(TemporaryGuard&& other) noexcept : slot_(other.slot_) { other.slot_ = -1; }

TemporaryGuard& TemporaryGuard::operator=(TemporaryGuard&& other) noexcept {
  if (this != &other) {
    release();
    slot_ = other.slot_;
    other.slot_ = -1;
  }
  return *this;
}

void TemporaryGuard::release() {
  if (slot_ < 0) return;
  g_state[slot_].store(1);
  g_paths[slot_][0] = 0;
  g_state[slot_].store(0);
  slot_ = -1;
}

}  // namespace tidalfrag
