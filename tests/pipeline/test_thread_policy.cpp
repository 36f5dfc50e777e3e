// The thread count of a run (pipeline/thread_policy.hpp): OMP_NUM_THREADS is taken
// exactly; the scene's `threads:` (0: all) is capped by the CPUs that are free, at the
// start and, following the load, during a run (this process's own work left out).
#include <gtest/gtest.h>
#include <sched.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <utility>

#include "pipeline/thread_policy.hpp"

namespace {

using tidalfrag::pipeline::choose_threads;
using tidalfrag::pipeline::omp_num_threads;
using tidalfrag::pipeline::busy_by_others;
using tidalfrag::pipeline::follows_load;
using tidalfrag::pipeline::load_follower;

// OMP_NUM_THREADS set (or unset: nullptr) for one scope.
class ScopedOmpNumThreads {
 public:
  explicit ScopedOmpNumThreads(const char* value) {
    if (const char* old = std::getenv("OMP_NUM_THREADS")) old_ = old, had_ = true;
    if (value) ::setenv("OMP_NUM_THREADS", value, 1);
    else ::unsetenv("OMP_NUM_THREADS");
  }
  ~ScopedOmpNumThreads() {
    if (had_) ::setenv("OMP_NUM_THREADS", old_.c_str(), 1);
    else ::unsetenv("OMP_NUM_THREADS");
  }

 private:
  std::string old_;
  bool had_ = false;
};

int allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  return ::sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 1;
}

TEST(ThreadPolicy, OmpNumThreadsIsTakenExactly) {
  EXPECT_EQ(choose_threads(3, "8", 2, 2.0), 8);  // over the scene's threads:, whatever the load
  EXPECT_EQ(choose_threads(0, "8", 2, 2.0), 8);
  EXPECT_EQ(choose_threads(0, "4,2", 16, 0.0), 4);
}

TEST(ThreadPolicy, TheScenesCountIsCappedByTheFreeCpus) {
  EXPECT_EQ(choose_threads(2, "", 2, 0.0), 2);
  EXPECT_EQ(choose_threads(2, "", 2, 1.0), 1);   // a busy core: one thread, not two waiting on it
  EXPECT_EQ(choose_threads(4, "", 16, 1.0), 4);
  EXPECT_EQ(choose_threads(1, "", 2, 2.0), 1);
}

TEST(ThreadPolicy, AutomaticCountIsTheFreeCpus) {
  EXPECT_EQ(choose_threads(0, "", 2, 0.0), 2);
  EXPECT_EQ(choose_threads(0, "", 2, 0.3), 2);
  EXPECT_EQ(choose_threads(0, "", 2, 0.9), 1);   // one core busy: one thread
  EXPECT_EQ(choose_threads(0, "", 2, 2.0), 1);   // never fewer than one
  EXPECT_EQ(choose_threads(0, "", 16, 5.2), 11);
  EXPECT_EQ(choose_threads(0, "junk", 2, 0.0), 2);  // not a count: as if unset
}

TEST(ThreadPolicy, OmpNumThreadsIsReadLikeOpenMp) {
  const std::pair<const char*, int> cases[] = {{"", 0}, {"0", 0}, {"-2", 0}, {"x", 0}, {"6", 6}, {"6,3", 6}};
  for (const auto& [text, count] : cases) EXPECT_EQ(omp_num_threads(text), count) << "'" << text << "'";
}

TEST(ThreadPolicy, OwnWorkIsLeftOutOfTheLoad) {
  // Two threads of this run kept two CPUs busy over 30 s: nothing else is busy.
  EXPECT_DOUBLE_EQ(busy_by_others(2.0, 60.0, 30.0, true), 0.0);
  // Beside one busy process: a third of each of the two CPUs' time went to it... 
  EXPECT_NEAR(busy_by_others(2.0, 40.0, 30.0, true), 2.0 / 3.0, 1e-12);
  // ... which the policy reads as one CPU taken: one thread.
  EXPECT_EQ(choose_threads(0, "", 2, busy_by_others(2.0, 40.0, 30.0, true)), 1);
  // A run under `nice` shows as nice time, which `busy` never held: nothing to subtract.
  EXPECT_DOUBLE_EQ(busy_by_others(1.0, 60.0, 30.0, false), 1.0);
  EXPECT_DOUBLE_EQ(busy_by_others(0.0, 0.1, 0.0, true), 0.0);   // an empty window
  EXPECT_DOUBLE_EQ(busy_by_others(0.5, 30.0, 30.0, true), 0.0);  // tick rounding: never below 0
}

TEST(ThreadPolicy, FollowsTheLoadOnlyWhenTheCountIsFree) {
  {
    const ScopedOmpNumThreads set("2");
    EXPECT_FALSE(follows_load(0));  // a cluster job gets exactly what it set
    EXPECT_FALSE(static_cast<bool>(load_follower(0)));
  }
  const ScopedOmpNumThreads unset(nullptr);
  EXPECT_FALSE(follows_load(1));
  EXPECT_FALSE(static_cast<bool>(load_follower(1)));
  EXPECT_EQ(follows_load(0), allowed_cpus() > 1);
  EXPECT_EQ(follows_load(2), allowed_cpus() > 1);
}

TEST(ThreadPolicy, TheFollowerLooksOncePerIntervalAndKeepsToTheBounds) {
  const ScopedOmpNumThreads unset(nullptr);
  if (allowed_cpus() < 2) GTEST_SKIP() << "one allowed CPU: nothing to follow";
  auto follow = load_follower(2, 0.05);
  ASSERT_TRUE(static_cast<bool>(follow));
  EXPECT_EQ(follow(2), 2);  // within the first interval: the count it runs on
  EXPECT_EQ(follow(1), 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  const int chosen = follow(2);  // the policy's choice over the window
  EXPECT_GE(chosen, 1);
  EXPECT_LE(chosen, 2);  // never above the scene's threads:
  EXPECT_EQ(follow(chosen), chosen);  // and the next look is an interval away
}

}  // namespace
