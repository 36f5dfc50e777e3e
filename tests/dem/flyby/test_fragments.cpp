// Fragment finder (dem/flyby/fragments.hpp) on constructed clusters, and the per-fragment
// orbital quantities against the paper's ejection estimate (Methods "Ejection condition").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "core/constants.hpp"
#include "dem/flyby/fragments.hpp"

namespace {

using namespace tidalfrag;
using namespace tidalfrag::dem;

constexpr double kRho = 2000.0;

double sphere_mass(double r) { return 4.0 / 3.0 * constants::pi * r * r * r * kRho; }

// n x n x n simple-cubic block of touching spheres (centres 2r (1 - 0.5%) apart).
void add_block(ParticleArrays& p, Eigen::Vector3d origin, int n, double r, Eigen::Vector3d v = {0, 0, 0}) {
  const double s = 2.0 * r * 0.995;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        p.add_sphere(origin.x() + i * s, origin.y() + j * s, origin.z() + k * s, r, sphere_mass(r));
        p.vx.back() = v.x();
        p.vy.back() = v.y();
        p.vz.back() = v.z();
      }
}

std::size_t group_count(const std::vector<std::int64_t>& labels) {
  return std::set<std::int64_t>(labels.begin(), labels.end()).size();
}

// O(N^2) reference partition: components of the touching graph.
std::vector<std::int64_t> brute_force_groups(const ParticleArrays& p, double link_fraction) {
  const std::size_t n = p.size();
  std::vector<std::int64_t> label(n, -1);
  std::int64_t next = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (label[s] >= 0) continue;
    std::vector<std::size_t> stack{s};
    label[s] = next;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      for (std::size_t j = 0; j < n; ++j) {
        if (label[j] >= 0) continue;
        const double d = std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]);
        if (d <= (1 + link_fraction) * (p.radius[i] + p.radius[j])) {
          label[j] = next;
          stack.push_back(j);
        }
      }
    }
    ++next;
  }
  return label;
}

OrbitalFrame periastron_frame(double one_minus_e, double body_mass = 0.0) {
  const double Ms = 0.5 * constants::M_sun;
  const KeplerOrbit orbit = make_reference_orbit(Ms, body_mass, 3.5e8, 1.0 - one_minus_e);
  OrbitalFrame f;
  f.reference = orbit.state_at(0.0);
  f.gravitational_parameter = orbit.gravitational_parameter();
  f.reference_energy = orbit.specific_energy();
  return f;
}

TEST(FragmentFinder, SeparatesConstructedClusters) {
  ParticleArrays p;
  add_block(p, {0, 0, 0}, 3, 1.0);       // 27 touching spheres
  add_block(p, {50, 0, 0}, 2, 2.0);      // 8 larger spheres
  p.add_sphere(-30, 0, 0, 1.0, sphere_mass(1.0));  // a loner
  for (int i = 0; i < 5; ++i)            // a chain linked end to end
    p.add_sphere(0, 40 + i * 1.99, 0, 1.0, sphere_mass(1.0));
  const auto labels = touching_groups(p, 0.0);
  ASSERT_EQ(labels.size(), p.size());
  EXPECT_EQ(group_count(labels), 4u);
  for (std::size_t i = 1; i < 27; ++i) EXPECT_EQ(labels[i], labels[0]);
  for (std::size_t i = 28; i < 35; ++i) EXPECT_EQ(labels[i], labels[27]);
  EXPECT_NE(labels[0], labels[27]);
  for (std::size_t i = 37; i < 41; ++i) EXPECT_EQ(labels[i], labels[36]);
  EXPECT_EQ(labels[0], 0);  // numbered by first particle
}

TEST(FragmentFinder, LinkFractionBridgesSmallGaps) {
  ParticleArrays p;
  p.add_sphere(0, 0, 0, 1.0, 1.0);
  p.add_sphere(2.02, 0, 0, 1.0, 1.0);  // 1% gap of r_i + r_j
  EXPECT_EQ(group_count(touching_groups(p, 0.0)), 2u);
  EXPECT_EQ(group_count(touching_groups(p, 0.02)), 1u);
  EXPECT_THROW(touching_groups(p, -0.1), std::invalid_argument);
}

