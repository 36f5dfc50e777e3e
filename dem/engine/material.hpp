#pragma once
// Soft-sphere contact material (docs/model.md section 4; paper Methods "Soft-sphere discrete
// element model"; Schwartz et al. 2012, Zhang et al. 2017, 2018).
#include <optional>
#include <string>
#include <vector>

#include "core/choice.hpp"
#include "dem/engine/particles.hpp"

namespace tidalfrag::dem {

struct MaterialParameters {
  // Normal stiffness (N/m). 0 = derive it from max_overlap_fraction and
  // expected_max_speed (see resolve_material).
  double k_N = 0.0;
  // Tangential stiffness (N/m). 0 = (2/7) k_N, which makes the normal and tangential
  // oscillation frequencies equal (paper Methods).
  double k_S = 0.0;
  double max_overlap_fraction = 0.01;  // of the smallest radius (paper: 1%)
  // m/s, the fastest expected collision speed; 0 = the escape speed of the whole
  // particle set, sqrt(2 G M / R) (impacts inside a self-gravitating pile and between
  // its tidal fragments happen at about that speed). That choice is scale-free: for
  // bodies of one density, k_N grows as R^3 and the contact time stays the same.
  double expected_max_speed = 0.0;
  double eps_N = 0.55;                 // normal restitution (paper, Chau et al. 2002)
  double eps_S = 0.55;                 // tangential restitution; also rolling/twisting dashpots
  double mu_S = 1.0;                   // static friction (phi35 preset)
  double mu_R = 1.05;                  // rolling friction (paper, Jiang et al. 2015)
  double mu_T = 1.3;                   // twisting friction (paper)
  double beta = 0.5;                   // shape parameter (phi35 preset)
  double cohesion = 0.0;               // interparticle tensile strength c_p (Pa)
  // The normal contact law, one of normal_law_names(): "linear" (spring-dashpot, k_N)
  // or "hertz" (Hertz with its dashpot, E* derived by the rule that sets k_N).
  std::string normal_law = "linear";
  // Effective modulus E* (Pa) of the Hertz law. 0 = derive it by the rule that sets
  // k_N (dem/engine/contact/hertz.hpp).
  double effective_modulus = 0.0;
};

// The normal laws the engine knows (dem/engine/contact/pieces.hpp), by name.
std::vector<std::string> normal_law_names();

// Friction-angle presets (paper Methods, material.preset): (mu_S, beta) -> friction angle.
//   phi27 (0.2, 0.3), phi32 (0.5, 0.4), phi35 (1.0, 0.5), phi38 (1.3, 0.7).
enum class FrictionPreset { phi27, phi32, phi35, phi38 };
// Sets mu_S and beta.
void apply_friction_preset(MaterialParameters& m, FrictionPreset preset);
// Cohesion presets (paper Methods, at phi = 35 deg, cohesion_preset): bulk strength C -> c_p.
//   none 0, C0.8 100 Pa, C2.1 200 Pa, C5.2 400 Pa.
enum class CohesionPreset { none, C0_8, C2_1, C5_2 };
double cohesion_preset(CohesionPreset preset);  // c_p, Pa

// Damping coefficient of a spring k on an effective mass m for restitution eps
// (docs/model.md section 4): 2 |ln eps| sqrt(k m / (pi^2 + ln^2 eps)). eps = 1 gives 0.
double damping_coefficient(double k, double m, double eps);

// The material with every derived constant filled in for a given particle set.
struct ResolvedMaterial {
  MaterialParameters input;
  double k_N = 0.0;             // N/m
  double k_S = 0.0;             // N/m
  double contact_time = 0.0;    // s, damped half period of the softest-loaded pair
  double smallest_radius = 0.0; // m
  double largest_radius = 0.0;  // m
  double impact_speed = 0.0;    // m/s, the speed k_N (or E*) was derived for (0 when k_N is given, linear law)
  double effective_modulus = 0.0;  // Pa, E* of the Hertz law (0 under the linear law)
};

// What a normal law resolves its constants and contact time from: the pile's lightest
// and heaviest spheres (ResolvedMaterial holds the smallest and largest radius).
struct PileExtremes {
  double smallest_mass = 0.0, largest_mass = 0.0;  // kg
  const ParticleArrays* particles = nullptr;
};

// The collision speed a derived stiffness is sized for: expected_max_speed, or when that
// is 0 the escape speed of the pile.
double impact_speed(const MaterialParameters& m, const ParticleArrays& p);

// Escape speed from the surface of a particle set: sqrt(2 G M / R), R the largest
// distance of a sphere's far side from the centre of mass.
double escape_speed(const ParticleArrays& p);

// k_N (when 0): the two heaviest particles meeting at expected_max_speed (or, when that
// is 0, at escape_speed(p)) overlap by
// max_overlap_fraction of the smallest radius, (1/2) mu v^2 = (1/2) k_N x^2 with
// mu = m_max/2. The contact time is the normal law's (dem/engine/contact/normal.hpp,
// hertz.hpp): under the linear law that of the lightest pair (mu = m_min/2),
// pi / sqrt(k_N/mu - (c/(2 mu))^2). Throws std::invalid_argument for an empty set or an
// unknown normal law.
ResolvedMaterial resolve_material(const MaterialParameters& m, const ParticleArrays& p);

// A derived constant of `r` that is not a finite number > 0 (k_N = inf from
// expected_max_speed = 1e300 m/s, then a NaN contact time and step), with the key of
// the material section that set it ("expected_max_speed", or "k_N" when given, else
// "max_overlap_fraction"); nullopt when all are fine. Stages refuse such a material
// before they start (exit 2 at that key), so no run steps with a NaN time step.
struct MaterialFault {
  std::string key;
  std::string message;
};
std::optional<MaterialFault> material_fault(const ResolvedMaterial& r);

}  // namespace tidalfrag::dem

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dem::FrictionPreset> {
  using F = dem::FrictionPreset;
  static constexpr std::pair<F, const char*> entries[] = {
      {F::phi27, "phi27"}, {F::phi32, "phi32"}, {F::phi35, "phi35"}, {F::phi38, "phi38"}};
};

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dem::CohesionPreset> {
  using C = dem::CohesionPreset;
  static constexpr std::pair<C, const char*> entries[] = {
      {C::none, "none"}, {C::C0_8, "C0.8"}, {C::C2_1, "C2.1"}, {C::C5_2, "C5.2"}};
};
