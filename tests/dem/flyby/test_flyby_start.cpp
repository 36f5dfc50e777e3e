// The flyby's jammed start and its converged end (dem/flyby/relax.hpp settle_for_flyby,
// dem/flyby/flyby_convergence.hpp) on the tiny test pile (N = 250, soft contacts).
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "core/kepler.hpp"
#include "dem/aggregate/aggregate_io.hpp"
#include "dem/flyby/flyby_convergence.hpp"
#include "dem/flyby/relax.hpp"
#include "dem/scene/engine_sections.hpp"
#include "dem/flyby/tidal_field.hpp"
#include "flyby_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tidalfrag;
using namespace tidalfrag::dem;

fs::path fresh_dir(const std::string& name) { return flyby_test::fresh_dir(name, "flyby_start_aggregate"); }

// The tiny scene's flyby material and integration (flyby_test::tiny_scene).
MaterialParameters tiny_material() {
  auto node = ConfigNode::load_string("{preset: phi35, max_overlap_fraction: 0.05, expected_max_speed: 0.05}\n", "m.yaml");
  return read_material(node);
}
SimulationOptions tiny_options() {
  SimulationOptions o;
  o.steps_per_contact = 15;
  o.gravity_interval = 2;
  o.gravity = "direct";
  o.effects = {DemEffect::self_gravity, DemEffect::friction, DemEffect::rolling, DemEffect::twisting};
  o.threads = 1;
  return o;
}

// Pairs with a non-zero tangential spring in a checkpoint of `sim`.
std::size_t stored_histories(const Simulation& sim, const fs::path& file) {
  sim.write_checkpoint(file);
  ArtifactReader r(file, "tidalfrag.dem_checkpoint", 1);
  const Matrix s = r.read_matrix("contacts/tangential_spring");
  std::size_t n = 0;
  for (std::size_t k = 0; k < s.rows; ++k)
    if (s(k, 0) != 0.0 || s(k, 1) != 0.0 || s(k, 2) != 0.0) ++n;
  return n;
}

double coordination(const Simulation& sim) {
  return 2.0 * static_cast<double>(sim.contacts().size()) / static_cast<double>(sim.particles().size());
}

TEST(FlybyStart, SettledPileStartsTheTideWithItsCoordinationAndHistories) {
  const fs::path dir = fresh_dir("flyby_start_settle");
  StoredAggregate agg = read_aggregate(dir / "aggregate.h5");
  const MaterialParameters material = tiny_material();
  const SettledStart settled =
      settle_for_flyby(agg.particles, material, tiny_options(), SettleCriterion{});
  const StartReport& r = settled.report;
  std::cout << "settled in " << r.contact_times << " contact times (" << r.stop_reason << "): Z "
            << r.stored_coordination << " -> " << r.coordination << ", K/|U| " << r.kinetic_to_potential
            << ", max overlap " << r.max_overlap << ", " << r.histories << " histories\n";
  // The criterion held (coordination and K/|U| levelled off) before the cap.
  EXPECT_EQ(r.stop_reason, "levelled");
  EXPECT_LT(r.contact_times, SettleCriterion{}.max_contact_times);
  EXPECT_LE(std::fabs(r.coordination - r.previous_coordination), 0.02 * r.coordination);
  // A jammed pile: the coordination of the stored, settled aggregate within 10%
  // (measured 3.37 -> 3.34), not the loose ~1.5 a drag-held relax ends with.
  EXPECT_GT(r.coordination, 3.0);
  EXPECT_NEAR(r.coordination, r.stored_coordination, 0.1 * r.stored_coordination);
  EXPECT_GT(r.histories, settled.contacts.first.size() / 20);
  for (std::size_t i = 0; i < settled.particles.size(); ++i) ASSERT_EQ(settled.particles.vx[i], 0.0);

  // The flyby's simulation, on the tide's clock, with those histories.
  const double Ms = 0.5 * constants::M_sun;
  const KeplerOrbit orbit = make_reference_orbit(Ms, agg.particles.total_mass(), 3.5e8, 0.999999);
  SimulationOptions o = tiny_options();
  o.start_time = -constants::hour;
  Simulation sim = simulation_from_start(settled, material, o, {std::make_shared<StellarTide>(Ms, orbit)});
  EXPECT_EQ(sim.time(), -constants::hour);
  EXPECT_EQ(sim.step_count(), 0u);
  EXPECT_FALSE(fs::exists(dir / "scratch.h5"));
  EXPECT_DOUBLE_EQ(coordination(sim), r.coordination);
  EXPECT_EQ(stored_histories(sim, dir / "start.h5"), r.histories);
  // A simulation built from the bare positions (the old start) has none.
  EXPECT_EQ(stored_histories(Simulation(settled.particles, material, tiny_options()), dir / "bare.h5"), 0u);
  // One window into the tide the pile is still the settled one: Z within 5%.
  const double window = SettleCriterion{}.window_contact_times * sim.material().contact_time;
  sim.advance_to(sim.time() + window);
  EXPECT_NEAR(coordination(sim), r.coordination, 0.05 * r.coordination);
}

