// The Encke-form stellar tide (dem/flyby/tidal_field.hpp) against extended-precision direct
// differences, and the start criterion of the flyby.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <vector>

#include "core/constants.hpp"
#include "dem/flyby/tidal_field.hpp"

namespace {

using tidalfrag::dem::differential_point_mass_acceleration;
using tidalfrag::dem::differential_point_mass_potential;
using Vec = Eigen::Vector3d;

constexpr double kStarGM = tidalfrag::constants::G * 0.5 * tidalfrag::constants::M_sun;

// -GM [ (R+x)/|R+x|^3 - R/|R|^3 ] by direct subtraction in type T.
template <typename T>
T sqrt_t(T v) {
  T s = static_cast<T>(std::sqrt(static_cast<double>(v)));
  for (int i = 0; i < 3; ++i) s = (s + v / s) / 2;  // Newton: exact to T's precision
  return s;
}
template <typename T>
Vec direct_difference(double gm, const Vec& R, const Vec& x) {
  T Rv[3], rv[3];
  for (int k = 0; k < 3; ++k) {
    Rv[k] = R[k];
    rv[k] = static_cast<T>(R[k]) + static_cast<T>(x[k]);
  }
  const T R2 = Rv[0] * Rv[0] + Rv[1] * Rv[1] + Rv[2] * Rv[2];
  const T r2 = rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2];
  const T iR3 = 1 / (R2 * sqrt_t(R2)), ir3 = 1 / (r2 * sqrt_t(r2));
  Vec a;
  for (int k = 0; k < 3; ++k) a[k] = static_cast<double>(-static_cast<T>(gm) * (rv[k] * ir3 - Rv[k] * iR3));
  return a;
}

Vec random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Vec v(n(rng), n(rng), n(rng));
  return v.normalized();
}

// Worst relative error of the Encke form against a reference, over random geometries.
template <typename Reference>
double worst_error(double offset_ratio, Reference reference) {
  std::mt19937_64 rng(42);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec R = 3.5e8 * random_unit(rng);
    const Vec x = offset_ratio * 3.5e8 * random_unit(rng);
    const Vec a = differential_point_mass_acceleration(kStarGM, R, x);
    const Vec ref = reference(R, x);
    worst = std::max(worst, (a - ref).norm() / ref.norm());
  }
  return worst;
}

TEST(StellarTide, EnckeFormMatchesQuadPrecisionToRoundOff) {
  // |x|/|R| = 1e-7 is the requirement: a 35 m offset at 3.5e8 m.
  for (double ratio : {1e-7, 1e-5, 1e-3, 1e-1}) {
    const double err = worst_error(ratio, [](const Vec& R, const Vec& x) {
      return direct_difference<__float128>(kStarGM, R, x);
    });
    EXPECT_LT(err, 2e-15) << "offset ratio " << ratio;
  }
}

TEST(StellarTide, EnckeFormMatchesLongDoubleDirectDifference) {
  // long double keeps ~19 digits, the direct difference loses log10(|R|/|x|) of them;
  // the tolerance is that loss, not the Encke form's error.
  const auto ld = [](const Vec& R, const Vec& x) { return direct_difference<long double>(kStarGM, R, x); };
  EXPECT_LT(worst_error(1e-7, ld), 1e-11);
  EXPECT_LT(worst_error(1e-3, ld), 2e-15);  // double round-off of the Encke form itself
}

TEST(StellarTide, NaiveDoubleDifferenceWouldFail) {
  // The reason for the Encke form: plain double subtraction loses ~7 digits here.
  const double err = worst_error(1e-7, [](const Vec& R, const Vec& x) {
    return direct_difference<__float128>(kStarGM, R, x);
  });
  std::mt19937_64 rng(7);
  double naive_worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec R = 3.5e8 * random_unit(rng), x = 35.0 * random_unit(rng);
    const Vec ref = direct_difference<__float128>(kStarGM, R, x);
    naive_worst = std::max(naive_worst, (direct_difference<double>(kStarGM, R, x) - ref).norm() / ref.norm());
  }
  EXPECT_GT(naive_worst, 1e-11);
  EXPECT_LT(err, naive_worst * 1e-3);
}

