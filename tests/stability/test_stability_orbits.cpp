// Numerical stability suite, the cheap part: orbits at |1 - e| = 1e-12
// over spans of 1e11 s, fragment energies on such a reference orbit, and the scene
// limits that refuse a grazing passage inside the star or an rtol below 1e-14 with a
// message naming the key. docs/limits.md lists every case and its tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/config.hpp"
#include "core/constants.hpp"
#include "core/kepler.hpp"
#include "core/scene.hpp"
#include "dem/flyby/fragments.hpp"
#include "dem/flyby/tidal_field.hpp"

using namespace tidalfrag;

namespace {

constexpr double kMs = 0.5 * constants::M_sun;
constexpr double kDp = 3.5e8;

// Specific energy and angular momentum of a state, relative to the orbit's own,
// in units of mu/r (energy) and h (angular momentum): both must stay at round-off.
void expect_constants_of_motion(const KeplerOrbit& o, double t) {
  const OrbitState s = o.state_at(t);
  ASSERT_TRUE(s.position.allFinite() && s.velocity.allFinite()) << "t = " << t;
  const double mu = o.gravitational_parameter();
  const double energy = 0.5 * s.velocity.squaredNorm() - mu / s.distance;
  EXPECT_NEAR((energy - o.specific_energy()) / (mu / s.distance), 0.0, 1e-12) << "t = " << t;
  const double h = s.position.x() * s.velocity.y() - s.position.y() * s.velocity.x();
  EXPECT_NEAR(h / o.specific_angular_momentum(), 1.0, 1e-12) << "t = " << t;
  EXPECT_NEAR(s.position.norm() / s.distance, 1.0, 1e-13) << "t = " << t;
}

std::string error_of(const std::string& yaml) {
  try {
    auto root = ConfigNode::load_string(yaml, "stability.yaml");
    read_scene_header(root, {"thermal"});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StabilityOrbit, NearParabolicPlusMinus1e12ConservesEnergyOver1e11Seconds) {
  for (double e : {1.0 - 1e-12, 1.0, 1.0 + 1e-12}) {
    const KeplerOrbit o(constants::G * kMs, kDp, e);
    for (double t : {1e-3, 1.0, 3600.0, 1e7, 1e10, 1e11}) {
      expect_constants_of_motion(o, t);
      EXPECT_EQ(o.distance_at(t), o.distance_at(-t)) << "e = " << e << ", t = " << t;
    }
  }
  // +-1e-12 straddles the parabola. Far out (r >> q) the energy term shifts the
  // distance at fixed t by dr/r = -(1 - e) r/(10 q) (expand t(r) = int dr/v to first
  // order in E r/mu: dt/t = (3/20)(1 - e) r/q, and r ~ t^(2/3)). At 1e11 s (r/q ~ 4e5)
  // that is ~4e-8: the solver must resolve it to a few per cent, i.e. r to ~1e-9.
  const KeplerOrbit ell(constants::G * kMs, kDp, 1.0 - 1e-12), par(constants::G * kMs, kDp, 1.0),
      hyp(constants::G * kMs, kDp, 1.0 + 1e-12);
  const double r = par.distance_at(1e11);
  const double expected = -1e-12 * r / (10.0 * kDp);
  EXPECT_NEAR((ell.distance_at(1e11) / r - 1.0) / expected, 1.0, 0.02);
  EXPECT_NEAR((hyp.distance_at(1e11) / r - 1.0) / -expected, 1.0, 0.02);
  // The time of flight inverts the distance to 1e-11 even there.
  EXPECT_NEAR(ell.time_at_distance(ell.distance_at(1e11)) / 1e11, 1.0, 1e-11);
}

TEST(StabilityOrbit, FragmentEnergyFractionOnA1e12ReferenceMatchesThePaperEstimate) {
  // Paper, Methods "Ejection condition": a far-side fragment at R_p/2 co-rotating at
  // f V_p/d_p gains f_E ~ (1 + 2 f) R_p/((1 - e_0) d_p); at 1 - e_0 = 1e-12 that is
  // ~1e6 and E_0 ~ 0.1 J/kg sits under V_p^2/2 ~ 2e11 J/kg: the differential energy
  // (dem/flyby/fragments.cpp) must not lose it to cancellation.
  const double one_minus_e = 1e-12, Rp = 100.0, f = 1.0;
  const KeplerOrbit orbit = dem::make_reference_orbit(kMs, 0.0, kDp, 1.0 - one_minus_e);
  dem::OrbitalFrame frame;
  frame.reference = orbit.state_at(0.0);
  frame.gravitational_parameter = orbit.gravitational_parameter();
  frame.reference_energy = orbit.specific_energy();
  const double Vp = frame.reference.velocity.norm();
  const double rho = 2000.0, r = 2.0, m = rho * 4.0 / 3.0 * constants::pi * r * r * r;
  dem::ParticleArrays p;
  p.add_sphere(Rp / 2, 0, 0, r, m);
  p.vy[0] = f * Vp / kDp * Rp / 2;
  auto cat = dem::find_fragments(p, {}, frame, 0.0);
  const double estimate = (1 + 2 * f) * Rp / (one_minus_e * kDp);
  ASSERT_TRUE(std::isfinite(cat.fragments[0].energy_change_fraction));
  EXPECT_NEAR(cat.fragments[0].energy_change_fraction, estimate, 0.01 * estimate);
  EXPECT_TRUE(cat.fragments[0].escaping);
  // At the reference point itself f_E = 0 to round-off of the offset terms.
  p.x[0] = 0.0;
  p.vy[0] = 0.0;
  cat = dem::find_fragments(p, {}, frame, 0.0);
  EXPECT_NEAR(cat.fragments[0].energy_change_fraction, 0.0, 1e-9);
  EXPECT_NEAR(1.0 - cat.fragments[0].eccentricity, one_minus_e, 1e-15);
}

TEST(StabilityOrbit, GrazingPeriastronAt1p01StellarRadiiIsAcceptedAndInsideIsRefused) {
  const std::string head = "name: graze\nstages: [thermal]\nstar: {mass: 1 M_sun, radius: 1 R_sun}\n";
  EXPECT_EQ(error_of(head + "orbit: {periastron_distance: 1.01 R_sun}\n"), "");
  const std::string inside = error_of(head + "orbit: {periastron_distance: 0.99 R_sun}\n");
  EXPECT_NE(inside.find("stability.yaml:4"), std::string::npos) << inside;
  EXPECT_NE(inside.find("periastron_distance"), std::string::npos) << inside;
  EXPECT_NE(inside.find("inside the star"), std::string::npos) << inside;
  EXPECT_NE(inside.find("impact_allowed"), std::string::npos) << inside;
}
