#include "pipeline/thread_policy.hpp"

#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "core/log.hpp"

namespace tidalfrag::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

// Set in the second execution only, so it happens once.
constexpr const char* kMarker = "TIDALFRAG_WAIT_POLICY_APPLIED";

// Busy and total clock ticks of each CPU so far (/proc/stat "cpuN" lines). Busy is
// user, system, interrupts and steal: not `nice`, whose work yields to a run at normal
// priority, and not idle or I/O wait.
struct CpuTicks {
  unsigned long long busy = 0, total = 0;
};
std::map<int, CpuTicks> cpu_ticks() {
  std::map<int, CpuTicks> out;
  std::ifstream in("/proc/stat");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("cpu", 0) != 0 || line.size() < 4 || !std::isdigit(static_cast<unsigned char>(line[3]))) continue;
    std::istringstream fields(line.substr(3));
    int cpu = 0;
    unsigned long long user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
    fields >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal;
    out[cpu] = {user + system + irq + softirq + steal, user + nice + system + idle + iowait + irq + softirq + steal};
  }
  return out;
}

// CPU seconds this process has used so far, all its threads (user + system).
double own_cpu_seconds() {
  rusage u{};
  if (::getrusage(RUSAGE_SELF, &u) != 0) return 0.0;
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(u.ru_utime) + seconds(u.ru_stime);
}

// Whether this process's own work shows as busy in /proc/stat: at nice 0 or below it
// counts as user time; under `nice` it counts as nice, which the sample leaves out.
bool own_work_counts_as_busy() {
  errno = 0;
  const int nice = ::getpriority(PRIO_PROCESS, 0);
  return errno != 0 || nice <= 0;
}

// The CPUs this process may run on; false when the mask cannot be read.
bool allowed_cpus(cpu_set_t& allowed) {
  CPU_ZERO(&allowed);
  return ::sched_getaffinity(0, sizeof allowed, &allowed) == 0;
}

// The load of the allowed CPUs between two moments: the CPU equivalents busy with
// other processes' work at normal priority since the window began.
class LoadWindow {
 public:
  explicit LoadWindow(const cpu_set_t& allowed) : allowed_(allowed) { restart(); }
  // The CPU equivalents busy with other work over the window so far, and how long it
  // has run (s); starts the next window.
  double busy_by_others_and_restart(double& seconds) {
    const auto ticks = cpu_ticks();
    const double own = own_cpu_seconds();
    const auto now = Clock::now();
    double busy = 0.0;
    for (const auto& [cpu, after] : ticks) {
      const auto before = ticks_.find(cpu);
      if (cpu >= CPU_SETSIZE || !CPU_ISSET(cpu, &allowed_) || before == ticks_.end()) continue;
      const double total = static_cast<double>(after.total - before->second.total);
      if (total > 0) busy += static_cast<double>(after.busy - before->second.busy) / total;
    }
    seconds = std::chrono::duration<double>(now - at_).count();
    const double others = busy_by_others(busy, own - own_, seconds, own_work_counts_as_busy());
    ticks_ = ticks;
    own_ = own;
    at_ = now;
    return others;
  }
  void restart() {
    ticks_ = cpu_ticks();
    own_ = own_cpu_seconds();
    at_ = Clock::now();
  }

 private:
  cpu_set_t allowed_;
  std::map<int, CpuTicks> ticks_;
  double own_ = 0.0;
  Clock::time_point at_;
};

std::string readable_busy(double busy) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", busy);
  return text;
}

// Why the policy chose a count, for the log: `busy` of the `count` CPUs were busy with
// other work `when`.
std::string load_reason(int count, double busy, const std::string& when) {
  return "of the " + std::to_string(count) + " CPUs this run may use, " + readable_busy(busy) +
         " are busy with other work at normal priority " + when +
         " (threads wait for each other at every step; OMP_NUM_THREADS=N takes N exactly)";
}

// What wait_policy_description() says; set once, in apply_wait_policy().
std::string g_wait_policy = "OpenMP's default (this program could not set its own)";

}  // namespace

