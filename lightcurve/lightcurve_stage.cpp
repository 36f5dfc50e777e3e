#include "lightcurve/lightcurve_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/gsl_handles.hpp"
#include "core/fragment_rule.hpp"
#include "core/log.hpp"
#include "core/number_format.hpp"
#include "dem/schema/dem_artifact.hpp"
#include "lightcurve/comparison.hpp"
#include "lightcurve/geometry.hpp"
#include "lightcurve/lightcurve_summary.hpp"
#include "lightcurve/schema/lightcurve_artifact.hpp"

namespace tidalfrag::lightcurve {
// The scene's `lightcurve.effects` (docs/scene_lightcurve.md).
enum class LightcurveEffect { tumbling, moving_geometry };
}  // namespace tidalfrag::lightcurve

template <>
struct tidalfrag::ChoiceTable<tidalfrag::lightcurve::LightcurveEffect> {
  using E = lightcurve::LightcurveEffect;
  static constexpr std::pair<E, const char*> entries[] = {{E::tumbling, "tumbling"},
                                                          {E::moving_geometry, "moving_geometry"}};
};

namespace tidalfrag::lightcurve {

namespace {

using LightcurveEffects = EffectSet<LightcurveEffect>;
namespace c = tidalfrag::constants;
constexpr double kPi = 3.14159265358979323846;

struct IdealCase {
  std::string name;
  double b_over_a = 1.0, c_over_a = 1.0, rotation_index = 1.0, spin_period = 8 * constants::hour;
};

struct FragmentChoice {
  bool enabled = true;
  FragmentSelection selection{false, 0.0, 100};  // core/fragment_rule.hpp
  long long min_particles = 10;  // on top of the shared rule: smaller fragments' axes are noise
};

struct LightcurveSettings {
  LightcurveEffects effects;
  GeometryKind geometry_kind = GeometryKind::oumuamua_2017;
  HeliocentricOrbit orbit;
  double start_jd = 0.0, duration = 0.0, phase_angle = 0.0;
  std::size_t samples = 385;
  ComparisonSettings comparison;
  FragmentChoice fragments;
  std::vector<IdealCase> ideal;
};

double read_date(ConfigNode& node, const std::string& key, const std::string& fallback) {
  const std::string text = node.string(key, fallback);
  try {
    return julian_date_from_string(text);
  } catch (const std::invalid_argument& e) {
    node.fail(key, e.what());
  }
}

LightcurveSettings read_settings(ConfigNode l) {
  LightcurveSettings s;
  s.effects = l.effect_list<LightcurveEffect>("effects", LightcurveEffects::all());
  s.comparison.tumbling = s.effects.has(LightcurveEffect::tumbling);

  ConfigNode g = l.child("geometry");
  s.geometry_kind = g.choice<GeometryKind>("kind", GeometryKind::oumuamua_2017);
  s.start_jd = read_date(g, "start_date", "2017-10-25");
  s.duration = g.quantity("duration", dim::time, 4.0 * c::day, Range::positive());
  s.samples = static_cast<std::size_t>(g.integer("samples", 385, 16, 100000));
  if (s.geometry_kind == GeometryKind::fixed) {
    s.phase_angle = g.quantity("phase_angle", dim::angle, 24.0 * kPi / 180.0, Range::half_open(0.0, kPi));
  } else if (g.has("phase_angle")) {
    g.fail("phase_angle", "is read only with kind: fixed (the orbit sets the phase angle)");
  }
  ConfigNode o = g.child("orbit");
  auto& orb = s.orbit;
  orb.perihelion_distance_au =
      o.quantity("perihelion_distance", dim::length, 0.2559 * c::AU, Range::positive()) / c::AU;
  orb.eccentricity = o.quantity("eccentricity", dim::dimensionless, 1.2011, Range::nonnegative());
  orb.inclination = o.quantity("inclination", dim::angle, 122.7 * kPi / 180.0, Range::closed(0.0, kPi));
  orb.ascending_node = o.quantity("ascending_node", dim::angle, 24.6 * kPi / 180.0, Range::any());
  orb.argument_of_perihelion =
      o.quantity("argument_of_perihelion", dim::angle, 241.8 * kPi / 180.0, Range::any());
  orb.perihelion_jd = read_date(o, "perihelion_date", "2017-09-09.5");
  orb.gravitational_parameter = c::G * o.quantity("star_mass", dim::mass, c::M_sun, Range::positive());

  auto& cmp = s.comparison;
  ConfigNode sc = l.child("scattering");
  cmp.scattering.law = sc.choice<ScatteringLaw>("law", ScatteringLaw::mixed);
  cmp.scattering.lambert_weight =
      sc.quantity("lambert_weight", dim::dimensionless, 0.1, Range::closed(0.0, 1.0));
  ConfigNode mesh = l.child("mesh");
  cmp.mesh_longitudes = static_cast<int>(mesh.integer("longitudes", 32, 4, 4096));
  cmp.mesh_latitudes = static_cast<int>(mesh.integer("latitudes", 16, 2, 2048));
  cmp.draws = static_cast<std::size_t>(l.integer("draws", 1000, 1, 10000000));

  ConfigNode m = l.child("match");
  cmp.amplitude_threshold = m.quantity("amplitude", dim::dimensionless, 2.5, Range::positive());
  const auto band = m.quantity_list("period_range", dim::time,
                                    std::vector<double>{7.0 * constants::hour, 9.0 * constants::hour}, Range::positive());
  if (band.size() != 2 || !(band[1] > band[0]))
    m.fail("period_range", "needs two periods [low, high] with high > low");
  cmp.period_min = band[0];
  cmp.period_max = band[1];

  ConfigNode p = l.child("periodogram");
  const double pmin = p.quantity("min_period", dim::time, 2.0 * constants::hour, Range::positive());
  const double pmax = p.quantity("max_period", dim::time, 96.0 * constants::hour, Range::positive());
  if (!(pmax > pmin)) p.fail("max_period", "must exceed min_period");
  cmp.grid.count = static_cast<std::size_t>(p.integer("frequencies", 800, 2, 1000000));
  cmp.grid.min_frequency = 2.0 / pmax;  // dominant (double-peaked) period P = 2 / f
  cmp.grid.max_frequency = 2.0 / pmin;
  const double dt = s.duration / static_cast<double>(s.samples - 1);
  if (cmp.grid.max_frequency >= 0.5 / dt)
    p.fail("min_period", "is below the sampling limit 4 dt = " + readable_number(4 * dt / constants::hour) +
                             " h (raise geometry.samples or min_period)");

  ConfigNode f = l.child("fragments");
  s.fragments.enabled = f.boolean("enabled", true);
  s.fragments.selection = read_fragment_selection(f, FragmentSelection{false, 0.0, 100});
  s.fragments.min_particles = f.integer("min_particles", 10, 3, 1LL << 40);

  for (ConfigNode k : l.child_list("ideal")) {
    IdealCase ic;
    ic.name = k.string("name");
    ic.b_over_a = k.quantity("b_over_a", dim::dimensionless, 1.0, Range::closed(0.0, 1.0));
    ic.c_over_a = k.quantity("c_over_a", dim::dimensionless, std::nullopt, Range::closed(0.0, 1.0));
    if (!(ic.c_over_a > 0)) k.fail("c_over_a", "must be > 0; allowed: 0 < c/a <= b/a <= 1");
    if (ic.c_over_a > ic.b_over_a) k.fail("c_over_a", "exceeds b_over_a; allowed: 0 < c/a <= b/a <= 1");
    ic.rotation_index = k.quantity("rotation_index", dim::dimensionless, 1.0, Range::closed(-1.0, 1.0));
    ic.spin_period = k.quantity("spin_period", dim::time, 8.0 * constants::hour, Range::positive());
    s.ideal.push_back(ic);
  }
  if (!s.fragments.enabled && s.ideal.empty())
    l.fail("ideal", "no bodies: give ideal cases or enable fragments");
  return s;
}

std::vector<BodyModel> read_dem_bodies(const std::filesystem::path& path, const FragmentChoice& choice) {
  namespace d = dem_artifact;
  ArtifactReader r(path, d::schema().name);
  for (const DatasetSpec* spec : {&d::principal_moments, &d::principal_axes, &d::angular_momentum, &d::a, &d::b,
                                  &d::c, &d::count, &d::escaping, &d::mass})
    if (!r.has(spec->name))
      throw ArtifactError(path.string() + ": no dataset " + spec->name +
                          " (dem.h5 written before the light-curve columns; rerun the flyby stage)");
  const d::FragmentTable t = d::read_fragment_table(r, d::shape_columns);
  const Matrix moments = r.read_matrix(d::principal_moments.name);
  const Matrix axes = r.read_matrix(d::principal_axes.name);
  const Matrix L = r.read_matrix(d::angular_momentum.name);
  const std::size_t n = t.rows();
  if (moments.rows != n || moments.cols != 3 || axes.rows != n || axes.cols != 9 || L.rows != n ||
      L.cols != 3)
    throw ArtifactError(path.string() + ": fragments/ columns have inconsistent shapes");
  std::vector<BodyModel> bodies;
  std::size_t skipped_still = 0;
  // max_count counts the bodies kept: a fragment skipped below (no spin) makes room.
  FragmentSelection rows_wanted = choice.selection;
  rows_wanted.max_count = std::numeric_limits<std::int64_t>::max();
  for (const std::size_t i : d::select_rows(t, rows_wanted, [&](std::size_t k) {
         return t.count[k] >= choice.min_particles;
       })) {
    if (static_cast<std::int64_t>(bodies.size()) >= choice.selection.max_count) break;
    BodyModel m;
    m.name = "fragment_" + std::to_string(i);
    m.source = "dem";
    m.fragment_index = static_cast<long long>(i);
    m.a = t.a[i];
    m.b = t.b[i];
    m.c = t.c[i];
    m.moments = Eigen::Vector3d(moments(i, 0), moments(i, 1), moments(i, 2));
    Eigen::Matrix3d R;
    for (int rr = 0; rr < 3; ++rr)
      for (int k = 0; k < 3; ++k) R(rr, k) = axes(i, 3 * rr + k);
    if (R.determinant() < 0) R.col(2) = -R.col(2);
    const Eigen::Vector3d Lw(L(i, 0), L(i, 1), L(i, 2));
    const Eigen::Vector3d Lb = R.transpose() * Lw;
    if (!(Lb.norm() > 0) || !(m.moments[0] > 0)) {
      ++skipped_still;
      continue;
    }
    m.omega = Lb.cwiseQuotient(m.moments);
    bodies.push_back(m);
  }
  if (skipped_still)
    log::warn("lightcurve: skipped " + std::to_string(skipped_still) +
              " fragment(s) without spin or with a degenerate inertia tensor");
  return bodies;
}

// The stage in one constant (core/stage.hpp): what the pipeline plans, caches, verifies
// and summarises it by.
const StageDescriptor& lightcurve_descriptor() {
  static const StageDescriptor descriptor = [] {
    StageDescriptor s;
    s.name = "lightcurve";
    s.description = "light curves of fragments and ideal ellipsoids vs 'Oumuamua: amplitude, dominant period, match fraction";
    s.artifact = "lightcurve";
    s.optional_inputs = {"dem"};
    s.sections = {"lightcurve"};
    s.header_sections = {"seed"};
    s.effects = LightcurveEffects::all().names();
    s.output = {&lightcurve_artifact::schema(), &lightcurve_summary, &lightcurve_headlines};
    s.plot = {"plot_lightcurve.py"};  // scripts/plot_lightcurve.py ARTIFACT PLOTS_DIR
    return s;
  }();
  return descriptor;
}

class LightcurveStage final : public Stage {
 public:
  const StageDescriptor& descriptor() const override { return lightcurve_descriptor(); }

