// Exact ellipsoid surface area (Legendre form) against closed forms and quadrature.
#include <gtest/gtest.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "core/constants.hpp"
#include "dynamics/ellipsoid_area.hpp"

using namespace tidalfrag::dynamics;
constexpr double pi = tidalfrag::constants::pi;

namespace {
struct TableDeleter {
  void operator()(gsl_integration_glfixed_table* t) const { gsl_integration_glfixed_table_free(t); }
};

// Gauss-Legendre double integral of f(theta, phi) over the sphere of directions.
template <class F>
double sphere_integral(F f, int n = 1600) {
  std::unique_ptr<gsl_integration_glfixed_table, TableDeleter> t(gsl_integration_glfixed_table_alloc(n));
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    double th, wth;
    gsl_integration_glfixed_point(0.0, pi, i, &th, &wth, t.get());
    for (int j = 0; j < n; ++j) {
      double ph, wph;
      gsl_integration_glfixed_point(0.0, 2 * pi, j, &ph, &wph, t.get());
      total += wth * wph * f(th, ph);
    }
  }
  return total;
}

// |r_theta x r_phi| for r = (a sin th cos ph, b sin th sin ph, c cos th).
double surface_by_quadrature(double a, double b, double c) {
  return sphere_integral([&](double th, double ph) {
    const double st = std::sin(th), ct = std::cos(th), sp = std::sin(ph), cp = std::cos(ph);
    const double nx = b * c * st * st * cp, ny = a * c * st * st * sp, nz = a * b * st * ct;
    return std::sqrt(nx * nx + ny * ny + nz * nz);
  });
}
}  // namespace

TEST(EllipsoidArea, SphereProlateAndOblateClosedForms) {
  EXPECT_NEAR(ellipsoid_surface_area(3.0, 3.0, 3.0), 4 * pi * 9.0, 1e-12);
  // Prolate a > b = c: 2 pi b^2 (1 + a/(b e) asin e).
  const double a = 100.0, b = 10.0, e = std::sqrt(1 - b * b / (a * a));
  const double prolate = 2 * pi * b * b * (1 + a / (b * e) * std::asin(e));
  EXPECT_NEAR(ellipsoid_surface_area(a, b, b) / prolate, 1.0, 1e-13);
  // Oblate a = b > c: 2 pi a^2 (1 + (1 - e^2)/e atanh e).
  const double eo = std::sqrt(1 - 0.25);
  const double oblate = 2 * pi * 4.0 * (1 + (1 - eo * eo) / eo * std::atanh(eo));
  EXPECT_NEAR(ellipsoid_surface_area(2.0, 2.0, 1.0) / oblate, 1.0, 1e-13);
  // Continuous into the limits.
  EXPECT_NEAR(ellipsoid_surface_area(2.0, 2.0 - 1e-9, 1.0) / oblate, 1.0, 1e-7);
  EXPECT_NEAR(ellipsoid_surface_area(a, b + 1e-9, b) / prolate, 1.0, 1e-9);
}

TEST(EllipsoidArea, TriaxialMatchesQuadrature) {
  for (auto [a, b, c] : {std::tuple{100.0, 35.0, 10.0}, std::tuple{5.0, 4.0, 3.0},
                         std::tuple{200.0, 20.0, 2.0}}) {
    EXPECT_NEAR(ellipsoid_surface_area(a, b, c) / surface_by_quadrature(a, b, c), 1.0, 1e-8)
        << a << " " << b << " " << c;
  }
}

TEST(EllipsoidArea, QuarterSurfaceIsOrientationAveragedProjection) {
  // Cauchy: mean over directions u of the projected area pi abc |A^-1 u| is S/4.
  const double a = 100.0, b = 30.0, c = 10.0;
  const double mean = sphere_integral([&](double th, double ph) {
    const double ux = std::sin(th) * std::cos(ph), uy = std::sin(th) * std::sin(ph), uz = std::cos(th);
    const double proj = pi * a * b * c * std::sqrt(ux * ux / (a * a) + uy * uy / (b * b) + uz * uz / (c * c));
    return proj * std::sin(th);
  }) / (4 * pi);
  EXPECT_NEAR(orientation_averaged_area(a, b, c) / mean, 1.0, 1e-8);
  EXPECT_NEAR(maximum_projected_area(a, b), pi * a * b, 1e-12);
}

TEST(EllipsoidArea, RejectsUnorderedOrNonPositiveAxes) {
  EXPECT_THROW(ellipsoid_surface_area(1.0, 2.0, 0.5), std::invalid_argument);
  EXPECT_THROW(ellipsoid_surface_area(2.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(ellipsoid_surface_area(2.0, 1.0, -1.0), std::invalid_argument);
}
