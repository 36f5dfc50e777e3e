#pragma once
// Energy budget of an ISO's random motion relative to the local standard of rest
// (paper, Methods "Motion relative to the LSR"; docs/model.md section 9). Energy per
// unit mass e = v^2/2 obeys de/dt = e_gain - e_drag - e_alfven. All SI.
#include <string>
#include <vector>

#include "core/effect_set.hpp"

namespace tidalfrag::dynamics {

// The mechanisms that act: the scene's `drift.effects` (docs/scene_dynamics.md).
enum class DriftEffect { galactic_heating, gas_drag, alfven_wing };

}  // namespace tidalfrag::dynamics

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dynamics::DriftEffect> {
  using E = dynamics::DriftEffect;
  static constexpr std::pair<E, const char*> entries[] = {
      {E::galactic_heating, "galactic_heating"}, {E::gas_drag, "gas_drag"}, {E::alfven_wing, "alfven_wing"}};
};

namespace tidalfrag::dynamics {

using DriftEffects = EffectSet<DriftEffect>;

// A prolate body with semi-axes a >= c (the paper's a and c; M = pi rho a c^2).
struct DriftBody {
  double semi_major_axis = 100.0;  // a, m
  double semi_minor_axis = 10.0;   // c, m
  double density = 1000.0;         // rho, kg/m^3
  // The paper's normalisation M = pi rho a c^2 (not 4/3 pi a b c), kept so the
  // closed forms are the paper's.
  double mass() const;
};

// Throws std::invalid_argument naming the offending value (negative size, c > a, ...).
void validate(const DriftBody& body, const std::string& where);

// One component of the interstellar medium.
struct IsmPhase {
  std::string name = "phase";
  double number_density = 1e6;     // n_ISM, m^-3
  double magnetic_field = 1e-9;    // B, T
  double alfven_speed = 1e3;       // v_A, m/s
  double residence_fraction = 1.0; // share of the ISO's time spent in this phase
};

// Stellar velocity dispersion and its growth (Holmberg et al. 2007):
// v_d(tau) = v_d0 (tau / tau_d0)^(1/2).
struct StellarHeating {
  double dispersion_speed = 1e4;  // v_d0, m/s
  double heating_time = 3.15576e16;  // tau_d0, s (1 Gyr)
  // e_gain = (1/2) d v_d^2/dtau = v_d0^2 / (2 tau_d0), J/kg/s.
  double energy_gain_rate() const;
  double dispersion_at(double age) const;
};

// Coefficients of the rate laws, fixed for one body in one phase:
// e_drag = drag_coefficient * v^3, e_alfven = alfven_coefficient * v^2.
struct DissipationCoefficients {
  double drag = 0.0;    // C_D n m_p / (c rho), 1/m
  double alfven = 0.0;  // P / (M v^2) = a B^2 / (mu_0 v_A pi rho c^2), 1/s
};

// Gas drag: e_drag = C_D n m_p v^3 (pi a c) / (pi a c^2 rho) (the paper's e_diss).
double gas_drag_coefficient(const DriftBody& body, double number_density, double drag_coefficient);
// Alfven wing (Drell et al. 1965): P = a^2 v^2 B^2 / (mu_0 v_A), e_alfven = P / M.
double alfven_wing_coefficient(const DriftBody& body, double magnetic_field, double alfven_speed);
DissipationCoefficients dissipation_coefficients(const DriftBody& body, const IsmPhase& phase,
                                                 double drag_coefficient,
                                                 const DriftEffects& effects);
// Residence-weighted mean of the coefficients (both are linear in n and B^2/v_A).
DissipationCoefficients averaged_coefficients(const DriftBody& body,
                                              const std::vector<IsmPhase>& phases,
                                              double drag_coefficient,
                                              const DriftEffects& effects);

// Terminal speed when gas drag alone balances heating:
// v = (rho c e_gain / (C_D n m_p))^(1/3).
double gas_drag_terminal_speed(const DriftBody& body, double number_density,
                               double drag_coefficient, const StellarHeating& heating);
// Terminal speed when the Alfven wing alone balances heating:
// v = v_d0 (pi c^2 rho mu_0 v_A / (2 a tau_d0 B^2))^(1/2).
double alfven_terminal_speed(const DriftBody& body, double magnetic_field, double alfven_speed,
                             const StellarHeating& heating);
// Terminal speed with both losses: the positive root of
// drag v^3 + alfven v^2 = e_gain (unique, the left side is increasing).
// Infinite when nothing dissipates.
double combined_terminal_speed(const DissipationCoefficients& k, double energy_gain_rate);

}  // namespace tidalfrag::dynamics
