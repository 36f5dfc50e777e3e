#include "dynamics/outgassing_check.hpp"

#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "core/kepler.hpp"
#include "dynamics/ellipsoid_area.hpp"

namespace tidalfrag::dynamics {

AreaChoice area_choice_from_string(const std::string& name) {
  if (name == "projected") return AreaChoice::projected;
  if (name == "orientation_averaged") return AreaChoice::orientation_averaged;
  if (name == "surface") return AreaChoice::surface;
  throw std::invalid_argument("unknown area '" + name +
                              "'; allowed: projected, orientation_averaged, surface");
}

std::string to_string(AreaChoice choice) {
  switch (choice) {
    case AreaChoice::projected: return "projected";
    case AreaChoice::orientation_averaged: return "orientation_averaged";
    case AreaChoice::surface: return "surface";
  }
  return "?";
}

namespace {

struct WorkspaceDeleter {
  void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
};

struct RateIntegrand {
  const KeplerOrbit* orbit;
  double mass;
  const ThrustModel* thrust;
};

double required_rate_at(double t, void* params) {
  const auto* p = static_cast<const RateIntegrand*>(params);
  return required_production_rate(p->mass, p->orbit->distance_at(t), *p->thrust);
}

}  // namespace

OutgassingResult check_outgassing(const OutgassingInputs& in) {
  if (!(in.density > 0.0)) throw std::invalid_argument("outgassing: density must be > 0");
  if (!(in.span.end > in.span.start))
    throw std::invalid_argument("outgassing: the observation span must end after it starts");
  if (in.span.samples < 2) throw std::invalid_argument("outgassing: need >= 2 span samples");
  if (!(in.dry_depth >= 0.0 && in.reached_depth >= 0.0))
    throw std::invalid_argument("outgassing: front depths must be >= 0");
  OutgassingResult r;
  r.mass = ellipsoid_mass(in.a, in.b, in.c, in.density);
  r.surface_area = ellipsoid_surface_area(in.a, in.b, in.c);  // checks a >= b >= c > 0
  r.averaged_area = 0.25 * r.surface_area;
  r.projected_area = maximum_projected_area(in.a, in.b);
  auto area = [&](AreaChoice ch) {
    switch (ch) {
      case AreaChoice::projected: return r.projected_area;
      case AreaChoice::orientation_averaged: return r.averaged_area;
      case AreaChoice::surface: return r.surface_area;
    }
    return r.projected_area;
  };

  const double AU = 1.495978707e11;
  r.required_rate_1AU = required_production_rate(r.mass, AU, in.thrust);
  r.maximum_rate_1AU_projected = maximum_production_rate(AU, r.projected_area, in.sublimation);
  r.maximum_rate_1AU_averaged = maximum_production_rate(AU, r.averaged_area, in.sublimation);
  const double rate_area = area(in.rate_area);
  r.rate_margin_1AU = maximum_production_rate(AU, rate_area, in.sublimation) / r.required_rate_1AU;

  const KeplerOrbit orbit(in.span.gravitational_parameter, in.span.perihelion_distance,
                          in.span.eccentricity);
  r.minimum_rate_margin_span = std::numeric_limits<double>::infinity();
  for (int i = 0; i < in.span.samples; ++i) {
    const double t = in.span.start + (in.span.end - in.span.start) * i / (in.span.samples - 1);
    const double d = orbit.distance_at(t);
    const double q_req = required_production_rate(r.mass, d, in.thrust);
    const double q_max = maximum_production_rate(d, rate_area, in.sublimation);
    r.time.push_back(t);
    r.distance.push_back(d);
    r.required_rate.push_back(q_req);
    r.maximum_rate.push_back(q_max);
    r.minimum_rate_margin_span = std::min(r.minimum_rate_margin_span, q_max / q_req);
  }

  // Water mass needed: the integral of Q_req(r(t)) over the span (paper: ~1.2e6 kg).
  std::unique_ptr<gsl_integration_workspace, WorkspaceDeleter> ws(
      gsl_integration_workspace_alloc(1000));
  RateIntegrand integrand{&orbit, r.mass, &in.thrust};
  gsl_function f{required_rate_at, &integrand};
  double error = 0.0;
  const int status = gsl_integration_qag(&f, in.span.start, in.span.end, 0.0, 1e-10, 1000,
                                         GSL_INTEG_GAUSS61, ws.get(), &r.required_mass_span, &error);
  if (status != 0)
    throw std::runtime_error("outgassing: quadrature of Q_req over the span failed (status " +
                             std::to_string(status) + ")");
  r.required_mass_fraction = r.required_mass_span / r.mass;

  const double inv_area = area(in.inventory_area);
  r.inventory = ice_inventory(in.dry_depth, in.reached_depth, inv_area, in.density,
                              in.ice_mass_fraction);
  r.inventory_margin = r.inventory / r.required_mass_span;
  const double full_ice = ice_inventory(in.dry_depth, in.reached_depth, inv_area, in.density, 1.0);
  r.break_even_ice_fraction =
      full_ice > 0 ? r.required_mass_span / full_ice : std::numeric_limits<double>::infinity();

  r.rate_sufficient = r.minimum_rate_margin_span >= 1.0;
  r.inventory_sufficient = r.inventory_margin >= 1.0;
  std::ostringstream v;
  v.precision(3);
  v << (r.rate_sufficient && r.inventory_sufficient ? "sufficient" : "insufficient")
    << ": Q_max/Q_req = " << r.rate_margin_1AU << " at 1 AU (" << to_string(in.rate_area)
    << " area), min " << r.minimum_rate_margin_span << " over the span"
    << (r.rate_sufficient ? "" : " [rate too low]") << "; ice " << r.inventory << " kg between "
    << in.dry_depth << " and " << in.reached_depth << " m over the " << to_string(in.inventory_area)
    << " area (ice fraction " << in.ice_mass_fraction << ") vs " << r.required_mass_span
    << " kg needed: margin " << r.inventory_margin << ", break-even ice fraction "
    << r.break_even_ice_fraction << (r.inventory_sufficient ? "" : " [inventory too small]");
  r.verdict = v.str();
  return r;
}

}  // namespace tidalfrag::dynamics
