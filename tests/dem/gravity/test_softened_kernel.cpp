// The pair kernel (dem/engine/gravity/softened_kernel.hpp): exact Newton beyond contact,
// bounded, C1 and energy-consistent inside it.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/engine/gravity/softened_kernel.hpp"

namespace tidalfrag::dem {
namespace {

// |a| / (G m) at distance r for contact distance s.
double force_magnitude(double r, double s) { return kernel::force_factor(r * r, s) * r; }
double potential(double r, double s) { return -kernel::potential_factor(r * r, s); }

TEST(SoftenedKernel, ExactInverseSquareBeyondContact) {
  const double s = 0.7;
  for (double r : {0.7, 0.70001, 1.0, 3.5, 250.0}) {
    EXPECT_NEAR(force_magnitude(r, s) * r * r, 1.0, 1e-14) << "r = " << r;
    EXPECT_NEAR(potential(r, s) * r, -1.0, 1e-14) << "r = " << r;
  }
}

TEST(SoftenedKernel, FiniteAndBoundedInsideContact) {
  const double s = 2.0;
  EXPECT_EQ(force_magnitude(0.0, s), 0.0);
  EXPECT_TRUE(std::isfinite(kernel::force_factor(0.0, s)));
  EXPECT_TRUE(std::isfinite(kernel::potential_factor(0.0, s)));
  double peak = 0.0;
  for (int k = 0; k <= 10000; ++k) peak = std::max(peak, force_magnitude(s * k / 10000.0, s));
  // Peak of u (5/2 - 3/2 u^2) at u^2 = 5/9: (5/3) sqrt(5/9) = 1.2423 in units of 1/s^2.
  EXPECT_NEAR(peak * s * s, 5.0 / 3.0 * std::sqrt(5.0 / 9.0), 1e-6);
  EXPECT_NEAR(potential(0.0, s) * s, -15.0 / 8.0, 1e-15);
}

TEST(SoftenedKernel, ContinuousWithContinuousDerivativeAtContact) {
  const double s = 1.3, h = 1e-7;
  const double inside = force_magnitude(s * (1.0 - 1e-12), s);
  const double outside = force_magnitude(s * (1.0 + 1e-12), s);
  EXPECT_NEAR(inside, outside, 1e-10 * outside);
  const double slope_in = (force_magnitude(s - h, s) - force_magnitude(s - 2 * h, s)) / h;
  const double slope_out = (force_magnitude(s + 2 * h, s) - force_magnitude(s + h, s)) / h;
  EXPECT_NEAR(slope_in, -2.0 / (s * s * s), 1e-5 / (s * s * s));
  EXPECT_NEAR(slope_out, -2.0 / (s * s * s), 1e-5 / (s * s * s));
  EXPECT_NEAR(potential(s * (1.0 - 1e-12), s), potential(s * (1.0 + 1e-12), s), 1e-10);
}

TEST(SoftenedKernel, ForceIsMinusPotentialGradient) {
  const double s = 0.9, h = 1e-6;
  for (double r : {0.05, 0.3, 0.6, 0.89, 0.95, 2.0}) {
    const double dphi_dr = (potential(r + h, s) - potential(r - h, s)) / (2 * h);
    // Attractive: the radial acceleration -dphi/dr is minus the magnitude.
    EXPECT_NEAR(-dphi_dr, -force_magnitude(r, s), 1e-7 * force_magnitude(r, s) + 1e-12)
        << "r = " << r;
  }
}

}  // namespace
}  // namespace tidalfrag::dem
