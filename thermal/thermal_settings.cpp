#include "thermal/thermal_settings.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/number_format.hpp"
#include "core/constants.hpp"

namespace tidalfrag::thermal {

namespace {

void read_material(ConfigNode m, ThermalSettings& s) {
  ThermalMaterial& mat = s.material;
  mat.albedo = m.quantity("albedo", dim::dimensionless, mat.albedo, Range::half_open(0.0, 1.0));
  mat.emissivity = m.quantity("emissivity", dim::dimensionless, mat.emissivity, Range::closed(0.0, 1.0));
  mat.conductivity = m.quantity("conductivity", dim::thermal_conductivity, mat.conductivity, Range::positive());
  mat.density = m.quantity("density", dim::density, mat.density, Range::positive());
  mat.heat_capacity = m.quantity("heat_capacity", dim::specific_heat, mat.heat_capacity, Range::positive());
}

// Effect ice_retreat (thermal/ice_retreat.hpp): the species, their ice fraction and
// starting depth (shared keys, or per species under its name), and the mantle.
IceRetreat read_ice_retreat(ConfigNode r, const ThermalMaterial& material) {
  const Range kFraction{0.0, 1.0, false, true};  // (0, 1]
  IceRetreat out;
  const auto names = r.string_list("species", std::vector<std::string>{"H2O"}, ice_species_names());
  if (names.empty()) r.fail("species", "needs at least one of H2O, CO2, CO");
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (names[i] == names[j]) r.fail("species", "lists " + names[i] + " twice");
  const double fraction = r.quantity("ice_mass_fraction", dim::dimensionless, 0.5, kFraction);
  const double depth = r.quantity("initial_depth", dim::length, 0.0, Range::nonnegative());
  for (const auto& name : names) {
    IceSpecies sp = ice_species_defaults(name);
    ConfigNode own = r.child(name);
    const double f = own.quantity("ice_mass_fraction", dim::dimensionless, fraction, kFraction);
    sp.ice_density = f * material.density;
    sp.initial_depth = own.quantity("initial_depth", dim::length, depth, Range::nonnegative());
    sp.vapour.prefactor = own.quantity("pressure_prefactor", dim::pressure, sp.vapour.prefactor, Range::positive());
    sp.vapour.temperature =
        own.quantity("pressure_temperature", dim::temperature, sp.vapour.temperature, Range::positive());
    const Dimension specific_energy{0, 2, -2};
    sp.latent_heat = own.quantity("latent_heat", specific_energy, sp.latent_heat, Range::positive());
    out.species.push_back(sp);
  }
  double total = 0.0;
  for (const auto& sp : out.species) total += sp.ice_density / material.density;
  if (total > 1.0 + 1e-12)
    r.fail("ice_mass_fraction", "the species' ice mass fractions add up to " + readable_number(total) +
                                    " > 1; give each its own, e.g. {H2O: {ice_mass_fraction: 0.4}, CO: "
                                    "{ice_mass_fraction: 0.05}}");
  MantleTransport& m = out.mantle;
  m.porosity = r.quantity("porosity", dim::dimensionless, m.porosity, Range::half_open(0.0, 1.0));
  m.grain_radius = r.quantity("grain_radius", dim::length, m.grain_radius, Range::positive());
  m.tortuosity = r.quantity("tortuosity", dim::dimensionless, m.tortuosity, Range::closed(1.0, 1e6));
  return out;
}

// A bound orbit brings the body back to periastron every period, and the thermal model
// follows each passage (~1e4 solver steps apiece, so the default solver.max_steps of 5e6
// covers ~500): a span holding more passages is a scene error before any step is taken,
// not CV_TOO_MUCH_WORK minutes later (orbit.eccentricity = 0.5 on Fig. 3b's 720-year
// formation span: 1.6e6 passages).
constexpr double kMaxPeriastronPassages = 500;

void check_periastron_passages(const ConfigNode& p, const PassageSettings& s, const std::string& orbit_key) {
  const double e = s.orbit.eccentricity;
  if (!(e < 1.0) || !(s.star.mass > 0.0)) return;  // unbound: one passage
  const double a = s.orbit.periastron_distance / (1.0 - e);
  const double period = 2.0 * constants::pi * std::sqrt(a * a * a / (constants::G * s.star.mass));
  // Periastron times k P with start_time <= k P <= end_time.
  const double passages = std::floor(s.end_time / period) - std::ceil(s.start_time / period) + 1.0;
  if (passages > kMaxPeriastronPassages)
    p.fail("start_time", "the orbit (" + orbit_key + ".eccentricity = " + readable_number(e) +
                             ") is bound with a period of " + readable_number(period / constants::day, 4) +
                             " d, so [start_time, end_time] holds " + readable_number(passages, 3) +
                             " periastron passages; the thermal model follows each one (at most " +
                             readable_number(kMaxPeriastronPassages) +
                             "): shorten the span or give an unbound orbit (eccentricity >= 1)");
}

PassageSettings read_passage(ConfigNode p, const SceneHeader& scene, bool formation) {
  PassageSettings out;
  if (formation) {
    out.star = scene.star;
    out.orbit = scene.orbit;
  } else {
    out.star = read_host_star(p.child("star"));
    out.orbit = read_orbit(p.child("orbit"), out.star);
  }
  out.start_time = p.quantity("start_time", dim::time);
  out.end_time = p.quantity("end_time", dim::time);
  if (!(out.end_time > out.start_time))
    p.fail("end_time", "must be later than start_time (" + readable_number(out.start_time) + " s)");
  check_periastron_passages(p, out, formation ? "orbit" : p.path() + ".orbit");
  out.initial_temperature =
      p.quantity("initial_temperature", dim::temperature, 10.0, Range::positive());
  if (formation) {
    out.source = p.choice<PassageSource>("source", PassageSource::scene);
    const bool fragments = out.source == PassageSource::fragments;
    out.exposure = p.choice<Exposure>("exposure", fragments ? Exposure::fragment : Exposure::start,
                                      fragments ? std::vector<Exposure>{Exposure::fragment, Exposure::start,
                                                                        Exposure::periastron}
                                                : std::vector<Exposure>{Exposure::start, Exposure::periastron});
    if (out.exposure == Exposure::periastron && !(out.start_time <= 0.0 && out.end_time > 0.0))
      p.fail("exposure", "'periastron' needs start_time <= 0 < end_time");
    ConfigNode sel = p.child("fragments");
    if (fragments) {
      out.fragments = read_fragment_selection(sel, FragmentSelection{true, 1e6, 8});
    } else if (sel.defined()) {
      p.fail("fragments", "applies only with 'source: fragments'");
    }
  } else {
    if (p.has("observation_span")) {
      auto span = p.quantity_list("observation_span", dim::time);
      if (span.size() != 2 || !(span[1] > span[0]))
        p.fail("observation_span", "must be two increasing times, e.g. [39.5 d, 114.5 d]");
      if (span[0] < out.start_time || span[1] > out.end_time)
        p.fail("observation_span", "must lie inside [start_time, end_time]");
      out.observation_span = std::make_pair(span[0], span[1]);
    }
  }
  return out;
}

}  // namespace

ThermalSettings read_thermal_settings(ConfigNode t, const SceneHeader& scene) {
  ThermalSettings s;
  s.effects = t.effect_list<ThermalEffect>("effects", {});
  read_material(t.child("material"), s);

  HeatColumnOptions& col = s.column;
  col.illumination.factor = t.quantity("illumination", dim::dimensionless, 1.0, Range::closed(0.0, 1.0));
  if (auto section = effect_section(t, ThermalEffect::rotation, s.effects, "thermal.effects")) {
    ConfigNode& rot = *section;
    if (rot.choice<RotationMode>("mode", RotationMode::average) == RotationMode::average) {
      col.illumination.factor *= 0.25;  // fast rotator: intercepted pi R^2 over area 4 pi R^2
    } else {
      col.illumination.spin_period = rot.quantity("spin_period", dim::time, std::nullopt, Range::positive());
      col.illumination.spin_phase = rot.quantity("phase", dim::angle, 0.0);
    }
  }
  if (auto section = effect_section(t, ThermalEffect::conductivity_T, s.effects, "thermal.effects")) {
    ConfigNode& kT = *section;
    ConductivityLaw law;
    law.chi = kT.quantity("chi", dim::dimensionless, 1.0, Range::nonnegative());
    law.reference_temperature = kT.quantity("reference_temperature", dim::temperature, 100.0, Range::positive());
    col.conductivity_law = law;
  }
  if (auto section = effect_section(t, ThermalEffect::latent_heat, s.effects, "thermal.effects")) {
    ConfigNode& lh = *section;
    SublimationCooling c;
    const Dimension specific_energy{0, 2, -2};
    c.latent_heat = lh.quantity("latent_heat", specific_energy, c.latent_heat, Range::positive());
    c.pressure_prefactor = lh.quantity("pressure_prefactor", dim::pressure, c.pressure_prefactor, Range::positive());
    c.pressure_temperature = lh.quantity("pressure_temperature", dim::temperature, c.pressure_temperature, Range::positive());
    c.molecular_mass = lh.quantity("molecular_mass", dim::mass, c.molecular_mass, Range::positive());
    c.ice_fraction = lh.quantity("ice_fraction", dim::dimensionless, 1.0, Range::closed(0.0, 1.0));
    col.latent_heat = c;
  }

  if (auto section = effect_section(t, ThermalEffect::ice_retreat, s.effects, "thermal.effects")) {
    if (s.effects.has(ThermalEffect::latent_heat))
      t.fail("effects", "'latent_heat' (an ice surface that never recedes) and 'ice_retreat' (which "
                        "sublimates the exposed ice itself) count the same loss twice: keep one");
    col.ice_retreat = read_ice_retreat(*section, s.material);
  }
  if (t.has("fixed_surface_temperature"))
    col.fixed_surface_temperature =
        t.quantity("fixed_surface_temperature", dim::temperature, std::nullopt, Range::positive());

  ConfigNode g = t.child("grid");
  s.grid_spec.depth = g.quantity("depth", dim::length, 20.0, Range::positive());
  s.grid_spec.first_cell = g.quantity("first_cell", dim::length, 1e-5, Range::positive());
  if (g.has("growth")) s.grid_spec.growth = g.quantity("growth", dim::dimensionless, std::nullopt, Range::closed(1.0, 2.0));
  if (g.has("cells")) s.grid_spec.cells = static_cast<std::size_t>(g.integer("cells", std::nullopt, 2, 200000));
  if (!s.grid_spec.growth && !s.grid_spec.cells) s.grid_spec.growth = 1.05;
  try {
    s.grid = make_depth_grid(s.grid_spec);
  } catch (const std::invalid_argument& e) {
    t.fail("grid", e.what());
  }

  ConfigNode sol = t.child("solver");
  s.rtol = sol.quantity("rtol", dim::dimensionless, 1e-6, Range::open(1e-14, 0.1));
  s.atol = sol.quantity("atol", dim::temperature, 1e-6, Range::positive());
  s.max_steps = sol.integer("max_steps", 5'000'000, 100, 1LL << 40);

  ConfigNode sp = t.child("species");
  for (const auto& d : paper_species())
    s.species.push_back({d.name, sp.quantity(d.name, dim::temperature, d.temperature, Range::positive())});

  ConfigNode out = t.child("output");
  s.output.depths = out.quantity_list("depths", dim::length,
                                      std::vector<double>{0.01, 0.1, 0.2, 0.5, 1.0, 3.0},
                                      Range::nonnegative());
  for (double z : s.output.depths)
    if (z > s.grid.depth())
      out.fail("depths", "depth " + readable_number(z) + " m is below the column bottom L = " +
                             readable_number(s.grid.depth()) + " m; deepen thermal.grid.depth");
  s.output.samples = out.integer("samples", 2000, 2, 10'000'000);
  s.output.spacing = out.choice<TimeSpacing>("spacing", TimeSpacing::asinh);
  s.output.time_scale = out.quantity("time_scale", dim::time, constants::day, Range::positive());
  s.output.profile_times = out.quantity_list("profile_times", dim::time, std::vector<double>{});
  std::sort(s.output.profile_times.begin(), s.output.profile_times.end());

  if (t.has("formation")) s.formation = read_passage(t.child("formation"), scene, true);
  if (t.has("passage")) s.passage = read_passage(t.child("passage"), scene, false);
  if (!s.formation && !s.passage)
    t.fail("", "needs a 'formation' section (host-star passage), a 'passage' section "
               "(Solar System passage), or both");
  return s;
}

std::vector<double> sample_times(double start, double end, long long count, TimeSpacing spacing,
                                 double scale) {
  std::vector<double> t(static_cast<std::size_t>(count));
  const double n1 = static_cast<double>(count - 1);
  if (spacing == TimeSpacing::linear) {
    for (long long i = 0; i < count; ++i) t[i] = start + (end - start) * static_cast<double>(i) / n1;
  } else {
    const double a = std::asinh(start / scale), b = std::asinh(end / scale);
    for (long long i = 0; i < count; ++i)
      t[i] = scale * std::sinh(a + (b - a) * static_cast<double>(i) / n1);
  }
  t.front() = start;
  t.back() = end;
  for (std::size_t i = 1; i < t.size(); ++i) t[i] = std::max(t[i], t[i - 1]);
  return t;
}

std::vector<double> sample_times(double start, double end, long long count,
                                 const std::string& spacing, double scale) {
  return sample_times(start, end, count, choice_from_name<TimeSpacing>(spacing), scale);
}

}  // namespace tidalfrag::thermal
