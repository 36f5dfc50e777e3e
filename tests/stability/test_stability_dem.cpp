// Numerical stability suite, DEM: contact stiffness 100x the derived
// default, a time step far too large for it, and the super-Earth (R_p = 2e7 m) through
// the flyby stage. Each case finishes without NaN with its energy or momentum balance
// inside a stated tolerance, or stops with a message that says what to change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <string>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/constants.hpp"
#include "core/scene.hpp"
#include "core/stage.hpp"
#include "dem/aggregate/aggregate_stage.hpp"
#include "dem/aggregate/aggregate_io.hpp"
#include "dem/flyby/flyby_stage.hpp"
#include "dem/flyby/relax.hpp"
#include "dem/flyby/tidal_field.hpp"
#include "dem/engine/simulation.hpp"
#include "tests/support/stage_names.hpp"

using namespace tidalfrag;
using namespace tidalfrag::dem;

namespace {

namespace fs = std::filesystem;

constexpr double kRadius = 1.0, kRho = 2000.0, kApproach = 0.5;  // m, kg/m^3, m/s (relative)

double sphere_mass(double r) { return kRho * 4.0 / 3.0 * constants::pi * r * r * r; }

// Two equal spheres 1 cm apart closing head-on at 0.5 m/s: normal spring only,
// elastic (eps_N = 1), no gravity.
Simulation head_on_pair(double k_N, double time_step = 0.0) {
  ParticleArrays p;
  p.add_sphere(-kRadius - 0.005, 0, 0, kRadius, sphere_mass(kRadius));
  p.add_sphere(kRadius + 0.005, 0, 0, kRadius, sphere_mass(kRadius));
  p.vx[0] = 0.5 * kApproach;
  p.vx[1] = -0.5 * kApproach;
  MaterialParameters m;
  m.eps_N = m.eps_S = 1.0;
  m.k_N = k_N;
  m.expected_max_speed = kApproach;  // k_N (when 0): 1% overlap at this closing speed
  SimulationOptions o;
  o.effects = {};
  o.gravity = "none";
  o.threads = 1;
  o.time_step = time_step;
  return Simulation(std::move(p), m, o);
}

struct Collision {
  double energy_error = 0.0;   // |KE_after / KE_before - 1|
  double max_overlap = 0.0;    // of the radius
  double worst_energy = 0.0;   // max |E(t)/E_0 - 1| with the spring energy, during contact
};

Collision collide(Simulation& sim) {
  const double e0 = sim.diagnostics().total_energy();
  Collision c;
  for (int s = 0; s < 1000000; ++s) {
    sim.step();
    const Diagnostics d = sim.diagnostics();
    c.max_overlap = std::max(c.max_overlap, d.max_overlap_fraction);
    c.worst_energy = std::max(c.worst_energy, std::fabs(d.total_energy() / e0 - 1.0));
    const auto& p = sim.particles();
    if (p.x[1] - p.x[0] > 2 * kRadius + 0.01 && p.vx[1] > 0) {
      c.energy_error = std::fabs(d.kinetic_energy / e0 - 1.0);
      return c;
    }
  }
  ADD_FAILURE() << "the spheres never separated";
  return c;
}

// Wraps a field and integrates its net force on the pile, sum_i m_i a_i, with the
// trapezoid rule of kick-drift-kick leapfrog (each step kicks by dt/2 with the forces
// at both ends): the impulse J that the total momentum must change by, since contacts
// and direct-sum gravity are internal.
class MeteredField : public ExternalField {
 public:
  MeteredField(std::shared_ptr<const ExternalField> inner, double dt) : inner_(std::move(inner)), dt_(dt) {}
  void add_accelerations(double t, const ParticleArrays& p, const std::uint32_t* ids, double* ax, double* ay,
                         double* az) const override {
    const std::size_t n = p.size();
    bx_.assign(n, 0.0);
    by_.assign(n, 0.0);
    bz_.assign(n, 0.0);
    inner_->add_accelerations(t, p, ids, bx_.data(), by_.data(), bz_.data());
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      ax[i] += bx_[i];
      ay[i] += by_[i];
      az[i] += bz_[i];
      force += p.mass[i] * Eigen::Vector3d(bx_[i], by_[i], bz_[i]);
    }
    if (has_last_) {
      impulse_ += 0.5 * dt_ * (last_ + force);
      impulse_scale_ += 0.5 * dt_ * (last_.norm() + force.norm());
    }
    last_ = force;
    has_last_ = true;
  }
  double potential_energy(double t, const ParticleArrays& p) const override { return inner_->potential_energy(t, p); }
  Eigen::Vector3d impulse() const { return impulse_; }
  double impulse_scale() const { return impulse_scale_; }  // integral of |F| dt

 private:
  std::shared_ptr<const ExternalField> inner_;
  double dt_;
  mutable std::vector<double> bx_, by_, bz_;
  mutable Eigen::Vector3d last_ = Eigen::Vector3d::Zero(), impulse_ = Eigen::Vector3d::Zero();
  mutable double impulse_scale_ = 0.0;
  mutable bool has_last_ = false;
};

