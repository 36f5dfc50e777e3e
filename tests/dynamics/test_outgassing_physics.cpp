// Outgassing numbers of Methods "Vaporising H2O ice" (SPEC.md section 6).
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "dynamics/ellipsoid_area.hpp"
#include "dynamics/outgassing_check.hpp"
#include "dynamics/outgassing_physics.hpp"

using namespace tidalfrag::dynamics;
namespace c = tidalfrag::constants;

TEST(OutgassingPhysics, PapersQmaxAndQreqAt1AU) {
  // a = 100 m, b = c = 10 m, rho = 1000: m = 4.19e7 kg, Q_req = 0.70 kg/s (v_th 300 m/s),
  // Q_max = 1.37 kg/s with A_eff = pi a b, p = 0, eps 0.95, T 144 K, 54 kJ/mol, gamma 1.33.
  const double m = ellipsoid_mass(100, 10, 10, 1000);
  EXPECT_NEAR(m / 1e7, 4.19, 0.005);
  EXPECT_NEAR(required_production_rate(m, c::AU, ThrustModel{}), 0.70, 0.005);
  EXPECT_NEAR(maximum_production_rate(c::AU, maximum_projected_area(100, 10), SublimationParameters{}),
              1.37, 0.005);
}

TEST(OutgassingPhysics, RatesScaleWithDistanceAndStopBelowTsub) {
  const SublimationParameters p;
  const ThrustModel t;
  EXPECT_NEAR(required_production_rate(1e7, 2 * c::AU, t) / required_production_rate(1e7, c::AU, t),
              0.25, 1e-14);
  // Far enough out the absorbed flux cannot hold 144 K: no sublimation.
  EXPECT_EQ(sublimation_mass_flux(20 * c::AU, p), 0.0);
  EXPECT_GT(sublimation_mass_flux(5 * c::AU, p), 0.0);
  EXPECT_NEAR(ice_inventory(0.2, 0.4, 100.0, 1000.0, 0.5), 0.5 * 1000 * 100 * 0.2, 1e-9);
  EXPECT_EQ(ice_inventory(0.5, 0.4, 100.0, 1000.0, 0.5), 0.0);
}

TEST(OutgassingCheck, OumuamuaNominalMassNeededAndVerdict) {
  OutgassingInputs in;  // defaults: 'Oumuamua 200 x 20 x 20 m, the paper's span and physics
  in.dry_depth = 0.2;
  in.reached_depth = 0.4;
  const auto r = check_outgassing(in);
  EXPECT_NEAR(r.required_rate_1AU, 0.70, 0.005);
  EXPECT_NEAR(r.maximum_rate_1AU_projected, 1.37, 0.005);
  EXPECT_NEAR(r.maximum_rate_1AU_averaged / r.maximum_rate_1AU_projected,
              orientation_averaged_area(100, 10, 10) / (c::pi * 1000.0), 1e-12);
  // Paper: ~1.2e6 kg over the two months, a few percent of M_O.
  EXPECT_NEAR(r.required_mass_span / 1.2e6, 1.0, 0.15) << r.required_mass_span;
  EXPECT_GT(r.required_mass_fraction, 0.01);
  EXPECT_LT(r.required_mass_fraction, 0.06);
  // The observed span lies outside 1 AU: 'Oumuamua was at ~1.4 and ~2.9 AU.
  EXPECT_GT(r.distance.front(), 1.0 * c::AU);
  EXPECT_LT(r.distance.back(), 3.2 * c::AU);
  EXPECT_GT(r.distance.back(), 2.6 * c::AU);
  EXPECT_TRUE(r.rate_sufficient);
  EXPECT_NEAR(r.inventory, 0.5 * 1000 * 0.2 * r.surface_area, 1e-6 * r.inventory);
  EXPECT_NEAR(r.inventory_margin * r.break_even_ice_fraction, in.ice_mass_fraction, 1e-12);
  EXPECT_EQ(r.inventory_sufficient, r.inventory >= r.required_mass_span);
  EXPECT_NE(r.verdict.find("margin"), std::string::npos);
}

TEST(OutgassingCheck, InventoryFailsWhenFormationDriedPastThePassageDepth) {
  OutgassingInputs in;
  in.dry_depth = 0.5;
  in.reached_depth = 0.4;
  const auto r = check_outgassing(in);
  EXPECT_EQ(r.inventory, 0.0);
  EXPECT_FALSE(r.inventory_sufficient);
  EXPECT_EQ(r.verdict.rfind("insufficient", 0), 0u);
}
