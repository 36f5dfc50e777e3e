#include "dynamics/drift_settings.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/constants.hpp"

namespace tidalfrag::dynamics {

namespace c = tidalfrag::constants;

std::vector<IsmPhase> default_ism_phases() {
  // Methods "Motion relative to the LSR": warm gas ~1e6 m^-3, cold neutral <~1e8,
  // molecular clouds 1e10..1e12 filling < 1 %; B ~ 1 nT, a few nT in clouds.
  return {{"warm", 1e6, 1e-9, 1e3, 0.6},
          {"cold_neutral", 1e8, 1e-9, 1e3, 0.39},
          {"molecular_cloud", 1e10, 3e-9, 1e3, 0.01}};
}


DriftSettings read_drift_settings(ConfigNode d) {
  DriftSettings s;
  s.effects = d.effect_list<DriftEffect>("effects", DriftEffects::all());

  s.age = d.quantity("age", dim::time, std::nullopt, Range::positive());
  s.initial_speed = d.quantity("initial_speed", dim::velocity, 0.0, Range::nonnegative());
  s.drag_coefficient = d.quantity("drag_coefficient", dim::dimensionless, 1.0, Range::positive());
  s.heating.dispersion_speed =
      d.quantity("stellar_dispersion_speed", dim::velocity, 1e4, Range::positive());
  s.heating.heating_time = d.quantity("heating_time", dim::time, c::Gyr, Range::positive());
  s.terminal_tolerance =
      d.quantity("terminal_tolerance", dim::dimensionless, 1e-2, Range::open(0.0, 1.0));
  s.output_points = static_cast<int>(d.integer("output_points", 201, 2, 1000000));

  ConfigNode body = d.child("body");
  s.body_source = body.choice<BodySource>("source", BodySource::scene);
  s.semi_major_axis = body.quantity("semi_major_axis", dim::length, 100.0, Range::positive());
  s.semi_minor_axis = body.quantity("semi_minor_axis", dim::length, 10.0, Range::positive());
  s.intermediate_axis =
      body.quantity("intermediate_axis", dim::length, s.semi_minor_axis, Range::positive());
  if (s.semi_minor_axis > s.semi_major_axis) {
    std::ostringstream m;
    m << "semi_minor_axis c = " << s.semi_minor_axis << " m exceeds semi_major_axis a = "
      << s.semi_major_axis << " m; allowed: c <= a";
    body.fail("semi_minor_axis", m.str());
  }
  if (s.intermediate_axis > s.semi_major_axis || s.intermediate_axis < s.semi_minor_axis)
    body.fail("intermediate_axis", "must lie between semi_minor_axis and semi_major_axis");
  s.density = body.quantity("density", dim::density, 1000.0, Range::positive());
  s.spin_period = body.quantity("spin_period", dim::time, 8.0 * c::hour, Range::positive());

  ConfigNode frag = d.child("fragments");
  // Escaping fragments of >= 1e6 kg (the paper's statistics) unless the scene says otherwise.
  s.fragments = read_fragment_selection(frag, FragmentSelection{true, 1e6});
  s.fragment_speed = frag.choice<FragmentSpeed>("initial_speed", FragmentSpeed::v_infinity);

  ConfigNode ism = d.child("ism");
  s.history = ism.choice<HistoryKind>("history", HistoryKind::averaged);
  s.cycle_time = ism.quantity("cycle_time", dim::time, 1e8 * c::yr, Range::positive());
  auto phase_nodes = ism.child_list("phases");
  if (phase_nodes.empty()) {
    s.phases = default_ism_phases();
  } else {
    for (auto& p : phase_nodes) {
      IsmPhase ph;
      ph.name = p.string("name");
      ph.number_density = p.quantity("number_density", dim::number_density, std::nullopt,
                                     Range::nonnegative());
      ph.magnetic_field =
          p.quantity("magnetic_field", dim::magnetic_field, std::nullopt, Range::nonnegative());
      ph.alfven_speed = p.quantity("alfven_speed", dim::velocity, 1e3, Range::positive());
      ph.residence_fraction =
          p.quantity("residence_fraction", dim::dimensionless, std::nullopt, Range::closed(0, 1));
      s.phases.push_back(ph);
    }
  }
  try {
    validate_phases(s.phases, ism.path());
  } catch (const std::invalid_argument& e) {
    ism.fail("phases", e.what());
  }

  ConfigNode spin = d.child("spin");
  s.inclination = spin.quantity("inclination", dim::angle, c::pi / 2, Range::closed(0.0, c::pi));
  s.damping_constant = spin.quantity("damping_constant", dim::dimensionless, 17.0, Range::positive());

  ConfigNode integ = d.child("integrator");
  s.integrator.stepper = integ.string("stepper", "msbdf", known_steppers());
  s.integrator.relative_tolerance =
      integ.quantity("relative_tolerance", dim::dimensionless, 1e-10, Range::open(0.0, 1.0));
  s.integrator.absolute_tolerance =
      integ.quantity("absolute_tolerance", dim::dimensionless, 1e-12, Range::positive());
  s.integrator.initial_step =
      integ.quantity("initial_step", dim::time, 1e6 * c::yr, Range::positive());
  s.integrator.max_steps = integ.integer("max_steps", 10000000, 1, 1LL << 40);

  ConfigNode pop = d.child("population");
  auto& P = s.population;
  P.count = pop.integer("count", 0, 0, 10000000);
  P.age = pop.quantity("age", dim::time, s.age, Range::positive());
  P.minimum_size = pop.quantity("minimum_size", dim::length, 1.0, Range::positive());
  P.maximum_size = pop.quantity("maximum_size", dim::length, 1e3, Range::positive());
  if (P.maximum_size <= P.minimum_size)
    pop.fail("maximum_size", "must exceed minimum_size");
  P.size_index = pop.quantity("size_index", dim::dimensionless, 3.5, Range::any());
  P.minimum_aspect = pop.quantity("minimum_aspect", dim::dimensionless, 0.1, Range::half_open(1e-3, 1.0));
  P.maximum_aspect = pop.quantity("maximum_aspect", dim::dimensionless, 1.0, Range::closed(1e-3, 1.0));
  if (P.maximum_aspect < P.minimum_aspect)
    pop.fail("maximum_aspect", "must be >= minimum_aspect");
  P.density = pop.quantity("density", dim::density, s.density, Range::positive());
  P.initial_speed = pop.quantity("initial_speed", dim::velocity, s.initial_speed, Range::nonnegative());
  P.reference_speed = pop.quantity("reference_speed", dim::velocity, 1e4, Range::positive());
  P.size_bins = static_cast<int>(pop.integer("size_bins", 12, 1, 1000));
  return s;
}

DriftProblem make_drift_problem(const DriftSettings& s, const DriftBody& body, double initial_speed, double age,
                                gsl_rng* rng) {
  DriftProblem pb;
  pb.body = body;
  pb.heating = s.heating;
  pb.effects = s.effects;
  pb.drag_coefficient = s.drag_coefficient;
  pb.phases = s.phases;
  pb.initial_speed = initial_speed;
  pb.age = age;
  pb.history = build_history(s.history, s.phases, age, s.cycle_time, rng);
  return pb;
}

}  // namespace tidalfrag::dynamics
