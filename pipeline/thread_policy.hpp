#pragma once
// How many threads a run uses and how they wait, on a machine other jobs share
// (docs/performance.md "Threads on a shared machine"). A run of T threads meets at a
// barrier many times a step; a preempted thread holds all the others there, and
// OpenMP's default wait (spinning for milliseconds) takes the core the preempted thread
// needs. So waiting threads spin only briefly, a run takes at most the cores that are
// free when it starts, and a long stage (the flyby) follows the load as it changes.
// OMP_NUM_THREADS, OMP_WAIT_POLICY and GOMP_SPINCOUNT are taken exactly.
#include <functional>
#include <string>

namespace tidalfrag::pipeline {

// How waiting threads wait unless the user set OMP_WAIT_POLICY or GOMP_SPINCOUNT: a
// short spin, then sleep. libgomp's default spins up to 300000 times (milliseconds),
// which on a busy machine takes the core a preempted thread of the same team needs;
// sleeping at once (OMP_WAIT_POLICY=passive) doubles tiny_flyby's 2-thread time on an
// idle machine. 1000 is what libgomp itself uses when it knows it is oversubscribed.
inline constexpr const char* kWaitVariable = "GOMP_SPINCOUNT";
inline constexpr const char* kWaitValue = "1000";

// libgomp reads its settings from the environment when it loads, before main(); so the
// program sets kWaitVariable and executes itself once more (/proc/self/exe, the same
// arguments). Call first thing in main(), before MPI_Init and before any thread starts.
// Returns without doing anything when the user chose a wait policy, when this is the
// second execution (its marker is then removed with the setting, so the plot scripts
// and other programs a run starts see the user's environment), or when exec fails.
void apply_wait_policy(char** argv);

// How waiting threads wait in this process, for `tidalfrag version`: the setting this
// program made, or the user's.
std::string wait_policy_description();

// The thread count of a run: OMP_NUM_THREADS when set (its first number), exactly;
// else the scene's `threads:` (0: all), but at most the CPUs this process may run on
// (sched_getaffinity) less those busy with other work at normal priority now (a 0.1 s
// sample of /proc/stat; work under `nice` yields to this run and does not count), and
// at least 1.
int run_threads(int scene_threads);

// How often a run following the load looks at it (wall seconds): reading /proc/stat and
// getrusage, a few microseconds.
inline constexpr double kFollowInterval = 30.0;

// Whether a run re-chooses its thread count as the load changes: not when
// OMP_NUM_THREADS is set or the scene says `threads: 1` (the user gets exactly what
// they set), and not on a single allowed CPU.
bool follows_load(int scene_threads);

// The thread count of a running stage, for StageContext::follow_threads: called with
// the count the stage runs on, it returns that count until `interval` wall seconds have
// passed since it last looked, then the count run_threads() would choose from the load
// over that window, with this process's own CPU time left out (its threads make the
// CPUs look busy); one info line when the count changes, with why. Empty when
// follows_load() is false. Cheap enough to call every few steps (a clock read).
std::function<int(int)> load_follower(int scene_threads, double interval = kFollowInterval);

// The policy itself, from given numbers (run_threads and load_follower both decide
// with it): `omp_num_threads` the environment's value ("" when unset), `allowed`
// CPUs, `busy` of them busy with other work (CPU equivalents).
int choose_threads(int scene_threads, const std::string& omp_num_threads, int allowed, double busy);

// The CPU equivalents busy with other work over a window of `seconds`: `busy` (from
// /proc/stat: user, system, interrupts, steal on the allowed CPUs) less this process's
// own `own_cpu_seconds` over the window when its work is counted there (`own_counted`:
// it runs at nice 0 or below; under `nice` its time shows as nice, which `busy` leaves
// out), never below 0.
double busy_by_others(double busy, double own_cpu_seconds, double seconds, bool own_counted);

// OMP_NUM_THREADS's first number ("4" or "4,2"), 0 when unset or not a count.
int omp_num_threads(const std::string& value);

}  // namespace tidalfrag::pipeline