TEST(FlybyStart, DemRecordsTheStart) {
  const fs::path dir = fresh_dir("flyby_start_record");
  const fs::path dem = flyby_test::run_stage(flyby_test::tiny_scene(dir, "  start_time: -1 h\n", "-0.9 h"), "flyby", dir);
  ArtifactReader r(dem, "tidalfrag.dem", 1);
  EXPECT_EQ(r.attribute("/", "relax_stop_reason"), "levelled");
  EXPECT_GT(r.attribute_double("/", "start_coordination"), 3.0);
  EXPECT_GT(r.attribute_double("/", "start_contact_histories"), 0.0);
  EXPECT_LT(r.attribute_double("/", "start_kinetic_to_potential"), 1e-3);
  EXPECT_GT(r.attribute_double("/", "start_max_overlap"), 0.0);
  EXPECT_EQ(r.attribute("/", "stop_reason"), "end_time");
  EXPECT_FALSE(fs::exists(dir / "flyby_relax_scratch.h5"));
}

// The tiny scene on a wide orbit (d_p = 1.2e9 m, the pile stays whole) and on its own
// (3.5e8 m): there the soft 250-sphere debris cloud stays bound and its touching groups
// keep joining and parting for hours (measured with two piles: the count changed at
// almost every 5-min check up to 6 h; or until +4.9 h, stopping at +5.4 h), so a cap
// at +40 min ends it.
std::string wide_orbit(std::string scene) {
  const std::string from = "periastron_distance: 3.5e8 m", to = "periastron_distance: 1.2e9 m";
  scene.replace(scene.find(from), from.size(), to);
  return scene;
}

TEST(FlybyEnd, ConvergedStopsOnceTheFragmentTableIsUnchangedOverTheWindow) {
  const fs::path dir = fresh_dir("flyby_converged");
  const fs::path dem = flyby_test::run_stage(
      wide_orbit(flyby_test::tiny_scene(dir, "  start_time: -1 h\n"
                                             "  convergence: {window: 30 min, max_time: 6 h, check_interval: 5 min}\n",
                                        "converged")),
      "flyby", dir);
  ArtifactReader r(dem, "tidalfrag.dem", 1);
  const double end = r.attribute_double("/", "end_time");
  const double last = r.attribute_double("/", "convergence_last_change");
  std::cout << "converged run: stop " << r.attribute("/", "stop_reason") << " at " << end / 3600
            << " h, last change " << last / 3600 << " h, " << r.read_doubles("fragments/mass").size() << " rows\n";
  EXPECT_EQ(r.attribute("/", "stop_reason"), "converged");
  EXPECT_LT(end, 6 * constants::hour);
  EXPECT_GE(last, 0.0);  // changes count from periastron
  EXPECT_GE(end - last, 30 * 60.0 - 1.0);
  EXPECT_LT(end - last, 30 * 60.0 + 5 * 60.0 + 60.0);  // stopped at the first check past the window
  EXPECT_GE(r.attribute_double("/", "convergence_checks"), 6.0);

  // Disrupted, with the table still changing when the cap comes, the cap ends it.
  const fs::path capped = fresh_dir("flyby_converged_cap");
  const fs::path dem2 = flyby_test::run_stage(
      flyby_test::tiny_scene(capped, "  start_time: -1 h\n"
                                     "  convergence: {window: 30 min, max_time: 40 min, check_interval: 5 min}\n",
                             "converged"),
      "flyby", capped);
  ArtifactReader c(dem2, "tidalfrag.dem", 1);
  EXPECT_EQ(c.attribute("/", "stop_reason"), "cap");
  EXPECT_NEAR(c.attribute_double("/", "end_time"), 40 * 60.0, 1.0);
  EXPECT_GT(c.attribute_double("/", "convergence_last_change"), 10 * 60.0);
}

