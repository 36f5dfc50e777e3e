// The flyby stage end to end on a tiny aggregate (a few hundred spheres built by the
// aggregate stage in the test): it runs, conserves what the centre-of-mass frame must
// conserve, spins the body up prograde, finds fragments, writes a readable dem.h5 with
// an XDMF sidecar, and a run interrupted by SIGINT resumes from its checkpoint.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <numeric>
#include <sstream>
#include <thread>

#include "core/constants.hpp"
#include "dem/flyby/flyby_snapshots.hpp"
#include "dem/flyby/tidal_field.hpp"
#include "flyby_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tidalfrag;

using flyby_test::tiny_scene;
fs::path fresh_dir(const std::string& name) { return flyby_test::fresh_dir(name, "flyby_tiny_aggregate"); }

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

TEST(FlybyStage, TinyFlybyEndToEnd) {
  const fs::path dir = fresh_dir("flyby_tiny");
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dem = flyby_test::run_stage(
      tiny_scene(dir, "  start_time: -1 h\n  snapshots: {times: [-0.5 h, 0 s]}\n"), "flyby", dir);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "tiny flyby wall time " << wall << " s\n";

  ArtifactReader r(dem, "tidalfrag.dem", 1);
  const Matrix pos = r.read_matrix("particles/position");
  const std::size_t n = pos.rows;
  ASSERT_EQ(n, 250u);
  ASSERT_EQ(pos.cols, 3u);
  EXPECT_EQ(r.units("particles/position"), "m");
  const auto mass = r.read_doubles("particles/mass");
  const double M = sum(mass);
  const double Rp = r.attribute_double("/", "body_radius");

  // Mass is conserved into the fragments, rows are sorted largest first, every
  // particle belongs to one row.
  const auto fmass = r.read_doubles("fragments/mass");
  const auto count = r.read_ints("fragments/count");
  const auto label = r.read_ints("particles/fragment");
  ASSERT_GE(fmass.size(), 1u);
  EXPECT_NEAR(sum(fmass), M, 1e-12 * M);
  EXPECT_EQ(std::accumulate(count.begin(), count.end(), std::int64_t{0}), static_cast<std::int64_t>(n));
  // Single spheres stay in the table; the fragment rule the later stages apply is recorded.
  EXPECT_EQ(r.attribute_double("/", "fragment_min_spheres"), 2.0);
  for (std::size_t k = 1; k < fmass.size(); ++k) EXPECT_GE(fmass[k - 1], fmass[k]);
  for (auto l : label) {
    ASSERT_GE(l, 0);
    ASSERT_LT(l, static_cast<std::int64_t>(fmass.size()));
  }
  for (const char* col : {"a", "b", "c", "b_over_a", "c_over_a", "bulk_density", "effective_spin_period",
                          "dynamic_inertia", "rotation_index", "orbital_energy", "energy_change_fraction",
                          "v_infinity", "periastron_distance", "eccentricity", "exposure_time"})
    EXPECT_EQ(r.read_doubles(std::string("fragments/") + col).size(), fmass.size()) << col;
  EXPECT_EQ(r.read_matrix("fragments/spin").rows, fmass.size());
  const auto c_over_a = r.read_doubles("fragments/c_over_a");
  const auto lambda = r.read_doubles("fragments/rotation_index");
  for (std::size_t k = 0; k < fmass.size(); ++k) {
    EXPECT_GT(c_over_a[k], 0.0);
    EXPECT_LE(c_over_a[k], 1.0 + 1e-12);
    EXPECT_GE(lambda[k], -1.0 - 1e-9);
    EXPECT_LE(lambda[k], 1.0 + 1e-9);
  }
  // Exposure times are exposure samples (every exposure_interval from the start) inside
  // the run. Which fragment comes out largest depends on the realisation (the tiny pile
  // breaks into ~18 pieces, the largest ~16% of the mass), so nothing here assumes that
  // the largest one keeps the parent's surface.
  const double start = r.attribute_double("/", "start_time");
  const double end = r.attribute_double("/", "end_time");
  const auto exposure = r.read_doubles("fragments/exposure_time");
  EXPECT_EQ(start, -constants::hour);
  std::size_t kept_parent_surface = 0, fresh_surface = 0;
  for (std::size_t k = 0; k < fmass.size(); ++k) {
    EXPECT_GE(exposure[k], start - 1.0) << "fragment " << k;
    EXPECT_LE(exposure[k], end + 1.0) << "fragment " << k;
    if (exposure[k] <= start + 1.0) ++kept_parent_surface;
    else ++fresh_surface;
  }
  // The outer layer keeps the parent's original surface and the fracture faces are
  // fresh: a body that broke has fragments of both kinds.
  ASSERT_GT(fmass.size(), 1u);
  EXPECT_GE(kept_parent_surface, 1u);
  EXPECT_GE(fresh_surface, 1u);
  // dem.h5 marks the first kind as the parent's original surface.
  const auto parent_surface = r.read_ints("fragments/parent_surface");
  ASSERT_EQ(parent_surface.size(), fmass.size());
  for (std::size_t k = 0; k < fmass.size(); ++k)
    EXPECT_EQ(parent_surface[k], exposure[k] <= start ? 1 : 0) << "fragment " << k;

  // Centre-of-mass frame: the tide's net force vanishes to first order in R_p/d, so
  // the total momentum stays ~0 (a missing R/|R|^3 term would give G M_s/d^2 ~ 0.5 m/s^2).
  const auto px = r.read_doubles("diagnostics/momentum_x");
  const auto py = r.read_doubles("diagnostics/momentum_y");
  const auto pz = r.read_doubles("diagnostics/momentum_z");
  const double v_esc = std::sqrt(2 * constants::G * M / Rp);
  for (std::size_t s = 0; s < px.size(); ++s)
    EXPECT_LT(std::sqrt(px[s] * px[s] + py[s] * py[s] + pz[s] * pz[s]), 1e-4 * M * v_esc) << "sample " << s;
  // The tidal torque spins the body up prograde (along the orbital angular momentum, +z).
  const auto lz = r.read_doubles("diagnostics/angular_momentum_z");
  const auto lx = r.read_doubles("diagnostics/angular_momentum_x");
  ASSERT_GE(lz.size(), 10u);
  EXPECT_NEAR(lz.front(), 0.0, 1e-9 * M * Rp * v_esc);
  EXPECT_GT(lz.back(), 0.0);
  // The out-of-plane part comes from the pile's products of inertia I_xz, I_yz (the tidal
  // torque's x component is 3 G M_s/d^3 r_y (I_zx r_x + I_zy r_y)), so its size depends on
  // the pile: measured L_z/|L_x| 99 from the jammed start (dem/flyby/relax.hpp settle_for_flyby;
  // 88 with an earlier settling schedule), above 100 from the older drag-held relax.
  EXPECT_GT(lz.back(), 50.0 * std::abs(lx.back()));
  // Periastron spin-up of order Omega_f = f V_p/d_p, f ~ 1 (paper, Methods "Ejection
  // condition"): |L| ~ 0.4 M R^2 Omega_f at least (the debris spreading afterwards only
  // adds orbital angular momentum about the centre of mass).
  const double omega_f = std::sqrt(2 * constants::G * 0.5 * constants::M_sun / 3.5e8) / 3.5e8;
  EXPECT_GT(lz.back(), 0.1 * 0.4 * M * Rp * Rp * omega_f);
  // Overlaps stay in the range the contact model was set up for.
  const auto overlap = r.read_doubles("diagnostics/max_overlap_fraction");
  EXPECT_LT(*std::max_element(overlap.begin(), overlap.end()), 0.25);

  // Snapshots and the XDMF sidecar for ParaView.
  EXPECT_TRUE(fs::exists(dir / "dem_snapshots" / "snapshot_0000.h5"));
  EXPECT_TRUE(fs::exists(dir / "dem_snapshots" / "snapshot_0001.h5"));
  std::ifstream x(dir / "dem_snapshots.xdmf");
  std::stringstream xs;
  xs << x.rdbuf();
  EXPECT_NE(xs.str().find("dem_snapshots/snapshot_0001.h5:/particles/position"), std::string::npos);
  EXPECT_NE(xs.str().find("dem.h5:/particles/position"), std::string::npos);
  ArtifactReader snap(dir / "dem_snapshots" / "snapshot_0001.h5", "tidalfrag.dem_snapshot", 1);
  EXPECT_NEAR(snap.attribute_double("/", "time"), 0.0, 1.0);
  // The checkpoint of a finished run is removed.
  EXPECT_FALSE(fs::exists(dir / "flyby_checkpoint"));
}

