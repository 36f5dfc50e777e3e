#include "dynamics/drift_integrator.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "dynamics/gsl_handles.hpp"

namespace tidalfrag::dynamics {

namespace {

// Scaled rates for one phase: dy/dtau = heat - drag y^(3/2) - alfven y.
struct ScaledRates {
  double heat = 1.0;
  double drag = 0.0;    // 2 tau_d0 v_d0 k_drag
  double alfven = 0.0;  // 2 tau_d0 k_alfven
};

ScaledRates scale(const DissipationCoefficients& k, const StellarHeating& h, bool heating) {
  ScaledRates r;
  r.heat = heating ? 1.0 : 0.0;
  r.drag = 2.0 * h.heating_time * h.dispersion_speed * k.drag;
  r.alfven = 2.0 * h.heating_time * k.alfven;
  return r;
}

// e >= 0 by construction: a trial state that overshoots below zero is evaluated at
// zero, where the rate is the (non-negative) heating alone.
int drift_rhs(double, const double y[], double dydt[], void* params) {
  const auto* r = static_cast<const ScaledRates*>(params);
  const double e = std::max(y[0], 0.0);
  dydt[0] = r->heat - r->drag * e * std::sqrt(e) - r->alfven * e;
  return GSL_SUCCESS;
}

int drift_jacobian(double, const double y[], double* dfdy, double dfdt[], void* params) {
  const auto* r = static_cast<const ScaledRates*>(params);
  const double e = std::max(y[0], 0.0);
  dfdy[0] = -1.5 * r->drag * std::sqrt(e) - r->alfven;
  dfdt[0] = 0.0;
  return GSL_SUCCESS;
}

const gsl_odeiv2_step_type* stepper_type(const std::string& name) {
  if (name == "rk8pd") return gsl_odeiv2_step_rk8pd;
  if (name == "rkf45") return gsl_odeiv2_step_rkf45;
  if (name == "rkck") return gsl_odeiv2_step_rkck;
  if (name == "msadams") return gsl_odeiv2_step_msadams;
  if (name == "msbdf") return gsl_odeiv2_step_msbdf;
  if (name == "rk4imp") return gsl_odeiv2_step_rk4imp;
  if (name == "bsimp") return gsl_odeiv2_step_bsimp;
  std::string allowed;
  for (const auto& n : known_steppers()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown GSL stepper '" + name + "'; allowed: " + allowed);
}

}  // namespace

const std::vector<std::string>& known_steppers() {
  static const std::vector<std::string> names{"msbdf", "rk8pd", "rkf45", "rkck",
                                              "msadams", "rk4imp", "bsimp"};
  return names;
}

std::vector<double> uniform_times(double age, int n) {
  if (n < 2) throw std::invalid_argument("uniform_times: need at least 2 output points");
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = age * static_cast<double>(i) / (n - 1);
  t.back() = age;
  return t;
}

DriftResult integrate_drift(const DriftProblem& problem, const IntegratorSettings& settings,
                            std::vector<double> output_times, double terminal_tolerance) {
  validate(problem.body, "drift body");
  if (!(problem.age > 0.0) || !std::isfinite(problem.age)) {
    std::ostringstream s;
    s << "drift: age = " << problem.age << " s; allowed: finite age > 0";
    throw std::invalid_argument(s.str());
  }
  if (!(problem.initial_speed >= 0.0) || !std::isfinite(problem.initial_speed))
    throw std::invalid_argument("drift: initial speed must be finite and >= 0");
  if (!(settings.relative_tolerance > 0.0) || !(settings.absolute_tolerance > 0.0))
    throw std::invalid_argument("drift: integrator tolerances must be > 0");
  if (problem.history.empty() || problem.history.front().start != 0.0 ||
      std::abs(problem.history.back().end - problem.age) > 1e-12 * problem.age)
    throw std::invalid_argument("drift: the ISM history must cover [0, age]");
  const auto* type = stepper_type(settings.stepper);

  const StellarHeating& heat = problem.heating;
  const double tau = heat.heating_time;
  const double v_scale = heat.dispersion_speed;

  // Rates per phase, and for the averaged medium (index -1 -> last slot).
  std::vector<ScaledRates> rates;
  for (const auto& p : problem.phases)
    rates.push_back(scale(dissipation_coefficients(problem.body, p, problem.drag_coefficient,
                                                   problem.effects),
                          heat, problem.effects.has(DriftEffect::galactic_heating)));
  const auto mean = averaged_coefficients(problem.body, problem.phases, problem.drag_coefficient,
                                          problem.effects);
  rates.push_back(scale(mean, heat, problem.effects.has(DriftEffect::galactic_heating)));
  auto rates_of = [&](int phase) -> ScaledRates* {
    return phase < 0 ? &rates.back() : &rates.at(static_cast<std::size_t>(phase));
  };

  DriftResult result;
  result.reference_terminal_speed = combined_terminal_speed(
      mean, problem.effects.has(DriftEffect::galactic_heating) ? heat.energy_gain_rate() : 0.0);
  const double v_ref = result.reference_terminal_speed;
  const bool band_defined = std::isfinite(v_ref) && v_ref > 0.0;
  auto in_band = [&](double v) { return std::abs(v - v_ref) <= terminal_tolerance * v_ref; };

  std::sort(output_times.begin(), output_times.end());
  for (double t : output_times)
    if (t < 0.0 || t > problem.age * (1.0 + 1e-12))
      throw std::invalid_argument("drift: output times must lie in [0, age]");

  gsl_odeiv2_system system{drift_rhs, drift_jacobian, 1, rates_of(problem.history[0].phase)};
  const double h0 = std::min(settings.initial_step / tau, problem.age / tau);
  GslOdeDriver driver(gsl_odeiv2_driver_alloc_y_new(
      &system, type, h0, settings.absolute_tolerance, settings.relative_tolerance));
  if (!driver) throw std::runtime_error("drift: could not allocate the GSL driver");

  double y = std::pow(problem.initial_speed / v_scale, 2);  // e / (v_d0^2/2)
  double t = 0.0;  // scaled time
  double h = h0;
  auto speed = [&](double yy) { return v_scale * std::sqrt(std::max(yy, 0.0)); };

  double entry_time = 0.0;
  bool inside = band_defined && in_band(speed(y));
  std::size_t next_output = 0;
  auto record_outputs = [&](int phase) {
    while (next_output < output_times.size() && output_times[next_output] <= t * tau * (1 + 1e-14)) {
      result.time.push_back(output_times[next_output]);
      result.speed.push_back(speed(y));
      result.phase.push_back(phase);
      ++next_output;
    }
  };
  record_outputs(problem.history[0].phase);

  for (std::size_t s = 0; s < problem.history.size(); ++s) {
    const auto& seg = problem.history[s];
    system.params = rates_of(seg.phase);
    if (s > 0) {
      // The rates jump here: restart so multistep history is not carried across.
      gsl_odeiv2_driver_reset(driver.get());
      ++result.restarts;
    }
    const double seg_end = seg.end / tau;
    while (t < seg_end) {
      double target = seg_end;
      if (next_output < output_times.size())
        target = std::min(target, std::max(output_times[next_output] / tau, t));
      while (t < target) {
        const double t_before = t, v_before = speed(y);
        const int status = gsl_odeiv2_evolve_apply(driver->e, driver->c, driver->s, &system, &t,
                                                   target, &h, &y);
        if (status != GSL_SUCCESS) {
          std::ostringstream msg;
          msg << "drift: GSL stepper '" << settings.stepper << "' failed (" << gsl_strerror(status)
              << ") at t = " << t * tau / 3.15576e16 << " Gyr, v = " << speed(y)
              << " m/s in phase "
              << (seg.phase < 0 ? std::string("averaged") : problem.phases[seg.phase].name)
              << "; try stepper msbdf or looser tolerances (rel " << settings.relative_tolerance
              << ", abs " << settings.absolute_tolerance << ")";
          throw std::runtime_error(msg.str());
        }
        if (y < 0.0) {
          // Keep e >= 0 (stop safely at v -> 0); restart from the clamped state.
          y = 0.0;
          gsl_odeiv2_driver_reset(driver.get());
        }
        if (++result.steps > settings.max_steps) {
          std::ostringstream msg;
          msg << "drift: more than max_steps = " << settings.max_steps << " steps by t = "
              << t * tau / 3.15576e16 << " Gyr (v = " << speed(y)
              << " m/s); raise drift.integrator.max_steps or use stepper msbdf";
          throw std::runtime_error(msg.str());
        }
        if (band_defined) {
          const double v_after = speed(y);
          const bool now_inside = in_band(v_after);
          if (now_inside && !inside) {
            // Entry point by linear interpolation of v across the step.
            const double edge = v_ref * (v_before < v_ref ? 1.0 - terminal_tolerance
                                                           : 1.0 + terminal_tolerance);
            const double dv = v_after - v_before;
            const double w = dv != 0.0 ? std::clamp((edge - v_before) / dv, 0.0, 1.0) : 1.0;
            entry_time = (t_before + w * (t - t_before)) * tau;
          }
          inside = now_inside;
        }
      }
      record_outputs(seg.phase);
    }
  }
  while (next_output < output_times.size()) {  // times within rounding of the end
    result.time.push_back(output_times[next_output++]);
    result.speed.push_back(speed(y));
    result.phase.push_back(problem.history.back().phase);
  }
  result.final_speed = speed(y);
  if (band_defined && inside) result.time_to_terminal = entry_time;
  return result;
}

}  // namespace tidalfrag::dynamics
