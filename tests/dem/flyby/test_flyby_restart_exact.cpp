// Known failure (labels slow, known_failure): a resumed flyby should be bitwise
// identical to an uninterrupted one (issue 5). It is not yet, because of two engine
// details outside the flyby code (docs/scene_flyby.md, "Restart"):
//  - Simulation::add_external_field() invalidates the fast forces that
//    read_checkpoint() restored, so the first step after a resume recomputes contact
//    forces (tangential/rolling springs are re-projected: last-bit changes);
//  - after read_checkpoint the clock is t_ckpt + (steps - steps_ckpt) dt instead of
//    t_start + steps dt, so the tide is evaluated at times that differ in the last bit.
// Granular dynamics amplify last-bit differences; measured: ~1e-4 m after 1800 s.
#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_EQ(a.read_doubles("diagnostics/total_energy"), b.read_doubles("diagnostics/total_energy"));
}

}  // namespace