TEST(FlybyEnd, SignatureSeesSeparationsEscapesAndShape) {
  FragmentCatalogue cat;
  cat.particle_fragment = {0, 0, 0, 1, 1, 2};
  cat.fragments.resize(3);
  cat.fragments[0].body.count = 3, cat.fragments[0].body.mass = 3, cat.fragments[0].body.a = 2,
  cat.fragments[0].body.c = 1;
  cat.fragments[1].body.count = 2, cat.fragments[1].body.mass = 2, cat.fragments[1].body.a = 2,
  cat.fragments[1].body.c = 0.5, cat.fragments[1].escaping = true;
  cat.fragments[2].body.count = 1, cat.fragments[2].body.mass = 1, cat.fragments[2].body.a = 1,
  cat.fragments[2].body.c = 1, cat.fragments[2].escaping = true;
  const FragmentSignature s = fragment_signature(cat, 2);
  EXPECT_EQ(s.count, 2);  // the single sphere is not a fragment
  EXPECT_EQ(s.largest_mass, 3.0);
  EXPECT_DOUBLE_EQ(s.median_c_over_a, 0.375);
  EXPECT_EQ(s.escaping, (std::vector<std::int64_t>{3}));
  FragmentSignature t = s;
  EXPECT_TRUE(t.same_as(s, 0.01));
  t.median_c_over_a += 0.02;
  EXPECT_FALSE(t.same_as(s, 0.01));
  t = s;
  t.escaping = {0, 3};
  EXPECT_FALSE(t.same_as(s, 0.01));
  // The tracker: a change restarts the window; state() round-trips.
  ConvergenceOptions o;
  o.window = 100;
  o.after = 0;
  ConvergenceTracker tr(o);
  EXPECT_FALSE(tr.check(-50, s));  // before `after`: does not count
  EXPECT_FALSE(tr.check(0, s));
  EXPECT_FALSE(tr.check(60, t));   // changed at 60
  EXPECT_FALSE(tr.check(150, t));
  ConvergenceTracker copy(o);
  copy.restore(tr.state());
  EXPECT_TRUE(copy.check(160, t));
  EXPECT_EQ(copy.last_change(), 60.0);
}

TEST(FlybyEnd, ProgressLineSaysHowCloseTheRunIsToConverging) {
  ConvergenceOptions o;
  o.window = 4 * 3600.0;
  o.max_time = 10 * 3600.0;
  ConvergenceTracker tr(o);
  tr.set_next_check(-3600.0);
  EXPECT_EQ(convergence_progress(tr, -7200.0), "table: compared from +0.0 h");  // `after` = periastron
  FragmentSignature s;
  s.count = 12, s.largest_mass = 1e9, s.median_c_over_a = 0.3;
  EXPECT_FALSE(tr.check(3600.0, s));
  EXPECT_EQ(convergence_progress(tr, 2.3 * 3600.0),
            "table: 12 fragments, unchanged for 1.3 of 4.0 h (ends at +5.0 h at the earliest)");
  FragmentSignature one = s;
  one.count = 1;
  EXPECT_FALSE(tr.check(7.5 * 3600.0, one));  // a change at +7.5 h: the cap at +10 h comes first
  EXPECT_EQ(convergence_progress(tr, 8 * 3600.0),
            "table: 1 fragment, unchanged for 0.5 of 4.0 h (ends at +10.0 h at the earliest)");
}

TEST(FlybyEnd, SignatureCanCompareOnlyThePapersTable) {
  // Two heavy fragments and a light one; a sphere's worth of mass lands on the largest.
  FragmentCatalogue cat;
  cat.particle_fragment = {0, 0, 0, 1, 1, 2, 2};
  cat.fragments.resize(3);
  for (std::size_t k = 0; k < 3; ++k) cat.fragments[k].body.a = 2, cat.fragments[k].body.c = 1;
  cat.fragments[0].body.count = 3, cat.fragments[0].body.mass = 3e9;
  cat.fragments[1].body.count = 2, cat.fragments[1].body.mass = 2e9;
  cat.fragments[2].body.count = 2, cat.fragments[2].body.mass = 5e5;  // below 1e6 kg
  const FragmentSignature all = fragment_signature(cat, 2);
  const FragmentSignature heavy = fragment_signature(cat, 2, 1e6);
  EXPECT_EQ(all.count, 3);
  EXPECT_EQ(heavy.count, 2);  // the light pair is not in the paper's statistics
  FragmentCatalogue grown = cat;
  grown.fragments[0].body.mass += 4e5;  // one sphere accreted: 1.3e-4 of the largest
  const FragmentSignature later = fragment_signature(grown, 2, 1e6);
  EXPECT_FALSE(later.same_as(heavy, 0.01));       // exact largest mass: a change
  EXPECT_TRUE(later.same_as(heavy, 0.01, 0.01));  // within 1%: the same table
  EXPECT_EQ(later.difference(heavy, 0.01), "largest_mass");
  EXPECT_EQ(later.difference(heavy, 0.01, 0.01), "");
  grown.fragments[0].body.mass = 3.1e9;  // 3% more: a merger, a change at 1%
  EXPECT_FALSE(fragment_signature(grown, 2, 1e6).same_as(heavy, 0.01, 0.01));
  // A light group growing past the threshold changes the count, unless one fragment more
  // or less is tolerated; two are not.
  grown = cat;
  grown.fragments[2].body.mass = 1.1e6;
  EXPECT_FALSE(fragment_signature(grown, 2, 1e6).same_as(heavy, 0.01, 0.01));
  EXPECT_TRUE(fragment_signature(grown, 2, 1e6).same_as(heavy, 0.01, 0.01, 1));
  EXPECT_EQ(fragment_signature(grown, 2, 1e6).difference(heavy, 0.01, 0.01), "count");
  const FragmentSignature two_fewer = fragment_signature(cat, 2, 2.5e9);  // only the largest
  EXPECT_FALSE(two_fewer.same_as(fragment_signature(grown, 2, 1e6), 1.0, 0.01, 1));
}

}  // namespace
