// Unit tests of the thermal pieces: grid, surface balance, Jacobian, fronts, the
// CVODE wrapper's failure handling, and scene validation.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/config.hpp"
#include "core/constants.hpp"
#include "thermal/cvode_integrator.hpp"
#include "thermal/depth_grid.hpp"
#include "thermal/front_tracking.hpp"
#include "thermal/heat_column.hpp"
#include "thermal/thermal_settings.hpp"

using namespace tidalfrag;
using namespace tidalfrag::thermal;

TEST(DepthGrid, GeometricGridReachesDepthAndStretches) {
  DepthGridSpec s;
  s.depth = 20.0;
  s.first_cell = 1e-5;
  s.growth = 1.05;
  const DepthGrid g = make_depth_grid(s);
  EXPECT_NEAR(g.depth(), 20.0, 1e-12);
  EXPECT_DOUBLE_EQ(g.width[0], 1e-5);
  EXPECT_NEAR(g.width[10] / g.width[9], 1.05, 1e-12);
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_GT(g.width[i], 0.0);
    EXPECT_NEAR(g.centre[i], 0.5 * (g.face[i] + g.face[i + 1]), 1e-14 * g.face[i + 1]);
  }
}

TEST(DepthGrid, CellCountSolvesGrowth) {
  DepthGridSpec s;
  s.depth = 10.0;
  s.first_cell = 1e-4;
  s.cells = 150;
  const DepthGrid g = make_depth_grid(s);
  EXPECT_EQ(g.size(), 150u);
  EXPECT_NEAR(g.depth(), 10.0, 1e-9);
  EXPECT_GT(g.width[1] / g.width[0], 1.0);
}

TEST(DepthGrid, GridThatDoesNotReachDepthIsAnError) {
  DepthGridSpec s;
  s.depth = 20.0;
  s.first_cell = 1e-5;
  s.growth = 1.01;
  s.cells = 100;
  try {
    make_depth_grid(s);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("short of the depth"), std::string::npos) << e.what();
  }
}

TEST(SurfaceBalance, SolvesQuarticAndDerivativesMatchFiniteDifferences) {
  ConstantFlux flux(2.2e7);
  DepthGridSpec s;
  HeatColumn col(make_depth_grid(s), ThermalMaterial{}, flux);
  for (double T0 : {10.0, 300.0, 3000.0}) {
    const SurfaceBalance b = col.surface(0.0, T0);
    // The balance closes: absorbed = emitted + conducted.
    EXPECT_NEAR(b.absorbed - b.emitted - b.into_body, 0.0, 1e-9 * b.absorbed);
    const double h = 1e-6 * T0;
    const double fd = (col.surface(0.0, T0 + h).into_body - col.surface(0.0, T0 - h).into_body) / (2 * h);
    EXPECT_NEAR(b.dinto_dT0, fd, 1e-5 * std::abs(fd));
  }
}

namespace {
struct DenseSink : JacobianSink {
  explicit DenseSink(std::size_t n) : n(n), J(n * n, 0.0) {}
  void set(std::size_t r, std::size_t c, double v) override { J[r * n + c] = v; }
  std::size_t n;
  std::vector<double> J;
};

void expect_jacobian_matches(const HeatColumn& col, std::vector<double> y) {
  const std::size_t n = col.state_size();
  DenseSink sink(n);
  col.jacobian(0.0, y.data(), sink);
  std::vector<double> fp(n), fm(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(y[j]));
    auto yp = y, ym = y;
    yp[j] += h;
    ym[j] -= h;
    col.rhs(0.0, yp.data(), fp.data());
    col.rhs(0.0, ym.data(), fm.data());
    for (std::size_t i = 0; i < n; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h);
      const double an = sink.J[i * n + j];
      EXPECT_NEAR(an, fd, 1e-5 * std::abs(fd) + 1e-12) << "J(" << i << "," << j << ")";
    }
  }
}
}  // namespace