TEST(FlybyStage, DefaultStartIsTheOnePercentTidalOnset) {
  const fs::path dir = fresh_dir("flyby_default_start");
  const fs::path dem = flyby_test::run_stage(tiny_scene(dir, "", "-2.8 h"), "flyby", dir);
  ArtifactReader r(dem, "tidalfrag.dem", 1);
  const double M = r.attribute_double("/", "body_mass"), Rp = r.attribute_double("/", "body_radius");
  const double Ms = 0.5 * constants::M_sun;
  const KeplerOrbit orbit = dem::make_reference_orbit(Ms, M, 3.5e8, 0.999999);
  const double start = r.attribute_double("/", "start_time");
  // There the peak tide on the surface, 2 G M_s R_p/d^3, is 1% of G M/R_p^2.
  const double d = orbit.distance_at(start);
  EXPECT_NEAR(2 * Ms * Rp * Rp * Rp / (d * d * d) / M, 0.01, 1e-6);
  EXPECT_LT(start, -2.8 * constants::hour);  // ~8 d_p: about -2.9 h
  EXPECT_GT(start, -3.0 * constants::hour);
  // Nothing happens yet: one body, exposed at the start.
  EXPECT_EQ(r.read_doubles("fragments/mass").size(), 1u);
  EXPECT_NEAR(r.read_doubles("fragments/exposure_time")[0], start, 1.0);
  EXPECT_EQ(r.read_ints("fragments/parent_surface"), std::vector<std::int64_t>{1});
}

