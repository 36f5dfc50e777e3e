// The paper's Fig. 1 claims at modest N (slow): phi 35 deg, C 0, 0.5 M_sun,
// 1 - e_0 = 1e-6, from the 1% tidal onset to +end after periastron.
//  - d_p = 6e8 m: the body survives (largest fragment >= 90% of the mass);
//  - d_p = 3.5e8 m: many fragments;
//  - more fragments at smaller d_p.
// N and the end time come from FLYBY_PHYSICS_N / FLYBY_PHYSICS_END_H (defaults 250, 3).
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>

#include "flyby_test_support.hpp"

namespace {

namespace fs = std::filesystem;

int count_n() { const char* s = std::getenv("FLYBY_PHYSICS_N"); return s ? std::atoi(s) : 250; }
std::string end_hours() { const char* s = std::getenv("FLYBY_PHYSICS_END_H"); return s ? s : "3"; }

std::string scene(const fs::path& dir, double dp) {
  return "name: fig1_check\nstages: [aggregate, flyby]\noutput_dir: " + dir.string() +
         "\nseed: 5\nthreads: 1\nstar: {mass: 0.5 M_sun, radius: 3.4e8 m}\n"
         "orbit: {periastron_distance: " + std::to_string(dp) + ", eccentricity: 0.999999}\n"
         "aggregate: {count: " + std::to_string(count_n()) + ", time_limit: 10}\n"
         "flyby:\n  end_time: " + end_hours() + " h\n"
         "  material: {preset: phi35, max_overlap_fraction: 0.05, expected_max_speed: 0.05}\n"
         "  integration: {steps_per_contact: 15, gravity_interval: 2, gravity_solver: direct}\n";
}

struct Outcome { std::size_t fragments = 0, big = 0; double largest = 0; };

Outcome run(double dp) {
  const fs::path agg = flyby_test::test_dir("flyby_physics_aggregate_" + std::to_string(count_n()));
  if (!fs::exists(agg / "aggregate.h5")) flyby_test::run_stage(scene(agg, 6e8), "aggregate", agg);
  const fs::path dir = flyby_test::test_dir("flyby_physics_dp" + std::to_string(dp));
  fs::remove(dir / "dem.h5");
  fs::copy_file(agg / "aggregate.h5", dir / "aggregate.h5", fs::copy_options::overwrite_existing);
  flyby_test::run_stage(scene(dir, dp), "flyby", dir);
  tidalfrag::ArtifactReader r(dir / "dem.h5", "tidalfrag.dem", 1);
  const auto m = r.read_doubles("fragments/mass");
  Outcome o;
  o.fragments = m.size();
  double total = 0;
  for (double x : m) { total += x; if (x >= 1e6) ++o.big; }
  o.largest = m.front() / total;
  std::cout << "d_p " << dp << " m: " << o.fragments << " fragments (" << o.big
            << " >= 1e6 kg), largest " << o.largest << " of the mass\n";
  return o;
}

TEST(FlybyPhysics, Figure1SurvivalAndFragmentationWithPeriastronDistance) {
  const Outcome far = run(6e8), mid = run(4.5e8), near = run(3.5e8);
  EXPECT_GE(far.largest, 0.9);
  EXPECT_GE(near.fragments, 10u);
  EXPECT_LT(near.largest, 0.5);
  EXPECT_GE(near.fragments, mid.fragments);
  EXPECT_GE(mid.fragments, far.fragments);
}

}  // namespace
