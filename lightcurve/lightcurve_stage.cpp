#include "lightcurve/lightcurve_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/fragment_rule.hpp"
#include "core/log.hpp"
#include "core/number_format.hpp"
#include "dem/schema/dem_artifact.hpp"
#include "lightcurve/comparison.hpp"
#include "lightcurve/geometry.hpp"
#include "lightcurve/lightcurve_summary.hpp"
#include "lightcurve/schema/lightcurve_artifact.hpp"

namespace tidalfrag::lightcurve {

namespace {

namespace c = tidalfrag::constants;
constexpr double kPi = 3.14159265358979323846;

struct IdealCase {
  std::string name;
  double b_over_a = 1.0, c_over_a = 1.0, rotation_index = 1.0, spin_period = 8 * 3600.0;
};

struct FragmentChoice {
  bool enabled = true;
  FragmentSelection selection{false, 0.0, 100};  // core/fragment_rule.hpp
  long long min_particles = 10;  // on top of the shared rule: smaller fragments' axes are noise
};

struct LightcurveSettings {
  std::vector<std::string> effects;
  std::string geometry_kind = "oumuamua_2017";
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
  s.effects = l.string_list("effects", lightcurve_effect_names(), lightcurve_effect_names());
  auto has = [&](const char* e) { return std::find(s.effects.begin(), s.effects.end(), e) != s.effects.end(); };
  s.comparison.tumbling = has("tumbling");