void apply_wait_policy(char** argv) {
  if (std::getenv(kMarker)) {
    g_wait_policy = std::string(kWaitVariable) + "=" + kWaitValue +
                    " (set by tidalfrag; OMP_WAIT_POLICY or GOMP_SPINCOUNT in the environment take precedence)";
    // libgomp has read it: the programs a run starts get the user's environment back.
    ::unsetenv(kWaitVariable);
    ::unsetenv(kMarker);
    return;
  }
  for (const char* user : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"})
    if (const char* value = std::getenv(user)) {
      g_wait_policy = std::string(user) + "=" + value + " (from the environment)";
      return;  // the user's choice, exactly
    }
  ::setenv(kWaitVariable, kWaitValue, 1);
  ::setenv(kMarker, "1", 1);
  ::execv("/proc/self/exe", argv);
  // No /proc or no exec: run on with OpenMP's defaults.
  ::unsetenv(kWaitVariable);
  ::unsetenv(kMarker);
}

std::string wait_policy_description() { return g_wait_policy; }

int omp_num_threads(const std::string& value) {
  char* end = nullptr;
  const long n = std::strtol(value.c_str(), &end, 10);
  return end != value.c_str() && n > 0 && n <= 1024 ? static_cast<int>(n) : 0;
}

int choose_threads(int scene_threads, const std::string& omp_num_threads_value, int allowed, double busy) {
  if (const int n = omp_num_threads(omp_num_threads_value)) return n;
  const long free_cpus = std::max(1L, std::min<long>(allowed, std::lround(static_cast<double>(allowed) - busy)));
  return static_cast<int>(scene_threads > 0 ? std::min<long>(scene_threads, free_cpus) : free_cpus);
}

double busy_by_others(double busy, double own_cpu_seconds, double seconds, bool own_counted) {
  const double own = own_counted && seconds > 0.0 ? own_cpu_seconds / seconds : 0.0;
  return std::max(0.0, busy - own);
}

namespace {

std::string omp_environment() {
  const char* env = std::getenv("OMP_NUM_THREADS");
  return env ? env : "";
}

}  // namespace

bool follows_load(int scene_threads) {
  cpu_set_t allowed;
  return omp_num_threads(omp_environment()) == 0 && scene_threads != 1 && allowed_cpus(allowed) &&
         CPU_COUNT(&allowed) > 1;
}

int run_threads(int scene_threads) {
  const std::string omp = omp_environment();
  if (omp_num_threads(omp) > 0 || scene_threads == 1) return choose_threads(scene_threads, omp, 1, 0.0);
  cpu_set_t allowed;
  if (!allowed_cpus(allowed))
    return scene_threads > 0 ? scene_threads : static_cast<int>(std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN)));
  const int count = CPU_COUNT(&allowed);
  double busy = 0.0;
  if (count > 1) {
    LoadWindow window(allowed);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    double seconds = 0.0;
    busy = window.busy_by_others_and_restart(seconds);
  }
  const int threads = choose_threads(scene_threads, "", count, busy);
  const int asked = scene_threads > 0 ? scene_threads : count;
  if (threads < asked)
    log::info("threads: " + std::to_string(threads) + " instead of " + std::to_string(asked) + ": " +
              load_reason(count, busy, "now"));
  return threads;
}

std::function<int(int)> load_follower(int scene_threads, double interval) {
  if (!follows_load(scene_threads)) return {};
  cpu_set_t allowed;
  allowed_cpus(allowed);
  const int count = CPU_COUNT(&allowed);
  auto window = std::make_shared<LoadWindow>(allowed);
  auto next = std::make_shared<Clock::time_point>(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                                     std::chrono::duration<double>(interval)));
  return [=](int current) {
    const auto now = Clock::now();
    if (now < *next) return current;
    *next = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval));
    double seconds = 0.0;
    const double busy = window->busy_by_others_and_restart(seconds);
    const int threads = choose_threads(scene_threads, "", count, busy);
    if (threads != current)
      log::info("threads: " + std::to_string(current) + " -> " + std::to_string(threads) + " from now on: " +
                load_reason(count, busy, "over the last " + readable_busy(seconds) + " s (this run's own work left out)"));
    return threads;
  };
}

}  // namespace tidalfrag::pipeline
