#include "dynamics/outgassing_check.hpp"

#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/kepler.hpp"
#include "dynamics/ellipsoid_area.hpp"
#include "dynamics/gsl_handles.hpp"

namespace tidalfrag::dynamics {

double matched_inventory_area(double cross_section, double mean_illumination, double surface_area) {
  if (!(mean_illumination > 0.0)) return surface_area;  // an unlit column: no depth to match
  return std::min(surface_area, cross_section / mean_illumination);
}

namespace {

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

namespace {

void check_inputs(const OutgassingInputs& in) {
  if (!(in.density > 0.0)) throw std::invalid_argument("outgassing: density must be > 0");
  if (!(in.span.end > in.span.start))
    throw std::invalid_argument("outgassing: the observation span must end after it starts");
  if (in.span.samples < 2) throw std::invalid_argument("outgassing: need >= 2 span samples");
  if (!(in.dry_depth >= 0.0 && in.reached_depth >= 0.0))
    throw std::invalid_argument("outgassing: front depths must be >= 0");
}

// The area an estimate uses (AreaChoice), from the body's areas in `r`.
double area_of(AreaChoice choice, const OutgassingResult& r) {
  switch (choice) {
    case AreaChoice::projected: return r.projected_area;
    case AreaChoice::orientation_averaged: return r.averaged_area;
    case AreaChoice::surface: return r.surface_area;
    case AreaChoice::matched: return r.matched_area;
  }
  return r.projected_area;
}

// Mass, areas and the rates at 1 AU: Q_req = m a_ng / (eta v_th) against the
// sublimation-limited Q_max of each area (docs/model.md section 10).
void body_and_rates_at_1AU(const OutgassingInputs& in, OutgassingResult& r) {
  r.mass = ellipsoid_mass(in.a, in.b, in.c, in.density);
  r.surface_area = ellipsoid_surface_area(in.a, in.b, in.c);  // checks a >= b >= c > 0
  r.averaged_area = 0.25 * r.surface_area;
  r.projected_area = maximum_projected_area(in.a, in.b);
  if (!(in.mean_illumination >= 0.0 && in.mean_illumination <= 1.0))
    throw std::invalid_argument("outgassing: the column's mean illumination must lie in [0, 1]");
  if (in.rate_area == AreaChoice::matched)
    throw std::invalid_argument("outgassing: the rate area cannot be 'matched' (inventory only)");
  const double AU = constants::AU;
  r.required_rate_1AU = required_production_rate(r.mass, AU, in.thrust);
  r.maximum_rate_1AU_projected = maximum_production_rate(AU, r.projected_area, in.sublimation);
  r.maximum_rate_1AU_averaged = maximum_production_rate(AU, r.averaged_area, in.sublimation);
  const double rate_area = area_of(in.rate_area, r);
  r.matched_area = matched_inventory_area(rate_area, in.mean_illumination, r.surface_area);
  r.rate_margin_1AU = maximum_production_rate(AU, rate_area, in.sublimation) / r.required_rate_1AU;
}

// Q_req(t) and Q_max(t) at the span's samples along the Kepler orbit, and the smallest margin.
void rates_along_span(const OutgassingInputs& in, const KeplerOrbit& orbit, OutgassingResult& r) {
  const double rate_area = area_of(in.rate_area, r);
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
}

// Water mass needed: the integral of Q_req(r(t)) over the span (paper: ~1.2e6 kg).
void required_mass_over_span(const OutgassingInputs& in, const KeplerOrbit& orbit, OutgassingResult& r) {
  GslIntegrationWorkspace ws(gsl_integration_workspace_alloc(1000));
  RateIntegrand integrand{&orbit, r.mass, &in.thrust};
  gsl_function f{required_rate_at, &integrand};
  double error = 0.0;
  const int status = gsl_integration_qag(&f, in.span.start, in.span.end, 0.0, 1e-10, 1000, GSL_INTEG_GAUSS61,
                                         ws.get(), &r.required_mass_span, &error);
  if (status != 0)
    throw std::runtime_error("outgassing: quadrature of Q_req over the span failed (status " +
                             std::to_string(status) + ")");
  r.required_mass_fraction = r.required_mass_span / r.mass;
}

// Ice inventories (paper, Methods "Vaporising H2O ice": ice below the formation dry
// depth that the passage heats to T_sub). in_span drops the ice above the isotherm of
// the span's start: a lower bound, since reaching T_sub is not sublimating (header).
// The chosen layer and area, each neighbour with one choice changed, the paper's count,
// and which choice flips the verdict.
void inventories(const OutgassingInputs& in, OutgassingResult& r) {
  const bool start_known = std::isfinite(in.span_start_depth);
  if (start_known && !(in.span_start_depth >= 0.0))
    throw std::invalid_argument("outgassing: the span-start front depth must be >= 0");
  if (in.inventory_layer == InventoryLayer::in_span && !start_known)
    throw std::invalid_argument(
        "outgassing: the in-span ice layer needs the front depth at the start of the observation "
        "span (thermal.h5 passage/run_000/observation_start_front_depth or "
        "outgassing.inventory.span_start_depth)");
  auto estimate = [&](InventoryLayer layer, AreaChoice ch) {
    InventoryEstimate e;
    e.layer = layer;
    e.area = ch;
    e.top = layer == InventoryLayer::in_span ? std::max(in.dry_depth, in.span_start_depth) : in.dry_depth;
    e.bottom = in.reached_depth;
    e.area_m2 = area_of(ch, r);
    e.mass = ice_inventory(e.top, e.bottom, e.area_m2, in.density, in.ice_mass_fraction);
    e.margin = e.mass / r.required_mass_span;
    e.sufficient = e.margin >= 1.0;
    return e;
  };
  const InventoryLayer other_layer =
      in.inventory_layer == InventoryLayer::in_span ? InventoryLayer::since_formation : InventoryLayer::in_span;
  const AreaChoice other_area = in.inventory_area == AreaChoice::surface ? AreaChoice::matched : AreaChoice::surface;
  const InventoryEstimate chosen = estimate(in.inventory_layer, in.inventory_area);
  r.inventory_choices.push_back(chosen);
  const bool layer_alternative = start_known;  // in_span needs the span-start depth
  if (layer_alternative) r.inventory_choices.push_back(estimate(other_layer, in.inventory_area));
  r.inventory_choices.push_back(estimate(in.inventory_layer, other_area));
  r.since_formation_surface = estimate(InventoryLayer::since_formation, AreaChoice::surface);

  r.inventory = chosen.mass;
  r.inventory_margin = chosen.margin;
  r.inventory_top = chosen.top;
  r.inventory_bottom = chosen.bottom;
  r.inventory_area_m2 = chosen.area_m2;
  const double full_ice = ice_inventory(chosen.top, chosen.bottom, chosen.area_m2, in.density, 1.0);
  r.break_even_ice_fraction =
      full_ice > 0 ? r.required_mass_span / full_ice : std::numeric_limits<double>::infinity();

  r.rate_sufficient = r.minimum_rate_margin_span >= 1.0;
  r.inventory_sufficient = chosen.sufficient;
  const bool flip_layer = layer_alternative && r.inventory_choices[1].sufficient != chosen.sufficient;
  const bool flip_area = r.inventory_choices.back().sufficient != chosen.sufficient;
  r.deciding_choice = flip_layer && flip_area ? "layer and area"
                      : flip_layer            ? "layer"
                      : flip_area             ? "area"
                      : r.since_formation_surface.sufficient != chosen.sufficient ? "both together"
                                                                                   : "none";
}

std::string describe(const InventoryEstimate& e) {
  std::ostringstream d;
  d.precision(3);
  d << choice_name(e.layer) << " layer " << e.top << "-" << e.bottom << " m over the " << choice_name(e.area)
    << " area " << e.area_m2 << " m^2";
  return d.str();
}

// One line with the deciding numbers: rates, the chosen inventory, the paper's count and
// the choice that flips the verdict.
std::string verdict_text(const OutgassingInputs& in, const OutgassingResult& r) {
  const InventoryEstimate& chosen = r.inventory_choices.front();
  std::ostringstream v;
  v.precision(3);
  v << (r.rate_sufficient && r.inventory_sufficient ? "sufficient" : "insufficient")
    << ": Q_max/Q_req = " << r.rate_margin_1AU << " at 1 AU (" << choice_name(in.rate_area)
    << " area), min " << r.minimum_rate_margin_span << " over the span"
    << (r.rate_sufficient ? "" : " [rate too low]") << "; ice " << r.inventory << " kg in the "
    << describe(chosen) << " (ice fraction " << in.ice_mass_fraction << ", column mean illumination "
    << in.mean_illumination << ") vs " << r.required_mass_span << " kg needed: margin "
    << r.inventory_margin << ", break-even ice fraction " << r.break_even_ice_fraction
    << (r.inventory_sufficient ? "" : " [inventory too small]") << "; the paper's count ("
    << describe(r.since_formation_surface) << "): " << r.since_formation_surface.mass << " kg, margin "
    << r.since_formation_surface.margin << "; the verdict ";
  if (r.deciding_choice == "none") {
    v << "holds for either layer and either area";
  } else if (r.deciding_choice == "both together") {
    v << "flips only when both the layer and the area are changed";
  } else {
    v << (r.deciding_choice == "layer and area" ? "flips with either the layer or the area alone ("
                                                : "is decided by the " + r.deciding_choice + " (");
    bool first = true;
    for (std::size_t k = 1; k < r.inventory_choices.size(); ++k) {
      const auto& e = r.inventory_choices[k];
      if (e.sufficient == chosen.sufficient) continue;
      v << (first ? "" : "; ") << describe(e) << ": margin " << e.margin;
      first = false;
    }
    v << ")";
  }
  return v.str();
}

}  // namespace

OutgassingResult check_outgassing(const OutgassingInputs& in) {
  check_inputs(in);
  OutgassingResult r;
  body_and_rates_at_1AU(in, r);
  const KeplerOrbit orbit(in.span.gravitational_parameter, in.span.perihelion_distance, in.span.eccentricity);
  rates_along_span(in, orbit, r);
  required_mass_over_span(in, orbit, r);
  inventories(in, r);
  r.verdict = verdict_text(in, r);
  return r;
}

}  // namespace tidalfrag::dynamics