  ConfigNode g = l.child("geometry");
  s.geometry_kind = g.string("kind", "oumuamua_2017", {"oumuamua_2017", "fixed"});
  s.start_jd = read_date(g, "start_date", "2017-10-25");
  s.duration = g.quantity("duration", dim::time, 4.0 * c::day, Range::positive());
  s.samples = static_cast<std::size_t>(g.integer("samples", 385, 16, 100000));
  if (s.geometry_kind == "fixed") {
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
  cmp.scattering.law = sc.string("law", "mixed", {"mixed", "geometric"}) == "geometric"
                           ? ScatteringLaw::geometric
                           : ScatteringLaw::mixed;
  cmp.scattering.lambert_weight =
      sc.quantity("lambert_weight", dim::dimensionless, 0.1, Range::closed(0.0, 1.0));
  ConfigNode mesh = l.child("mesh");
  cmp.mesh_longitudes = static_cast<int>(mesh.integer("longitudes", 32, 4, 4096));
  cmp.mesh_latitudes = static_cast<int>(mesh.integer("latitudes", 16, 2, 2048));
  cmp.draws = static_cast<std::size_t>(l.integer("draws", 1000, 1, 10000000));

  ConfigNode m = l.child("match");
  cmp.amplitude_threshold = m.quantity("amplitude", dim::dimensionless, 2.5, Range::positive());
  const auto band = m.quantity_list("period_range", dim::time,
                                    std::vector<double>{7.0 * 3600.0, 9.0 * 3600.0}, Range::positive());
  if (band.size() != 2 || !(band[1] > band[0]))
    m.fail("period_range", "needs two periods [low, high] with high > low");
  cmp.period_min = band[0];
  cmp.period_max = band[1];

  ConfigNode p = l.child("periodogram");
  const double pmin = p.quantity("min_period", dim::time, 2.0 * 3600.0, Range::positive());
  const double pmax = p.quantity("max_period", dim::time, 96.0 * 3600.0, Range::positive());
  if (!(pmax > pmin)) p.fail("max_period", "must exceed min_period");
  cmp.grid.count = static_cast<std::size_t>(p.integer("frequencies", 800, 2, 1000000));
  cmp.grid.min_frequency = 2.0 / pmax;  // dominant (double-peaked) period P = 2 / f
  cmp.grid.max_frequency = 2.0 / pmin;
  const double dt = s.duration / static_cast<double>(s.samples - 1);
  if (cmp.grid.max_frequency >= 0.5 / dt)
    p.fail("min_period", "is below the sampling limit 4 dt = " + readable_number(4 * dt / 3600.0) +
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
    ic.spin_period = k.quantity("spin_period", dim::time, 8.0 * 3600.0, Range::positive());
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
    s.effects = lightcurve_effect_names();
    s.output = {&lightcurve_artifact::schema(), &lightcurve_summary};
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

void LightcurveStage::run(const StageContext& context, ArtifactWriter& out) {
  LightcurveSettings s = settings_;
  s.comparison.threads = std::max(1, context.threads);
  const bool moving = std::find(s.effects.begin(), s.effects.end(), "moving_geometry") != s.effects.end();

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
      s.geometry_kind == "fixed"
          ? fixed_geometry(s.phase_angle, s.duration, s.samples)
          : orbit_geometry(s.orbit, s.start_jd, s.duration, s.samples, moving);

  const std::size_t nb = bodies.size(), nd = s.comparison.draws, nt = g.size();
  Matrix amp{std::vector<double>(nb * nd), nb, nd}, per{std::vector<double>(nb * nd), nb, nd};
  Matrix example{std::vector<double>(nb * nt), nb, nt}, deepest{std::vector<double>(nb * nt), nb, nt};
  std::vector<std::string> names, sources, modes;
  std::vector<std::int64_t> index;
  std::vector<double> a, b, cc, lambda, p_psi, p_phi, f_amp, f_per, f_match, p16, p50, p84, pmax;
  for (std::size_t i = 0; i < nb; ++i) {
    const auto& body = bodies[i];
    BodyResult r;
    try {
      r = compare_body(body, g, s.comparison, i);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("lightcurve: body " + body.name + ": " + e.what());
    }
    names.push_back(body.name);
    sources.push_back(body.source);
    modes.push_back(to_string(r.mode));
    index.push_back(body.fragment_index);
    a.push_back(body.a);
    b.push_back(body.b);
    cc.push_back(body.c);
    lambda.push_back(r.rotation_index);
    p_psi.push_back(r.rotation_period);
    p_phi.push_back(r.precession_period);
    f_amp.push_back(r.fraction_amplitude);
    f_per.push_back(r.fraction_period);
    f_match.push_back(r.fraction_match);
    p16.push_back(r.amplitude_p16);
    p50.push_back(r.amplitude_p50);
    p84.push_back(r.amplitude_p84);
    pmax.push_back(r.amplitude_max);
    std::copy(r.amplitude.begin(), r.amplitude.end(), amp.data.begin() + i * nd);
    std::copy(r.dominant_period.begin(), r.dominant_period.end(), per.data.begin() + i * nd);
    std::copy(r.example_curve.begin(), r.example_curve.end(), example.data.begin() + i * nt);
    std::copy(r.deepest_curve.begin(), r.deepest_curve.end(), deepest.data.begin() + i * nt);
    std::ostringstream msg;
    msg.precision(3);
    msg << "lightcurve: " << body.name << " (c/a " << body.c / body.a << ", " << modes.back()
        << "): P(amp >= " << s.comparison.amplitude_threshold << " mag) = " << r.fraction_amplitude
        << ", P(match) = " << r.fraction_match << ", median amplitude " << r.amplitude_p50 << " mag";
    log::info(msg.str());
  }

  std::string effects;
  for (const auto& e : s.effects) effects += (effects.empty() ? "" : ",") + e;
  out.set_attribute("/", "effects", effects);
  out.set_attribute("/", "geometry_kind", s.geometry_kind);
  out.set_attribute("/", "scattering_law",
                    std::string(s.comparison.scattering.law == ScatteringLaw::geometric ? "geometric" : "mixed"));
  out.write_scalar("lambert_weight", s.comparison.scattering.lambert_weight, "1",
                   "w in S = (1 - w) mu0 mu / (mu0 + mu) + w mu0 mu");
  out.write_scalar("amplitude_threshold", s.comparison.amplitude_threshold, "mag",
                   "peak-to-peak amplitude a draw must reach");
  out.write_scalar("period_min", s.comparison.period_min, "s", "dominant-period band, low end");
  out.write_scalar("period_max", s.comparison.period_max, "s", "dominant-period band, high end");
  out.write("geometry/time", g.time, "s", "since the span start");
  out.write("geometry/julian_date", g.julian_date, "d", "Julian date (0 for a fixed geometry)");
  out.write("geometry/heliocentric_distance", g.heliocentric_distance, "m", "body-Sun distance");
  out.write("geometry/geocentric_distance", g.geocentric_distance, "m", "body-Earth distance");
  out.write("geometry/phase_angle", g.phase_angle, "rad", "Sun-body-observer angle");
  std::vector<double> sx, sy, sz, ox, oy, oz;
  for (std::size_t i = 0; i < nt; ++i) {
    sx.push_back(g.sun[i].x());
    sy.push_back(g.sun[i].y());
    sz.push_back(g.sun[i].z());
    ox.push_back(g.observer[i].x());
    oy.push_back(g.observer[i].y());
    oz.push_back(g.observer[i].z());
  }
  out.write_matrix("geometry/sun_direction", stack_columns(sx, sy, sz), "1",
                   "unit vector body -> Sun, ecliptic J2000 (n_time x 3)");
  out.write_matrix("geometry/observer_direction", stack_columns(ox, oy, oz), "1",
                   "unit vector body -> Earth, ecliptic J2000 (n_time x 3)");
  write(out, lightcurve_artifact::name, names);
  out.write_strings("bodies/source", sources, "dem or ideal");
  out.write("bodies/fragment_index", index, "1", "row in dem.h5 fragments/, -1 for ideal bodies");
  out.write("bodies/a", a, "m", "semi-axes along the principal axes (ideal bodies: a = 1)");
  out.write("bodies/b", b, "m", "intermediate semi-axis");
  out.write("bodies/c", cc, "m", "shortest semi-axis");
  out.write_strings("bodies/rotation_mode", modes, "principal, short_axis, long_axis or isotropic");
  out.write("bodies/rotation_index", lambda, "1", "Scheeres lambda of the rotation used");
  out.write("bodies/rotation_period", p_psi, "s", "P_psi = 4 K(k) / lambda_rate");
  out.write("bodies/precession_period", p_phi, "s", "P_phi = 2 pi / <dphi/dt>");
  write(out, lightcurve_artifact::fraction_amplitude, f_amp);
  out.write("bodies/fraction_period", f_per, "1", "draws with dominant period in the band");
  write(out, lightcurve_artifact::fraction_match, f_match);
  out.write("bodies/amplitude_p16", p16, "mag", "16th percentile of the amplitude over the draws");
  write(out, lightcurve_artifact::amplitude_p50, p50);
  out.write("bodies/amplitude_p84", p84, "mag", "84th percentile of the amplitude over the draws");
  out.write("bodies/amplitude_max", pmax, "mag", "largest amplitude over the draws");
  out.write_matrix("draws/amplitude", amp, "mag", "peak-to-peak amplitude, n_bodies x n_draws");
  out.write_matrix("draws/dominant_period", per, "s",
                   "2 / f of the highest periodogram peak, n_bodies x n_draws");
  out.write_matrix("curves/example", example, "mag", "reduced magnitude of draw 0, n_bodies x n_time");
  out.write_matrix("curves/deepest", deepest, "mag",
                   "reduced magnitude of the draw of largest amplitude, n_bodies x n_time");
}

}  // namespace

const std::vector<std::string>& lightcurve_effect_names() {
  static const std::vector<std::string> names = {"tumbling", "moving_geometry"};
  return names;
}

std::unique_ptr<Stage> make_lightcurve_stage() { return std::make_unique<LightcurveStage>(); }

}  // namespace tidalfrag::lightcurve