Eigen::Vector3d momentum(const Diagnostics& d) {
  return {d.linear_momentum[0], d.linear_momentum[1], d.linear_momentum[2]};
}

// Runs `stage` of the scene the way the pipeline does; returns the artifact path.
fs::path run_stage(const std::string& scene_text, const std::string& stage_name, const fs::path& dir) {
  auto root = ConfigNode::load_string(scene_text, "superearth_stability.yaml");
  const auto header = read_scene_header(root, stage_testing::program_stage_names());
  auto aggregate = make_aggregate_stage();
  auto flyby = make_flyby_stage();
  aggregate->configure(root, header);
  flyby->configure(root, header);
  root.check_all_used();
  Stage& stage = stage_name == "aggregate" ? *aggregate : *flyby;
  StageContext ctx;
  ctx.scene = &header;
  ctx.output_dir = dir;
  ctx.threads = 1;
  ctx.inputs["aggregate"] = dir / "aggregate.h5";
  Provenance p;
  p.schema_name = stage.schema_name();
  p.artifact_hash = stage_name + "-stability";
  const fs::path path = dir / (stage.artifact() + ".h5");
  ArtifactWriter w(path, p);
  stage.run(ctx, w);
  w.commit();
  return path;
}

}  // namespace

TEST(StabilityDem, StiffnessHundredTimesTheDefaultShrinksTheStepTenfoldAndConservesEnergy) {
  Simulation soft = head_on_pair(0.0);  // k_N derived: 1% overlap at 0.5 m/s (docs/model.md sections 3-7)
  const double k_default = soft.material().k_N;
  Simulation stiff = head_on_pair(100.0 * k_default);
  // t_c = pi sqrt(mu/k) without damping: the derived step (t_c/30) falls by sqrt(100).
  EXPECT_NEAR(stiff.time_step() / soft.time_step(), 0.1, 1e-12);
  const Collision a = collide(soft), b = collide(stiff);
  std::printf("default k_N: energy error %.2e (during %.2e), overlap %.4f; 100x: %.2e (%.2e), %.4f\n",
              a.energy_error, a.worst_energy, a.max_overlap, b.energy_error, b.worst_energy, b.max_overlap);
  // Elastic, 30 steps per contact: the leapfrog's shadow energy differs from E by
  // O((omega dt)^2 / 8) ~ 3e-3 during the contact (measured 2.7e-3 at both stiffnesses)
  // and returns the kinetic energy to ~1e-5 after it (1.3e-5 and 4e-6).
  EXPECT_LT(a.energy_error, 1e-4);
  EXPECT_LT(b.energy_error, 1e-4);
  EXPECT_LT(a.worst_energy, 5e-3);
  EXPECT_LT(b.worst_energy, 5e-3);
  // The overlap scales as 1/sqrt(k): 1% of the radius by design, 0.1% at 100x.
  EXPECT_NEAR(a.max_overlap, 0.01, 1e-3);
  EXPECT_NEAR(b.max_overlap / a.max_overlap, 0.1, 5e-3);
}

TEST(StabilityDem, StaleExplicitStepAfterAHundredfoldStiffnessStaysBounded) {
  // A scene that raises k_N 100x but keeps an explicit time_step sized for the old one
  // runs at 3 steps per contact (omega dt = pi/3, inside leapfrog's limit of 2): it
  // stays finite and returns the energy to a few per cent. An explicit step above
  // half the contact time (omega dt > pi/2, close to leapfrog's limit of 2) is refused.
  Simulation soft = head_on_pair(0.0);
  Simulation stale = head_on_pair(100.0 * soft.material().k_N, soft.time_step());
  EXPECT_NEAR(stale.material().contact_time / stale.time_step(), 3.0, 1e-9);
  const Collision c = collide(stale);
  std::printf("stale step: energy error after %.3e, worst during contact %.3e, overlap %.3e\n",
              c.energy_error, c.worst_energy, c.max_overlap);
  EXPECT_LT(c.energy_error, 0.05);
  EXPECT_LT(c.max_overlap, 0.01);
}

TEST(StabilityDem, ExplicitStepAboveHalfTheContactTimeIsRefused) {
  Simulation soft = head_on_pair(0.0);
  const double k = 100.0 * soft.material().k_N;
  const double t_c = head_on_pair(k).material().contact_time;
  EXPECT_NO_THROW(head_on_pair(k, 0.49 * t_c));
  try {
    head_on_pair(k, 0.6 * t_c);
    FAIL() << "a step of 0.6 contact times must be refused";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("integration.time_step"), std::string::npos) << m;
    EXPECT_NE(m.find("unstable"), std::string::npos) << m;
  }
}