TEST(FragmentFinder, MatchesBruteForceOnRandomGas) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 40.0), ur(0.5, 1.5);
  ParticleArrays p;
  for (int i = 0; i < 1500; ++i) p.add_sphere(u(rng), u(rng), u(rng), ur(rng), 1.0);
  for (double link : {0.0, 0.05}) {
    const auto fast = touching_groups(p, link);
    const auto slow = brute_force_groups(p, link);
    EXPECT_EQ(fast, slow) << "link " << link;  // both numbered by first particle
    EXPECT_GT(group_count(fast), 10u);
    EXPECT_LT(group_count(fast), 1400u);
  }
}

TEST(FragmentFinder, FarApartClustersSharingHashCellsStaySeparate) {
  // 2^21 cells apart on one axis: the two blocks share hash keys.
  ParticleArrays p;
  add_block(p, {0, 0, 0}, 2, 1.0);
  const double h = 2.0 * 1.0;
  add_block(p, {h * (1 << 21), 0, 0}, 2, 1.0);
  EXPECT_EQ(group_count(touching_groups(p, 0.0)), 2u);
}

TEST(FragmentFinder, MergesOnlyBoundPairsInsideHillSphere) {
  ParticleArrays p;
  add_block(p, {0, 0, 0}, 3, 5.0);
  add_block(p, {60, 0, 0}, 3, 5.0);
  auto labels = touching_groups(p, 0.0);
  ASSERT_EQ(group_count(labels), 2u);
  // At rest: bound, no star.
  auto merged = labels;
  EXPECT_EQ(merge_bound_groups(p, merged, constants::G, 0.0, 0.0), 1u);
  EXPECT_EQ(group_count(merged), 1u);
  // A star close enough that the pair's Hill radius is below their separation.
  merged = labels;
  const double gm = constants::G * constants::M_sun;
  EXPECT_EQ(merge_bound_groups(p, merged, constants::G, gm, 3.5e8), 0u);
  EXPECT_EQ(group_count(merged), 2u);
  // Receding faster than escape speed: not bound.
  const double m = 27 * sphere_mass(5.0);
  const double v_esc = std::sqrt(2 * constants::G * 2 * m / 45.0);
  for (std::size_t i = 27; i < 54; ++i) p.vx[i] = 2.0 * v_esc;
  merged = labels;
  EXPECT_EQ(merge_bound_groups(p, merged, constants::G, 0.0, 0.0), 0u);
}

TEST(FragmentFinder, CatalogueSortedByMassWithConsistentLabels) {
  ParticleArrays p;
  add_block(p, {0, 0, 0}, 2, 1.0);    // 8 particles
  add_block(p, {30, 0, 0}, 4, 1.0);   // 64 particles: the largest
  add_block(p, {-30, 0, 0}, 3, 1.0);  // 27
  FragmentOptions opt;
  const auto cat = find_fragments(p, opt, periastron_frame(1e-6), 0.0);
  ASSERT_EQ(cat.fragments.size(), 3u);
  EXPECT_EQ(cat.fragments[0].body.count, 64u);
  EXPECT_EQ(cat.fragments[1].body.count, 27u);
  EXPECT_EQ(cat.fragments[2].body.count, 8u);
  EXPECT_NEAR(cat.fragments[0].body.mass, 64 * sphere_mass(1.0), 1e-9 * sphere_mass(1.0));
  EXPECT_EQ(cat.particle_fragment[0], 2);
  EXPECT_EQ(cat.particle_fragment[8], 0);
  EXPECT_EQ(cat.particle_fragment[8 + 64], 1);
  // A cube: a = b = c, c/a = 1.
  EXPECT_NEAR(cat.fragments[0].body.c / cat.fragments[0].body.a, 1.0, 1e-9);
}

