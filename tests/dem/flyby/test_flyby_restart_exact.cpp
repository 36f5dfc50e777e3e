// A resumed flyby is bitwise identical to an uninterrupted one. This needs
// the checkpoint to restore the cached fast forces together with the external fields
// (Simulation::read_checkpoint with fields, not add_external_field afterwards, which
// invalidates them) and the clock origin (time = t_start + steps dt in both runs);
// granular dynamics amplify any last-bit difference (it was 0.025 m after 1,500 s).
// The diagnostics are identical too: their sums run in the caller's order (energies of
// the contacts in the order of their ids, the tidal energy over the particles by id),
// never in the slots' order, which a resumed run sorts at its restart.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "dem/flyby/flyby_record.hpp"
#include "flyby_test_support.hpp"

namespace {

TEST(FlybyRestart, ResumedRunIsBitwiseIdentical) {
  const auto runs = flyby_test::interrupted_and_whole_runs(
      [](const std::filesystem::path& dir, const std::string& extra) {
        return flyby_test::tiny_scene(dir, extra, "-1 h");
      },
      flyby_test::fresh_dir("flyby_exact_whole", "flyby_exact_aggregate"),
      flyby_test::fresh_dir("flyby_exact_cut", "flyby_exact_aggregate"));
  ASSERT_TRUE(runs.interrupted);
  tidalfrag::ArtifactReader a(runs.whole / "dem.h5", "tidalfrag.dem", 1);
  tidalfrag::ArtifactReader b(runs.cut / "dem.h5", "tidalfrag.dem", 1);
  EXPECT_EQ(a.read_matrix("particles/position").data, b.read_matrix("particles/position").data);
  EXPECT_EQ(a.read_doubles("fragments/mass"), b.read_doubles("fragments/mass"));
  EXPECT_EQ(a.read_doubles("fragments/c_over_a"), b.read_doubles("fragments/c_over_a"));
  // Every diagnostics series, bit for bit (memcmp: NaN rows compare equal to themselves).
  std::size_t series = 0;
  for (const auto& q : tidalfrag::dem::diagnostic_series()) {
    const std::string name = std::string("diagnostics/") + q.name;
    ASSERT_TRUE(a.has(name)) << name;
    ASSERT_TRUE(b.has(name)) << name;
    const std::vector<double> x = a.read_doubles(name), y = b.read_doubles(name);
    ASSERT_EQ(x.size(), y.size()) << name;
    ASSERT_GT(x.size(), 2u) << name;
    std::size_t differing = 0;
    for (std::size_t k = 0; k < x.size(); ++k) differing += std::memcmp(&x[k], &y[k], sizeof(double)) != 0;
    EXPECT_EQ(differing, 0u) << name << ": " << differing << " of " << x.size() << " rows differ";
    ++series;
  }
  EXPECT_EQ(series, tidalfrag::dem::diagnostic_series().size());
}

TEST(FlybyThreads, FollowingTheLoadChangesNoBit) {
  // A flyby whose thread count changes 2 -> 1 -> 2 -> ... as a load follower would
  // decide it (every few dozen asks here), against a plain 2-thread run: every dataset
  // agrees bit for bit; only the thread_counts / thread_changes attributes differ.
  const std::string extra =
      "  effects: [self_gravity, friction, rolling, twisting, stellar_tide]\n"
      "  start_time: -1.5 h\n";
  const auto scene = [&](const std::filesystem::path& dir) { return flyby_test::tiny_scene(dir, extra, "-1.25 h"); };
  const auto plain = flyby_test::fresh_dir("flyby_threads_plain", "flyby_exact_aggregate");
  const auto follow = flyby_test::fresh_dir("flyby_threads_follow", "flyby_exact_aggregate");
  flyby_test::run_stage(scene(plain), "flyby", plain, 2);
  int asks = 0;
  flyby_test::run_stage(scene(follow), "flyby", follow, 2, [&](int current) {
    ++asks;
    return asks % 20 == 0 ? 3 - current : current;  // 2 -> 1 -> 2 ...
  });
  ASSERT_GT(asks, 40) << "too few asks for two changes";
  tidalfrag::ArtifactReader a(plain / "dem.h5", "tidalfrag.dem", 1);
  tidalfrag::ArtifactReader b(follow / "dem.h5", "tidalfrag.dem", 1);
  EXPECT_EQ(a.read_matrix("particles/position").data, b.read_matrix("particles/position").data);
  EXPECT_EQ(a.read_matrix("particles/velocity").data, b.read_matrix("particles/velocity").data);
  EXPECT_EQ(a.read_matrix("particles/spin").data, b.read_matrix("particles/spin").data);
  EXPECT_EQ(a.read_doubles("fragments/mass"), b.read_doubles("fragments/mass"));
  EXPECT_EQ(a.read_doubles("diagnostics/total_energy"), b.read_doubles("diagnostics/total_energy"));
  const auto ea = a.read_doubles("particles/exposure_time"), eb = b.read_doubles("particles/exposure_time");
  ASSERT_EQ(ea.size(), eb.size());  // NaN where never exposed: compared bit for bit
  EXPECT_EQ(std::memcmp(ea.data(), eb.data(), ea.size() * sizeof(double)), 0);
  EXPECT_EQ(a.attribute("/", "thread_counts"), "2");
  EXPECT_EQ(a.attribute_double("/", "thread_changes"), 0.0);
  const std::string counts = b.attribute("/", "thread_counts");
  EXPECT_EQ(counts.rfind("2,1,2", 0), 0u) << counts;
  EXPECT_EQ(b.attribute_double("/", "thread_changes"), static_cast<double>(asks / 20)) << counts;
}

}  // namespace