  void configure(ConfigNode& root, const SceneHeader& scene) override {
    settings_ = read_settings(root.child("lightcurve"));
    settings_.comparison.seed = static_cast<std::uint64_t>(scene.seed);
  }
  void run(const StageContext& context, ArtifactWriter& out) override;

 private:
  LightcurveSettings settings_;
};

// One body's row of lightcurve.h5: the body and what its draws gave.
struct BodyLightcurve {
  BodyModel body;
  BodyResult result;
  std::string mode;  // the rotation mode's name
};

BodyLightcurve compare(const BodyModel& body, const ObservingGeometry& g, const ComparisonSettings& settings,
                       std::size_t body_number) {
  try {
    BodyResult r = compare_body(body, g, settings, body_number);
    const std::string mode = to_string(r.mode);
    return {body, std::move(r), mode};
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("lightcurve: body " + body.name + ": " + e.what());
  }
}

void log_comparison(const BodyLightcurve& row, double amplitude_threshold) {
  const BodyModel& body = row.body;
  const BodyResult& r = row.result;
  std::ostringstream msg;
  msg.precision(3);
  msg << "lightcurve: " << body.name << " (c/a " << body.c / body.a << ", " << row.mode
      << "): P(amp >= " << amplitude_threshold << " mag) = " << r.fraction_amplitude
      << ", P(match) = " << r.fraction_match << ", median amplitude " << r.amplitude_p50 << " mag";
  log::info(msg.str());
}

// bodies/, draws/ and curves/, one row per body.
const std::vector<Column<BodyLightcurve>>& body_columns() {
  namespace l = lightcurve_artifact;
  using B = BodyLightcurve;
  static const std::vector<Column<B>> columns = {
      {l::name, [](const B& b) { return b.body.name; }},
      {l::source, [](const B& b) { return b.body.source; }},
      {l::fragment_index, [](const B& b) { return b.body.fragment_index; }},
      {l::a, [](const B& b) { return b.body.a; }},
      {l::b, [](const B& b) { return b.body.b; }},
      {l::c, [](const B& b) { return b.body.c; }},
      {l::rotation_mode, &B::mode},
      {l::rotation_index, [](const B& b) { return b.result.rotation_index; }},
      {l::rotation_period, [](const B& b) { return b.result.rotation_period; }},
      {l::precession_period, [](const B& b) { return b.result.precession_period; }},
      {l::fraction_amplitude, [](const B& b) { return b.result.fraction_amplitude; }},
      {l::fraction_period, [](const B& b) { return b.result.fraction_period; }},
      {l::fraction_match, [](const B& b) { return b.result.fraction_match; }},
      {l::amplitude_p16, [](const B& b) { return b.result.amplitude_p16; }},
      {l::amplitude_p50, [](const B& b) { return b.result.amplitude_p50; }},
      {l::amplitude_p84, [](const B& b) { return b.result.amplitude_p84; }},
      {l::amplitude_max, [](const B& b) { return b.result.amplitude_max; }},
      {l::draw_amplitude, [](const B& b) { return b.result.amplitude; }},
      {l::draw_dominant_period, [](const B& b) { return b.result.dominant_period; }},
      {l::curve_example, [](const B& b) { return b.result.example_curve; }},
      {l::curve_deepest, [](const B& b) { return b.result.deepest_curve; }},
  };
  return columns;
}

// The root attributes and scalars: effects, geometry, scattering law and the comparison's band.
void write_comparison_settings(ArtifactWriter& out, const LightcurveSettings& s) {
  namespace l = lightcurve_artifact;
  write_attribute(out, l::attr::effects, s.effects.joined());  // in table order
  write_attribute(out, l::attr::geometry_kind, choice_name(s.geometry_kind));
  write_attribute(out, l::attr::scattering_law, choice_name(s.comparison.scattering.law));
  write_scalar(out, l::lambert_weight, s.comparison.scattering.lambert_weight);
  write_scalar(out, l::amplitude_threshold, s.comparison.amplitude_threshold);
  write_scalar(out, l::period_min, s.comparison.period_min);
  write_scalar(out, l::period_max, s.comparison.period_max);
}

std::vector<double> components(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// geometry/, one row per sample.
void write_geometry(ArtifactWriter& out, const ObservingGeometry& g) {
  namespace l = lightcurve_artifact;
  write(out, l::geometry_time, g.time);
  write(out, l::geometry_julian_date, g.julian_date);
  write(out, l::geometry_heliocentric_distance, g.heliocentric_distance);
  write(out, l::geometry_geocentric_distance, g.geocentric_distance);
  write(out, l::geometry_phase_angle, g.phase_angle);
  write_rows(out, g.sun, {{l::geometry_sun_direction, components}});
  write_rows(out, g.observer, {{l::geometry_observer_direction, components}});
}

void LightcurveStage::run(const StageContext& context, ArtifactWriter& out) {
  LightcurveSettings s = settings_;
  s.comparison.threads = std::max(1, context.threads);
  GslErrorsAsStatus gsl_guard;  // the elliptic functions return NaN on error instead of aborting
  const bool moving = s.effects.has(LightcurveEffect::moving_geometry);

  std::vector<BodyModel> bodies;
  if (s.fragments.enabled) {
    const auto it = context.inputs.find("dem");
    if (it == context.inputs.end())
      context.scene_error("lightcurve.fragments.enabled",
                          "is true but no dem artifact is available; run the flyby stage in this scene, "
                          "give inputs.dem, or set lightcurve.fragments.enabled: false");
    bodies = read_dem_bodies(it->second, s.fragments);
    if (bodies.empty()) log::warn("lightcurve: no dem fragment passed the selection");
  }
  for (const auto& ic : s.ideal)
    bodies.push_back(ideal_body(ic.name, ic.b_over_a, ic.c_over_a, ic.rotation_index, ic.spin_period));
  if (bodies.empty()) throw std::runtime_error("lightcurve: no bodies to run");

  const ObservingGeometry g =
      s.geometry_kind == GeometryKind::fixed
          ? fixed_geometry(s.phase_angle, s.duration, s.samples)
          : orbit_geometry(s.orbit, s.start_jd, s.duration, s.samples, moving);

  std::vector<BodyLightcurve> rows;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    rows.push_back(compare(bodies[i], g, s.comparison, i));
    log_comparison(rows.back(), s.comparison.amplitude_threshold);
  }
  write_comparison_settings(out, s);
  write_geometry(out, g);
  write_rows(out, rows, body_columns());
}

}  // namespace

std::unique_ptr<Stage> make_lightcurve_stage() { return std::make_unique<LightcurveStage>(); }

}  // namespace tidalfrag::lightcurve