TEST(FlybyStage, RejectsUnknownEffectAndStraySections) {
  const fs::path dir = flyby_test::test_dir("flyby_bad_scene");
  EXPECT_THROW(flyby_test::run_stage(tiny_scene(dir, "  effects: [stellar_tide, glue]\n"), "flyby", dir),
               ConfigError);
  EXPECT_THROW(flyby_test::run_stage(tiny_scene(dir, "  sintering: {time: 3 h}\n"), "flyby", dir),
               ConfigError);
}

TEST(FlybyStage, InterruptedRunResumesFromItsCheckpoint) {
  const flyby_test::ResumePair runs = flyby_test::interrupted_and_whole_runs(
      [](const fs::path& dir, const std::string& extra) { return tiny_scene(dir, extra, "-1 h"); },
      fresh_dir("flyby_resume_whole"), fresh_dir("flyby_resume_cut"));
  ASSERT_TRUE(runs.interrupted) << "the run was not interrupted";
  ArtifactReader a(runs.whole / "dem.h5", "tidalfrag.dem", 1), b(runs.cut / "dem.h5", "tidalfrag.dem", 1);
  EXPECT_EQ(b.attribute_double("/", "resumed"), 1.0);
  EXPECT_EQ(a.attribute_double("/", "resumed"), 0.0);
  // The resumed run's wall time is that of both segments; the whole one's is its only one.
  EXPECT_EQ(a.attribute_double("/", "segments"), 1.0);
  EXPECT_EQ(b.attribute_double("/", "segments"), 2.0);
  EXPECT_EQ(a.attribute_double("/", "wall_time"), a.attribute_double("/", "segment_wall_time"));
  EXPECT_GT(b.attribute_double("/", "segment_wall_time"), 0.0);
  EXPECT_GT(b.attribute_double("/", "wall_time"), b.attribute_double("/", "segment_wall_time"));
  // One build ran both segments (another only with --resume-across-builds).
  EXPECT_EQ(b.read_strings("builds").size(), 1u);
  EXPECT_EQ(b.read_strings("builds"), a.read_strings("builds"));
  EXPECT_EQ(a.attribute_double("/", "steps"), b.attribute_double("/", "steps"));
  EXPECT_DOUBLE_EQ(a.attribute_double("/", "end_time"), b.attribute_double("/", "end_time"));
  EXPECT_EQ(a.read_doubles("fragments/mass").size(), b.read_doubles("fragments/mass").size());
  EXPECT_EQ(a.read_doubles("diagnostics/time").size(), b.read_doubles("diagnostics/time").size());
  // The settled start is recorded after a resume too (kept in the checkpoint state).
  EXPECT_EQ(b.attribute("/", "relax_stop_reason"), a.attribute("/", "relax_stop_reason"));
  EXPECT_EQ(b.attribute_double("/", "start_coordination"), a.attribute_double("/", "start_coordination"));
  EXPECT_EQ(b.attribute_double("/", "start_contact_histories"), a.attribute_double("/", "start_contact_histories"));
  // The resumed state continues the interrupted one: a restart from the aggregate or
  // with lost velocities would be off by metres. Bitwise identity is the known-failure
  // test in test_flyby_restart_exact.cpp (engine limitation, see docs/scene_flyby.md).
  const auto pa = a.read_matrix("particles/position").data, pb = b.read_matrix("particles/position").data;
  ASSERT_EQ(pa.size(), pb.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, std::abs(pa[i] - pb[i]));
  std::cout << "largest position difference resumed vs whole: " << worst << " m\n";
  EXPECT_LT(worst, 1e-3 * 100.0);  // measured 0.025 m (engine restart detail)
}

// The step loop asks due() before it fetches the particles (a copy into caller order):
// due() must be true exactly when take_due would write, and false for times already past.
TEST(SnapshotSeries, DueOnlyOnceItsNextTimeIsReached) {
  const fs::path dir = fresh_dir("snapshot_due");
  const dem::SnapshotSeries before(dir, {0.0, 10.0}, 2, -5.0, false);
  EXPECT_FALSE(before.due(-1.0));
  EXPECT_TRUE(before.due(0.0));
  EXPECT_TRUE(before.due(20.0));
  const dem::SnapshotSeries after_first(dir, {0.0, 10.0}, 2, 5.0, false);  // 0 is past
  EXPECT_FALSE(after_first.due(6.0));
  EXPECT_TRUE(after_first.due(10.0));
  const dem::SnapshotSeries all_past(dir, {0.0, 10.0}, 2, 15.0, false);
  EXPECT_FALSE(all_past.due(1e9));
  const dem::SnapshotSeries none(dir, {}, 0, -5.0, false);
  EXPECT_FALSE(none.due(0.0));
}

}  // namespace