TEST(HeatColumn, AnalyticJacobianMatchesFiniteDifferences) {
  ConstantFlux flux(5e4);
  DepthGridSpec s;
  s.depth = 0.01;
  s.first_cell = 1e-4;
  s.growth = 1.3;
  HeatColumn col(make_depth_grid(s), ThermalMaterial{}, flux);
  std::vector<double> y(col.state_size());
  for (std::size_t i = 1; i < y.size(); ++i) y[i] = 800.0 - 30.0 * std::sqrt(double(i));
  expect_jacobian_matches(col, y);
}

TEST(HeatColumn, JacobianWithEffectsMatchesFiniteDifferences) {
  ConstantFlux flux(5e4);
  DepthGridSpec s;
  s.depth = 0.01;
  s.first_cell = 1e-4;
  s.growth = 1.3;
  HeatColumnOptions o;
  ConductivityLaw k;
  k.chi = 2.0;
  o.conductivity_law = k;
  o.latent_heat = SublimationCooling{};
  HeatColumn col(make_depth_grid(s), ThermalMaterial{}, flux, o);
  std::vector<double> y(col.state_size());
  for (std::size_t i = 1; i < y.size(); ++i) y[i] = 220.0 - 8.0 * std::sqrt(double(i));
  expect_jacobian_matches(col, y);
}

TEST(Fronts, FrontDepthInterpolatesBetweenNodes) {
  const DepthGrid g = make_uniform_grid(1.0, 10);  // centres 0.05, 0.15, ...
  std::vector<double> T(10);
  for (int i = 0; i < 10; ++i) T[i] = 200.0 - 100.0 * g.centre[i];  // linear
  EXPECT_NEAR(front_depth(g, 200.0, T.data(), 144.0), 0.56, 1e-12);
  EXPECT_EQ(front_depth(g, 100.0, T.data(), 300.0), 0.0);
  EXPECT_NEAR(front_depth(g, 200.0, T.data(), 50.0), 1.0, 1e-12);
  const DepthProbe p = make_probe(g, 0.2);
  EXPECT_NEAR(p.temperature(200.0, T.data()), 180.0, 1e-12);
  const DepthProbe s = make_probe(g, 0.0);
  EXPECT_NEAR(s.temperature(200.0, T.data()), 200.0, 1e-12);
}

namespace {
class ThrowingSystem : public OdeSystem {
 public:
  std::size_t size() const override { return 2; }
  std::size_t lower_bandwidth() const override { return 1; }
  std::size_t upper_bandwidth() const override { return 1; }
  void rhs(double t, const double* y, double* ydot) override {
    if (t > 1.0) throw std::domain_error("model refuses t > 1");
    ydot[0] = -y[0];
    ydot[1] = y[0];
  }
  void jacobian(double, const double*, JacobianSink& J) override {
    J.set(0, 0, -1.0);
    J.set(1, 0, 1.0);
  }
};
class BlowUpSystem : public ThrowingSystem {
 public:
  void rhs(double, const double* y, double* ydot) override {
    ydot[0] = y[0] * y[0];  // blows up at t = 1
    ydot[1] = 0.0;
  }
  void jacobian(double, const double* y, JacobianSink& J) override { J.set(0, 0, 2 * y[0]); }
};
}  // namespace

TEST(CvodeIntegrator, ExceptionInCallbackReachesCaller) {
  ThrowingSystem sys;
  SolverSettings s;
  s.atol = {1e-8, 1e-8};
  CvodeIntegrator integ(sys, 0.0, {1.0, 0.0}, s);
  EXPECT_THROW(
      {
        while (integ.time() < 2.0) integ.advance(2.0);
      },
      std::domain_error);
}

TEST(CvodeIntegrator, FailureMessageNamesTimeFlagAndComponents) {
  BlowUpSystem sys;
  SolverSettings s;
  s.atol = {1e-8, 1e-8};
  s.max_steps = 5000;
  CvodeIntegrator integ(sys, 0.0, {1.0, 0.0}, s);
  try {
    while (integ.time() < 2.0) integ.advance(2.0);
    FAIL() << "expected a solver failure";
  } catch (const SolverError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("t = "), std::string::npos) << m;
    EXPECT_NE(m.find("CV_"), std::string::npos) << m;
    EXPECT_NE(m.find("component 0"), std::string::npos) << m;
    EXPECT_NEAR(e.time(), 1.0, 0.05);
  }
}

