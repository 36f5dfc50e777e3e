#include "core/interrupt.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>

#include "core/safe_file.hpp"

namespace tidalfrag {

namespace {

// Paths the handler acts on: 0 free, 1 being filled or cleared, 2 holds a path.
template <int Slots>
struct PathSlots {
  std::atomic<int> state[Slots];
  char path[Slots][PATH_MAX];

  int take(const std::string& text) {
    if (text.empty() || text.size() >= PATH_MAX) return -1;
    for (int i = 0; i < Slots; ++i) {
      int expected = 0;
      if (state[i].compare_exchange_strong(expected, 1)) {
        std::memcpy(path[i], text.c_str(), text.size() + 1);
        state[i].store(2);
        return i;
      }
    }
    return -1;
  }
  void give_back(int i) {
    state[i].store(1);
    path[i][0] = 0;
    state[i].store(0);
  }
};

constexpr int kTemporarySlots = 64;
constexpr int kFolderSlots = 8;
constexpr int kChildSlots = 8;
PathSlots<kTemporarySlots> g_temporaries;
PathSlots<kFolderSlots> g_folders;
std::atomic<int> g_child_state[kChildSlots];
std::atomic<pid_t> g_child_pid[kChildSlots];
// Registrations that found no free slot: the message then cannot promise a clean exit.
std::atomic<int> g_uncovered{0};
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

void sleep_ms(long ms) {
  struct timespec t {0, ms * 1000000L};
  while (::nanosleep(&t, &t) != 0 && errno == EINTR) {
  }
}

// Removes what is inside the open directory `dir` (closed here), then nothing else:
// the caller removes the directory itself. Async-signal-safe (getdents64, unlinkat).
void empty_directory(int dir, int depth) {
  struct LinuxDirent64 {
    std::uint64_t d_ino;
    std::int64_t d_off;
    unsigned short d_reclen;
    unsigned char d_type;
    char d_name[];
  };
  alignas(8) char buf[4096];
  for (;;) {
    const long n = ::syscall(SYS_getdents64, dir, buf, sizeof buf);
    if (n <= 0) break;
    for (long at = 0; at < n;) {
      const auto* e = reinterpret_cast<const LinuxDirent64*>(buf + at);
      at += e->d_reclen;
      const char* name = e->d_name;
      if (name[0] == '.' && (name[1] == 0 || (name[1] == '.' && name[2] == 0))) continue;
      if (::unlinkat(dir, name, 0) == 0) continue;
      if (errno != EISDIR && errno != EPERM) continue;
      if (depth <= 0) continue;
      const int sub = ::openat(dir, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
      if (sub < 0) continue;
      empty_directory(sub, depth - 1);
      ::unlinkat(dir, name, AT_REMOVEDIR);
    }
  }
  ::close(dir);
}

bool remove_folder(const char* path) {
  for (int attempt = 0; attempt < 4; ++attempt) {  // the program may still be adding files
    const int dir = ::open(path, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (dir < 0) return errno == ENOENT;
    empty_directory(dir, 4);
    if (::rmdir(path) == 0 || errno == ENOENT) return true;
  }
  return false;
}

// The children first: they may still be writing temporaries of their own.
void end_children(int signal) {
  pid_t pids[kChildSlots];
  bool exited[kChildSlots];
  int n = 0;
  for (int i = 0; i < kChildSlots; ++i)
    if (g_child_state[i].load() == 2) {
      pids[n] = g_child_pid[i].load();
      exited[n] = false;
      if (pids[n] > 0) ::kill(-pids[n], signal);
      ++n;
    }
  if (n == 0) return;
  for (int tick = 0; tick < 200; ++tick) {  // 2 s to finish
    bool all = true;
    for (int k = 0; k < n; ++k) {
      if (exited[k]) continue;
      int status = 0;
      const pid_t got = ::waitpid(pids[k], &status, WNOHANG);
      exited[k] = got == pids[k] || (got < 0 && errno == ECHILD);
      all = all && exited[k];
    }
    if (all) break;
    sleep_ms(10);
  }
  for (int k = 0; k < n; ++k) {
    ::kill(-pids[k], SIGKILL);  // what is left of its group (and the child, if it did not exit)
    int status = 0;
    if (!exited[k])
      while (::waitpid(pids[k], &status, 0) < 0 && errno == EINTR) {
      }
    remove_recorded_temporaries_of(pids[k]);
  }
}

extern "C" void tidalfrag_interrupt_handler(int signal) {
  // Only async-signal-safe calls: kill, waitpid, nanosleep, unlink, getdents64,
  // unlinkat, rmdir, write, signal, raise.
  end_children(signal);
  int removed = 0, kept = 0;
  for (int i = 0; i < kTemporarySlots; ++i)
    if (g_temporaries.state[i].load() == 2) {
      if (::unlink(g_temporaries.path[i]) == 0) ++removed;
      else if (errno != ENOENT) ++kept;
    }
  for (int i = 0; i < kFolderSlots; ++i)
    if (g_folders.state[i].load() == 2) {
      if (remove_folder(g_folders.path[i])) ++removed;
      else ++kept;
    }
  write_all(signal == SIGINT ? "tidalfrag: interrupted (SIGINT)" : "tidalfrag: terminated (SIGTERM)");
  if (g_stage[0]) {
    write_all(" during stage '");
    write_all(g_stage);
    write_all("'");
  }
  if (kept > 0 || g_uncovered.load() > 0)
    write_all("; nothing committed, but some temporary files could not be removed (names with "
              "'.tmp~tidalfrag-'; the next run in that folder removes those it recorded)\n");
  else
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
  slot_ = g_temporaries.take(path.native());
  if (slot_ < 0) {
    uncovered_ = true;
    ++g_uncovered;
  }
}

TemporaryGuard::~TemporaryGuard() { release(); }

TemporaryGuard::TemporaryGuard(TemporaryGuard&& other) noexcept : slot_(other.slot_), uncovered_(other.uncovered_) {
  other.slot_ = -1;
  other.uncovered_ = false;
}

TemporaryGuard& TemporaryGuard::operator=(TemporaryGuard&& other) noexcept {
  if (this != &other) {
    release();
    slot_ = other.slot_;
    uncovered_ = other.uncovered_;
    other.slot_ = -1;
    other.uncovered_ = false;
  }
  return *this;
}

void TemporaryGuard::release() {
  if (uncovered_) {
    --g_uncovered;
    uncovered_ = false;
  }
  if (slot_ < 0) return;
  g_temporaries.give_back(slot_);
  slot_ = -1;
}

ScratchFolderGuard::ScratchFolderGuard(const std::filesystem::path& path) {
  std::error_code ec;
  slot_ = g_folders.take(std::filesystem::absolute(path, ec).native());
  if (slot_ < 0) {
    uncovered_ = true;
    ++g_uncovered;
  }
}

ScratchFolderGuard::~ScratchFolderGuard() { release(); }

void ScratchFolderGuard::release() {
  if (uncovered_) {
    --g_uncovered;
    uncovered_ = false;
  }
  if (slot_ < 0) return;
  g_folders.give_back(slot_);
  slot_ = -1;
}

ChildGuard::ChildGuard(pid_t pid) {
  for (int i = 0; i < kChildSlots && pid > 0; ++i) {
    int expected = 0;
    if (g_child_state[i].compare_exchange_strong(expected, 1)) {
      g_child_pid[i].store(pid);
      g_child_state[i].store(2);
      slot_ = i;
      return;
    }
  }
  uncovered_ = true;
  ++g_uncovered;
}

ChildGuard::~ChildGuard() { release(); }

void ChildGuard::release() {
  if (uncovered_) {
    --g_uncovered;
    uncovered_ = false;
  }
  if (slot_ < 0) return;
  g_child_state[slot_].store(1);
  g_child_pid[slot_].store(0);
  g_child_state[slot_].store(0);
  slot_ = -1;
}

}  // namespace tidalfrag