TEST(StellarTide, LeadingOrderIsTheTidalTensor) {
  // a ~ -GM/R^3 (x - 3 (R^.x) R^) for |x| << |R| (Hill's approximation).
  const Vec R(3.5e8, 0, 0);
  const Vec x(60.0, -20.0, 10.0);
  const Vec a = differential_point_mass_acceleration(kStarGM, R, x);
  const double k = kStarGM / std::pow(3.5e8, 3);
  const Vec hill(2.0 * k * x.x(), -k * x.y(), -k * x.z());
  EXPECT_LT((a - hill).norm() / hill.norm(), 3 * 60.0 / 3.5e8);
}

TEST(StellarTide, PotentialIsConsistentWithAcceleration) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec R = 4e8 * random_unit(rng), x = 80.0 * random_unit(rng);
    const Vec a = differential_point_mass_acceleration(kStarGM, R, x);
    const double h = 1e-3;
    for (int k = 0; k < 3; ++k) {
      Vec xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      const double grad = (differential_point_mass_potential(kStarGM, R, xp) -
                           differential_point_mass_potential(kStarGM, R, xm)) / (2 * h);
      EXPECT_NEAR(-grad, a[k], 1e-6 * a.norm());
    }
    // Second order: phi = GM/(2R^3) (|x|^2 - 3 (R^.x)^2) + O(|x|^3/R^4).
    const double Rn = R.norm(), c = R.dot(x) / Rn;
    const double quad = kStarGM / (2 * Rn * Rn * Rn) * (x.squaredNorm() - 3 * c * c);
    EXPECT_NEAR(differential_point_mass_potential(kStarGM, R, x), quad,
                1e-5 * kStarGM * x.squaredNorm() / (Rn * Rn * Rn));
  }
}

TEST(StellarTide, EnckeFunction) {
  for (double q : {-0.5, -1e-3, 1e-9, 1e-3, 0.5, 3.0})
    EXPECT_NEAR(tidalfrag::dem::encke_f(q), std::pow(1 + q, 1.5) - 1, 1e-15 * std::abs(std::pow(1 + q, 1.5)));
  // Small q: 3q/2 + 3q^2/8 + O(q^3), where pow(1+q,1.5)-1 keeps only two digits.
  const double q = 1e-14;
  EXPECT_NEAR(tidalfrag::dem::encke_f(q), 1.5 * q + 0.375 * q * q, 2e-16 * 1.5 * q);
  EXPECT_GT(std::abs(std::pow(1 + q, 1.5) - 1 - 1.5 * q), 1e-3 * 1.5 * q);
}

TEST(StellarTide, FieldAddsToAccelerationsAtReferencePosition) {
  const double Ms = 0.5 * tidalfrag::constants::M_sun;
  const auto orbit = tidalfrag::dem::make_reference_orbit(Ms, 8.4e9, 3.5e8, 1.0 - 1e-6);
  tidalfrag::dem::StellarTide tide(Ms, orbit);
  tidalfrag::dem::ParticleArrays p;
  p.add_sphere(100.0, 0.0, 0.0, 5.0, 1e6);
  p.add_sphere(0.0, -50.0, 20.0, 5.0, 1e6);
  std::vector<double> ax{1.0, 2.0}, ay{0.0, 0.0}, az{0.0, 0.0};
  const double t = 5000.0;
  tide.add_accelerations(t, p, nullptr, ax.data(), ay.data(), az.data());
  const Vec R = orbit.state_at(t).position;
  const Vec a0 = differential_point_mass_acceleration(kStarGM, R, Vec(100, 0, 0));
  const Vec a1 = differential_point_mass_acceleration(kStarGM, R, Vec(0, -50, 20));
  EXPECT_DOUBLE_EQ(ax[0], 1.0 + a0.x());
  EXPECT_DOUBLE_EQ(ay[0], a0.y());
  EXPECT_DOUBLE_EQ(ax[1], 2.0 + a1.x());
  EXPECT_DOUBLE_EQ(az[1], a1.z());
  EXPECT_NEAR(tide.potential_energy(t, p),
              1e6 * (differential_point_mass_potential(kStarGM, R, Vec(100, 0, 0)) +
                     differential_point_mass_potential(kStarGM, R, Vec(0, -50, 20))),
              1e-12);
}