namespace {
class NaNSystem : public ThrowingSystem {
 public:
  void rhs(double t, const double* y, double* ydot) override {
    ydot[0] = t > 0.5 ? std::nan("") : -y[0];
    ydot[1] = 0.0;
  }
};
}  // namespace

TEST(CvodeIntegrator, NonFiniteRightHandSideIsAnErrorNotANaN) {
  NaNSystem sys;
  SolverSettings s;
  s.atol = {1e-8, 1e-8};
  s.max_steps = 5000;  // CVODE creeps towards t = 0.5 with ever smaller steps
  CvodeIntegrator integ(sys, 0.0, {1.0, 0.0}, s);
  try {
    while (integ.time() < 2.0) integ.advance(2.0);
    FAIL() << "expected a solver failure";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("CV_"), std::string::npos) << e.what();
    EXPECT_NEAR(e.time(), 0.5, 0.01);
  }
}

namespace {
const char* kGoodScene = R"(
name: unit
stages: [thermal]
star: {mass: 0.5 M_sun}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 1.0}
thermal:
  material: {conductivity: %K%, emissivity: %E%}
  grid: %G%
  formation: {start_time: -10 d, end_time: 10 d}
)";

std::string scene(const std::string& k, const std::string& e, const std::string& g) {
  std::string s = kGoodScene;
  s.replace(s.find("%K%"), 3, k);
  s.replace(s.find("%E%"), 3, e);
  s.replace(s.find("%G%"), 3, g);
  return s;
}

