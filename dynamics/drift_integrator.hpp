#pragma once
// Integration of de/dt = e_gain - e_drag - e_alfven (docs/model.md section 9) through a
// piecewise-constant ISM history with GSL odeiv2. The state is the scaled energy
// y = e / (v_d0^2/2) in time units of tau_d0, so heating contributes exactly 1 and
// tolerances are dimensionless.
#include <limits>
#include <string>
#include <vector>

#include "dynamics/drift_physics.hpp"
#include "dynamics/ism_history.hpp"

namespace tidalfrag::dynamics {

struct IntegratorSettings {
  // GSL stepper: rk8pd, rkf45, rkck, msadams (explicit) or msbdf, rk4imp, bsimp
  // (implicit, use the analytic Jacobian; for stiff inputs like n = 1e12 m^-3).
  std::string stepper = "msbdf";
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-12;  // on y = e / (v_d0^2/2)
  double initial_step = 3.15576e13;   // s (1 Myr)
  long long max_steps = 10000000;     // over the whole run
};

// Names accepted by IntegratorSettings::stepper.
const std::vector<std::string>& known_steppers();

struct DriftProblem {
  DriftBody body;
  StellarHeating heating;
  DriftEffects effects = DriftEffects::all();
  double drag_coefficient = 1.0;
  std::vector<IsmPhase> phases;
  std::vector<PhaseSegment> history;  // covers [0, age]
  double initial_speed = 0.0;          // m/s, the ejection speed
  double age = 0.0;                    // s
};

struct DriftResult {
  std::vector<double> time;   // s, the requested output times
  std::vector<double> speed;  // m/s at those times
  std::vector<int> phase;     // phase index active at each output time (-1: averaged)
  double final_speed = 0.0;
  // Terminal speed of the residence-averaged medium with the active effects.
  double reference_terminal_speed = 0.0;
  // First time after which v stays within terminal_tolerance of the reference
  // terminal speed until the end; NaN when it never settles.
  double time_to_terminal = std::numeric_limits<double>::quiet_NaN();
  long long steps = 0;
  long long restarts = 0;  // integrator restarts at phase boundaries
};

// Integrates over problem.history. Output times must lie in [0, age] (sorted here).
// Throws std::invalid_argument for bad inputs and std::runtime_error, with the time,
// speed and phase reached, when the integrator fails.
DriftResult integrate_drift(const DriftProblem& problem, const IntegratorSettings& settings,
                            std::vector<double> output_times, double terminal_tolerance = 1e-2);

// n output times spread uniformly over [0, age] (n >= 2).
std::vector<double> uniform_times(double age, int n);

}  // namespace tidalfrag::dynamics