TEST(FragmentOrbits, FragmentAtCentreKeepsReferenceOrbit) {
  ParticleArrays p;
  add_block(p, {-1, -1, -1}, 2, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {  // centre of mass exactly at the origin
    p.x[i] = (i & 1 ? 1.0 : -1.0) * 0.995;
    p.y[i] = (i & 2 ? 1.0 : -1.0) * 0.995;
    p.z[i] = (i & 4 ? 1.0 : -1.0) * 0.995;
  }
  const OrbitalFrame frame = periastron_frame(1e-6);
  const auto cat = find_fragments(p, {}, frame, 0.0);
  ASSERT_EQ(cat.fragments.size(), 1u);
  const Fragment& f = cat.fragments[0];
  EXPECT_NEAR(f.energy_change_fraction, 0.0, 1e-12);
  EXPECT_NEAR(f.periastron_distance, 3.5e8, 1e-4);
  EXPECT_NEAR(1.0 - f.eccentricity, 1e-6, 1e-14);
  EXPECT_FALSE(f.escaping);
  EXPECT_EQ(f.v_infinity, 0.0);
}

TEST(FragmentOrbits, OuterFragmentMatchesPaperEjectionEstimate) {
  // A fragment at r_f = R_p/2 on the far side at periastron, co-rotating with
  // Omega_f = f V_p/d_p: f_E ~ (1 + 2f) R_p / ((1 - e_0) d_p) (paper, Methods).
  const double Rp = 100.0, dp = 3.5e8, one_minus_e = 1e-6, f = 1.0;
  const OrbitalFrame frame = periastron_frame(one_minus_e);
  const double Vp = frame.reference.velocity.norm();
  const double omega = f * Vp / dp;
  ParticleArrays p;
  p.add_sphere(Rp / 2, 0, 0, 2.0, sphere_mass(2.0));
  p.vy[0] = omega * Rp / 2;  // Omega^ x r^ = z x x = +y, the orbital direction
  auto cat = find_fragments(p, {}, frame, 0.0);
  const double estimate = (1 + 2 * f) * Rp / (one_minus_e * dp);
  EXPECT_NEAR(cat.fragments[0].energy_change_fraction, estimate, 0.01 * estimate);
  // Near side: the opposite change.
  p.x[0] = -Rp / 2;
  p.vy[0] = -omega * Rp / 2;
  cat = find_fragments(p, {}, frame, 0.0);
  EXPECT_NEAR(cat.fragments[0].energy_change_fraction, -estimate, 0.01 * estimate);
  EXPECT_LT(cat.fragments[0].periastron_distance, dp);
}

TEST(FragmentOrbits, EscapeAndPlanetCriterion) {
  const double one_minus_e = 1e-7;  // |E_0| small: a 100 m offset unbinds the far side
  OrbitalFrame frame = periastron_frame(one_minus_e);
  const double Vp = frame.reference.velocity.norm();
  ParticleArrays p;
  p.add_sphere(50.0, 0, 0, 2.0, sphere_mass(2.0));
  p.vy[0] = Vp / 3.5e8 * 50.0;
  auto cat = find_fragments(p, {}, frame, 0.0);
  const Fragment& f = cat.fragments[0];
  ASSERT_GT(f.energy_change_fraction, 1.0);
  EXPECT_TRUE(f.escaping);
  EXPECT_GT(f.orbital_energy, 0.0);
  EXPECT_NEAR(f.v_infinity, std::sqrt(2 * f.orbital_energy), 1e-12);
  EXPECT_GT(f.eccentricity, 1.0);
  // Long-double check of E' from the absolute state.
  const long double mu = frame.gravitational_parameter;
  const long double rx = (long double)frame.reference.position.x() + 50.0L;
  const long double vy = (long double)frame.reference.velocity.y() + (long double)p.vy[0];
  const long double vx = frame.reference.velocity.x();
  const long double ry = frame.reference.position.y();
  const long double e_direct = 0.5L * (vx * vx + vy * vy) - mu / std::sqrt(rx * rx + ry * ry);
  EXPECT_NEAR(f.orbital_energy, (double)e_direct, 1e-6 * std::abs(frame.reference_energy));
  // A planet whose potential exceeds E' keeps it bound.
  frame.planet = {constants::M_jupiter, constants::G * constants::M_jupiter / (2 * f.orbital_energy)};
  cat = find_fragments(p, {}, frame, 0.0);
  EXPECT_FALSE(cat.fragments[0].escaping);
  EXPECT_EQ(cat.fragments[0].v_infinity, 0.0);
}

TEST(FragmentOrbits, ParabolicReferenceHasUndefinedEnergyFraction) {
  OrbitalFrame frame = periastron_frame(0.0);
  ParticleArrays p;
  p.add_sphere(50.0, 0, 0, 2.0, sphere_mass(2.0));
  const auto cat = find_fragments(p, {}, frame, 0.0);
  EXPECT_TRUE(std::isnan(cat.fragments[0].energy_change_fraction));
  EXPECT_TRUE(cat.fragments[0].escaping);  // far side of a parabolic orbit: E' > 0
}

}  // namespace