TEST(StabilityDem, SuperEarthAt2e7MetresWithoutNaNAndMomentumChangedByTheTideOnly) {
  // configs/superearth.yaml cut to 250 spheres and 20 min around periastron. Without
  // cohesion the DEM is scale-free (docs/model.md sections 3-7): k_N from the escape speed
  // (21 km/s here) keeps the contact time, and the step count, of the 100 m body.
  const fs::path dir = fs::path(TIDALFRAG_BINARY_DIR) / "test_output" / "stability_superearth";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene =
      "name: superearth_stability\n"
      "stages: [aggregate, flyby]\n"
      "output_dir: " + dir.string() + "\n"
      "seed: 3\n"
      "threads: 1\n"
      "star: {mass: 0.5 M_sun, radius: 0.5 R_sun, kind: main_sequence}\n"
      "orbit: {periastron_distance: 4e8 m, eccentricity: 0.999}\n"
      "aggregate:\n"
      "  count: 250\n"
      "  body_radius: 2e7 m\n"
      "  bulk_density: 2000 kg/m^3\n"
      "  time_limit: 10\n"
      "flyby:\n"
      "  effects: [self_gravity, friction, rolling, twisting, stellar_tide, planet]\n"
      "  start_time: -10 min\n"
      "  end_time: 10 min\n"
      "  planet: {mass: 1 M_jup, semi_major_axis: 5.2 AU}\n"
      "  integration: {gravity_solver: tree, opening_angle: 0.5, gravity_interval: 4}\n"
      "  exposure_interval: 10 min\n"
      "  checkpoint: {enabled: false}\n";
  run_stage(scene, "aggregate", dir);
  const fs::path dem = run_stage(scene, "flyby", dir);

  ArtifactReader r(dem, "tidalfrag.dem", 1);
  EXPECT_NEAR(r.attribute_double("/", "body_radius") / 2e7, 1.0, 0.05);
  for (double v : r.read_matrix("particles/position").data) ASSERT_TRUE(std::isfinite(v));
  for (double v : r.read_matrix("particles/velocity").data) ASSERT_TRUE(std::isfinite(v));
  for (const char* series : {"kinetic_energy", "gravitational_energy", "spring_energy", "external_energy",
                             "total_energy", "momentum_x", "angular_momentum_z"})
    for (double v : r.read_doubles(std::string("diagnostics/") + series)) ASSERT_TRUE(std::isfinite(v)) << series;
  for (const char* col : {"mass", "a", "c_over_a", "energy_change_fraction", "effective_spin_period"})
    for (double v : r.read_doubles(std::string("fragments/") + col)) ASSERT_TRUE(std::isfinite(v)) << col;
  // Overlaps stay bounded: below the 3% warning level of the contact design (1%).
  const auto overlap = r.read_doubles("diagnostics/max_overlap_fraction");
  EXPECT_LT(*std::max_element(overlap.begin(), overlap.end()), 0.03);

  // Momentum, on the same pile. At R_p/d_p = 0.05 the tide's net force on the
  // stretching body is no longer negligible (octupole order, ~R_p/d_p of the tidal
  // force: ~1% of M v_esc over these 20 min), so momentum is not conserved in the
  // centre-of-mass frame: it must change by exactly the impulse of the tide, contacts
  // and direct-sum gravity (also under the multi-rate split) being internal.
  StoredAggregate agg = read_aggregate(dir / "aggregate.h5");
  MaterialParameters m;  // phi35, k_N from 1% overlap at the escape speed
  SimulationOptions o;
  o.effects = {DemEffect::self_gravity, DemEffect::friction, DemEffect::rolling, DemEffect::twisting};
  o.gravity = "direct";
  o.gravity_interval = 4;
  o.threads = 1;
  o.start_time = -600.0;
  ParticleArrays pile = relax_under_contact_law(std::move(agg.particles), m, o, 200.0);
  const double M = pile.total_mass();
  Simulation sim(std::move(pile), m, o);
  const double star_mass = 0.5 * constants::M_sun;
  auto tide = std::make_shared<MeteredField>(
      std::make_shared<StellarTide>(star_mass, make_reference_orbit(star_mass, M, 4e8, 0.999)), sim.time_step());
  sim.add_external_field(tide);
  const Eigen::Vector3d p0 = momentum(sim.diagnostics());
  sim.advance_to(600.0);
  const Eigen::Vector3d dp = momentum(sim.diagnostics()) - p0;
  const double v_esc = std::sqrt(2 * constants::G * M / 2e7);
  std::printf("super-Earth: |dP| = %.3e M v_esc, |dP - J| = %.3e of int |F| dt, %llu steps\n",
              dp.norm() / (M * v_esc), (dp - tide->impulse()).norm() / tide->impulse_scale(),
              static_cast<unsigned long long>(sim.step_count()));
  EXPECT_GT(dp.norm(), 1e-4 * M * v_esc) << "the test must see the net tidal force";
  EXPECT_LT((dp - tide->impulse()).norm(), 1e-9 * tide->impulse_scale());
  EXPECT_LT(sim.quick_diagnostics().max_overlap_fraction, 0.03);
}