std::string config_error(const std::string& text) {
  ConfigNode root = ConfigNode::load_string(text, "scene.yaml");
  auto header = read_scene_header(root, {"thermal"});
  try {
    read_thermal_settings(root.child("thermal"), header);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ThermalSettings, GoodSceneReads) {
  EXPECT_EQ(config_error(scene("0.001 W/m/K", "0.95", "{depth: 20 m}")), "");
}

TEST(ThermalSettings, NegativeConductivityIsAClearError) {
  const std::string m = config_error(scene("-0.001 W/m/K", "0.95", "{depth: 20 m}"));
  EXPECT_NE(m.find("conductivity"), std::string::npos) << m;
}

TEST(ThermalSettings, EmissivityAboveOneIsAClearError) {
  const std::string m = config_error(scene("0.001 W/m/K", "1.2", "{depth: 20 m}"));
  EXPECT_NE(m.find("emissivity"), std::string::npos) << m;
}

TEST(ThermalSettings, GridShortOfDepthIsAClearError) {
  const std::string m =
      config_error(scene("0.001 W/m/K", "0.95", "{depth: 20 m, first_cell: 1e-5 m, growth: 1.01, cells: 50}"));
  EXPECT_NE(m.find("grid"), std::string::npos) << m;
  EXPECT_NE(m.find("short of the depth"), std::string::npos) << m;
}

TEST(ThermalSettings, UnknownEffectIsAnError) {
  std::string s = scene("0.001 W/m/K", "0.95", "{depth: 20 m}");
  s.replace(s.find("thermal:\n"), 9, "thermal:\n  effects: [latent_heet]\n");
  EXPECT_NE(config_error(s), "");
}

// Issue 32 item 10: a bound orbit with many periastron passages in the span is a scene
// error naming the span and the orbit, not CV_TOO_MUCH_WORK after minutes; an orbit
// that returns a few times in the span still reads.
TEST(ThermalSettings, ABoundOrbitWithTooManyPassagesIsASceneError) {
  std::string s = scene("0.001 W/m/K", "0.95", "{depth: 20 m}");
  s.replace(s.find("eccentricity: 1.0"), 17, "eccentricity: 0.5");  // period 0.165 d: 121 passages in 20 d
  std::string bound_many = s;
  bound_many.replace(bound_many.find("start_time: -10 d, end_time: 10 d"), 33, "start_time: -100 d, end_time: 10 d");
  const std::string m = config_error(bound_many);
  EXPECT_NE(m.find("key 'thermal.formation.start_time'"), std::string::npos) << m;
  EXPECT_NE(m.find("orbit.eccentricity = 0.5"), std::string::npos) << m;
  EXPECT_NE(m.find("665 periastron passages"), std::string::npos) << m;  // 110 d / 0.1653 d
  EXPECT_EQ(config_error(s), "") << "121 passages are within the limit";
}

namespace {
// The good scene with `formation` as its formation section.
std::string with_formation(const std::string& formation) {
  std::string s = scene("0.001 W/m/K", "0.95", "{depth: 20 m}");
  const std::string old = "formation: {start_time: -10 d, end_time: 10 d}";
  s.replace(s.find(old), old.size(), formation);
  return s;
}
}  // namespace

TEST(ThermalSettings, ExposureNamesOnlyTheValuesItsSourceAllows) {
  // source: scene has no per-fragment exposure times: 'fragment' is refused there, and the
  // error lists the two values that apply, at the key's line.
  const std::string m = config_error(with_formation("formation: {start_time: -10 d, end_time: 10 d, exposure: fragment}"));
  EXPECT_NE(m.find("scene.yaml:9:"), std::string::npos) << m;
  EXPECT_NE(m.find("thermal.formation.exposure"), std::string::npos) << m;
  EXPECT_NE(m.find("\"fragment\" is not allowed; allowed: start, periastron"), std::string::npos) << m;
  // With source: fragments all three apply, the fragment's own first; a typo gets a hint.
  const std::string f = config_error(
      with_formation("formation: {start_time: -10 d, end_time: 10 d, source: fragments, exposure: periastro}"));
  EXPECT_NE(f.find("allowed: fragment, start, periastron (did you mean 'periastron'?)"), std::string::npos) << f;
}

TEST(ThermalSettings, ChoicesReadAsTheirEnums) {
  ConfigNode root = ConfigNode::load_string(
      with_formation("formation: {start_time: -10 d, end_time: 10 d, exposure: periastron}\n"
                     "  output: {spacing: linear}"),
      "scene.yaml");
  const auto header = read_scene_header(root, {"thermal"});
  const ThermalSettings s = read_thermal_settings(root.child("thermal"), header);
  ASSERT_TRUE(s.formation);
  EXPECT_EQ(s.formation->source, PassageSource::scene);
  EXPECT_EQ(s.formation->exposure, Exposure::periastron);
  EXPECT_EQ(s.output.spacing, TimeSpacing::linear);
  EXPECT_EQ(choice_name(s.output.spacing), "linear");
}

TEST(SampleTimes, TheSpacingByNameIsTheSpacingByEnum) {
  EXPECT_EQ(sample_times(-1e5, 2e5, 50, "linear", 864.0), sample_times(-1e5, 2e5, 50, TimeSpacing::linear, 864.0));
  EXPECT_EQ(sample_times(-1e5, 2e5, 50, "asinh", 864.0), sample_times(-1e5, 2e5, 50, TimeSpacing::asinh, 864.0));
  EXPECT_THROW(sample_times(-1e5, 2e5, 50, "log", 864.0), std::invalid_argument);
}

TEST(SampleTimes, AsinhSpacingIsDenseNearPeriastron) {
  const auto t = sample_times(-153000 * 86400.0, 110000 * 86400.0, 2000, "asinh", 864.0);
  ASSERT_EQ(t.size(), 2000u);
  EXPECT_EQ(t.front(), -153000 * 86400.0);
  EXPECT_EQ(t.back(), 110000 * 86400.0);
  double min_gap_near_zero = 1e300;
  for (std::size_t i = 1; i < t.size(); ++i) {
    EXPECT_GE(t[i], t[i - 1]);
    if (std::abs(t[i]) < 3600.0) min_gap_near_zero = std::min(min_gap_near_zero, t[i] - t[i - 1]);
  }
  EXPECT_LT(min_gap_near_zero, 600.0);  // periastron hours resolved
}