// The per-particle loop runs on the engine's threads and is written out for the
// vectoriser: every particle of a 20,000-sphere cloud gets the closed form's value, and
// one and two threads give the same bits.
TEST(StellarTide, ThreadedLoopMatchesTheClosedFormBitForBitAcrossThreads) {
  const double Ms = 0.5 * tidalfrag::constants::M_sun;
  const auto orbit = tidalfrag::dem::make_reference_orbit(Ms, 8.4e9, 3.5e8, 1.0 - 1e-6);
  tidalfrag::dem::ParticleArrays p;
  std::uint64_t state = 12345;
  const auto uniform = [&] {  // in [-1, 1)
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 4503599627370496.0 - 1.0;
  };
  for (int i = 0; i < 20000; ++i) p.add_sphere(2e4 * uniform(), 300 * uniform(), 300 * uniform(), 3.0, 1e5);
  const double t = -1800.0;
  const auto field = [&](int threads) {
    tidalfrag::dem::StellarTide tide(Ms, orbit, threads);
    std::vector<double> a(3 * p.size(), 0.0);
    tide.add_accelerations(t, p, nullptr, a.data(), a.data() + p.size(), a.data() + 2 * p.size());
    return a;
  };
  const std::vector<double> one = field(1), two = field(2);
  EXPECT_EQ(one, two);
  const Vec R = orbit.state_at(t).position;
  const std::size_t n = p.size();
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec a = differential_point_mass_acceleration(kStarGM, R, Vec(p.x[i], p.y[i], p.z[i]));
    const Vec b(one[i], one[n + i], one[2 * n + i]);
    worst = std::max(worst, (a - b).norm() / a.norm());
  }
  std::cout << "largest relative difference from the closed form: " << worst << "\n";
  EXPECT_LT(worst, 1e-14);
}

TEST(StellarTide, OnsetDistanceIsOnePercentOfSurfaceGravity) {
  const double Ms = 0.5 * tidalfrag::constants::M_sun, Rp = 100.0;
  const double Mp = 4.0 / 3.0 * tidalfrag::constants::pi * Rp * Rp * Rp * 2000.0;
  const double d = tidalfrag::dem::tidal_onset_distance(Ms, Mp, Rp, 0.01);
  const Vec a = differential_point_mass_acceleration(tidalfrag::constants::G * Ms, Vec(d, 0, 0), Vec(Rp, 0, 0));
  const double g = tidalfrag::constants::G * Mp / (Rp * Rp);
  EXPECT_NEAR(a.norm() / g, 0.01, 0.01 * 3 * Rp / d);
  EXPECT_NEAR(d, 2.88e9, 0.01e9);  // 0.5 M_sun, rho_p 2000: ~8 d_p for d_p = 3.5e8 m
}

TEST(StellarTide, PlanetEscapeEnergy) {
  tidalfrag::dem::PlanetPotential none;
  EXPECT_EQ(none.escape_energy(), 0.0);
  tidalfrag::dem::PlanetPotential jup{tidalfrag::constants::M_jupiter, 5.2 * tidalfrag::constants::AU};
  EXPECT_NEAR(jup.escape_energy(), tidalfrag::constants::G * tidalfrag::constants::M_jupiter / (5.2 * tidalfrag::constants::AU), 1e-9);
}

}  // namespace
