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

}  // namespace
