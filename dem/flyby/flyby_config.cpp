#include "dem/flyby/flyby_config.hpp"

#include <algorithm>

#include "core/number_format.hpp"
#include "dem/scene/engine_sections.hpp"

namespace tidalfrag::dem {

namespace {

// end_time: a time since periastron, or `converged` with a `convergence:` section.
void read_end_time(ConfigNode& node, FlybyConfig& c) {
  if (node.has("end_time") && node.string("end_time", std::string()) == "converged") {
    c.end_converged = true;
    c.convergence = read_convergence_options(node.child("convergence"));
    c.end_time = c.convergence.max_time;
    return;
  }
  c.end_time = node.quantity("end_time", dim::time, constants::day);
  if (node.has("convergence")) node.fail("convergence",
                                        "given, but end_time is not 'converged'; remove the section (on the command "
                                        "line: --unset flyby.convergence)");
}

}  // namespace

FlybyConfig read_flyby_config(ConfigNode node, const SceneHeader& scene) {
  FlybyConfig c;
  c.star = scene.star;
  c.orbit = scene.orbit;
  // Every DemEffect: the engine's and the flyby's own stellar_tide, sintering and planet.
  c.effects = node.effect_list<DemEffect>("effects", {DemEffect::self_gravity, DemEffect::friction, DemEffect::rolling,
                                                      DemEffect::twisting, DemEffect::stellar_tide});
  c.material = read_material(node.child("material"));
  c.integration = read_integration(node.child("integration"), c.effects);

  if (node.has("start_time")) c.start_time = node.quantity("start_time", dim::time);
  c.start_tidal_fraction =
      node.quantity("start_tidal_fraction", dim::dimensionless, 0.01, Range::open(0.0, 1.0));
  read_end_time(node, c);
  c.relax_criterion = read_settle_criterion(node.child("relax"), &c.relax);
  c.initial_spin = read_initial_spin(node.child("initial_spin"));
  if (c.start_time && !(*c.start_time < c.end_time))
    node.fail("end_time", "must be later than start_time (" + readable_number(*c.start_time, 3) + " s)");

  c.sintering = c.effects.has(DemEffect::sintering);
  if (auto section = effect_section(node, DemEffect::sintering, c.effects, "flyby.effects")) {
    ConfigNode& s = *section;
    c.sintering_time = s.quantity("time", dim::time, 3.0 * constants::hour);
    const CohesionPreset preset = s.choice<CohesionPreset>("cohesion_preset", CohesionPreset::C5_2);
    c.sintering_cohesion = s.quantity("cohesion", dim::pressure, cohesion_preset(preset), Range::positive());
  }
  if (auto section = effect_section(node, DemEffect::planet, c.effects, "flyby.effects")) {
    ConfigNode& pl = *section;
    c.planet.mass = pl.quantity("mass", dim::mass, constants::M_jupiter, Range::positive());
    c.planet.semi_major_axis =
        pl.quantity("semi_major_axis", dim::length, 5.2 * constants::AU, Range::positive());
  }

  ConfigNode f = node.child("fragments");
  c.fragments.link_fraction =
      f.quantity("link_fraction", dim::dimensionless, 0.02, Range::closed(0.0, 1.0));
  c.fragments.merge_bound = f.boolean("merge_bound", false);
  c.statistics_min_mass = f.quantity("statistics_min_mass", dim::mass, 1e6, Range::nonnegative());
  c.fragment_min_spheres = f.integer("min_spheres", static_cast<long long>(kDefaultFragmentMinSpheres), 1, 1000000000);

  ConfigNode snap = node.child("snapshots");
  c.snapshot_times = snap.quantity_list("times", dim::time, std::vector<double>{});
  std::sort(c.snapshot_times.begin(), c.snapshot_times.end());
  // A snapshot outside the run would silently never be written.
  for (double t : c.snapshot_times) {
    if (t > c.end_time)
      snap.fail("times", "snapshot time " + readable_number(t, 3) + " s is after end_time " +
                             readable_number(c.end_time, 3) +
                             " s; allowed: times within the run (seconds since periastron)");
    if (c.start_time && t < *c.start_time)
      snap.fail("times", "snapshot time " + readable_number(t, 3) + " s is before start_time " +
                             readable_number(*c.start_time, 3) +
                             " s; allowed: times within the run (seconds since periastron)");
  }

  ConfigNode ck = node.child("checkpoint");
  c.checkpoints = ck.boolean("enabled", true);
  c.checkpoint_interval = ck.quantity("interval", dim::time, 0.0, Range::nonnegative());
  c.checkpoint_wall_interval =
      ck.quantity("wall_interval", dim::time, 1800.0, Range::positive());
  c.resume = ck.boolean("resume", true);

  c.exposure_interval = node.quantity("exposure_interval", dim::time, 1800.0, Range::positive());
  c.diagnostic_interval =
      node.quantity("diagnostic_interval", dim::time, 0.0, Range::nonnegative());
  c.progress_interval = node.quantity("progress_interval", dim::time, 10.0, Range::positive());
  c.resolved = node.resolved_yaml();
  return c;
}

}  // namespace tidalfrag::dem
