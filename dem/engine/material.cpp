#include "dem/engine/material.hpp"

#include "dem/engine/contact/damping.hpp"
#include "dem/engine/contact/pieces.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/number_format.hpp"

namespace tidalfrag::dem {
namespace {

struct FrictionValues {
  FrictionPreset preset;
  double mu_S, beta;
};
// Paper Methods: (mu_S, beta) -> friction angle phi.
constexpr FrictionValues kFriction[] = {{FrictionPreset::phi27, 0.2, 0.3},
                                        {FrictionPreset::phi32, 0.5, 0.4},
                                        {FrictionPreset::phi35, 1.0, 0.5},
                                        {FrictionPreset::phi38, 1.3, 0.7}};
struct CohesionValue {
  CohesionPreset preset;
  double c_p;
};
// Paper Methods: c_p 100/200/400 Pa -> bulk cohesive strength C 0.8/2.1/5.2 Pa at phi 35 deg.
constexpr CohesionValue kCohesion[] = {{CohesionPreset::none, 0.0},
                                       {CohesionPreset::C0_8, 100.0},
                                       {CohesionPreset::C2_1, 200.0},
                                       {CohesionPreset::C5_2, 400.0}};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

void apply_friction_preset(MaterialParameters& m, FrictionPreset preset) {
  for (const auto& p : kFriction)
    if (p.preset == preset) {
      m.mu_S = p.mu_S;
      m.beta = p.beta;
      return;
    }
  throw std::invalid_argument("friction preset " + choice_name(preset) + " has no values");
}

double cohesion_preset(CohesionPreset preset) {
  for (const auto& p : kCohesion)
    if (p.preset == preset) return p.c_p;
  throw std::invalid_argument("cohesion preset " + choice_name(preset) + " has no value");
}

double damping_coefficient(double k, double m, double eps) {
  return contact::ViscousDamping(eps).coefficient(k, m);  // the contact model's one damping law
}

double escape_speed(const ParticleArrays& p) {
  if (p.size() == 0) throw std::invalid_argument("escape_speed: no particles");
  double c[3];
  p.centre_of_mass(c);
  double extent = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    extent = std::max(extent, std::hypot(p.x[i] - c[0], p.y[i] - c[1], p.z[i] - c[2]) + p.radius[i]);
  return std::sqrt(2.0 * constants::G * p.total_mass() / extent);
}

ResolvedMaterial resolve_material(const MaterialParameters& m, const ParticleArrays& p) {
  if (p.size() == 0) throw std::invalid_argument("resolve_material: no particles");
  if (!(m.eps_N > 0.0 && m.eps_N <= 1.0) || !(m.eps_S > 0.0 && m.eps_S <= 1.0))
    throw std::invalid_argument("material: eps_N and eps_S must lie in (0, 1]");
  ResolvedMaterial r;
  r.input = m;
  const auto [rmin, rmax] = std::minmax_element(p.radius.begin(), p.radius.end());
  const auto [mmin, mmax] = std::minmax_element(p.mass.begin(), p.mass.end());
  r.smallest_radius = *rmin;
  r.largest_radius = *rmax;
  if (m.k_N > 0.0) {
    r.k_N = m.k_N;
  } else {
    if (!(m.max_overlap_fraction > 0.0) || !(m.expected_max_speed >= 0.0))
      throw std::invalid_argument(
          "material: k_N = 0 needs max_overlap_fraction > 0 and expected_max_speed >= 0 (0 = escape speed)");
    r.impact_speed = impact_speed(m, p);
    if (!(r.impact_speed > 0.0))
      throw std::invalid_argument("material: the escape speed of a massless particle set is 0; give expected_max_speed or k_N");
    const double x = m.max_overlap_fraction * r.smallest_radius;
    r.k_N = 0.5 * (*mmax) * r.impact_speed * r.impact_speed / (x * x);
  }
  r.k_S = m.k_S > 0.0 ? m.k_S : 2.0 / 7.0 * r.k_N;
  const PileExtremes pile{*mmin, *mmax, &p};
  bool known = false;
  contact::Registry::for_each([&](auto i) {
    using Law = contact::Registry::Piece<decltype(i)::value>;
    if constexpr (decltype(i)::value < contact::Registry::law_count)
      if (m.normal_law == Law::name) {
        Law::resolve(pile, r);
        known = true;
      }
  });
  if (!known)
    throw std::invalid_argument("material: unknown normal_law '" + m.normal_law + "'; allowed: " +
                                join(normal_law_names()));
  return r;
}

std::vector<std::string> normal_law_names() {
  std::vector<std::string> names;
  contact::Registry::for_each([&](auto i) {
    if constexpr (decltype(i)::value < contact::Registry::law_count)
      names.emplace_back(contact::Registry::Piece<decltype(i)::value>::name);
  });
  return names;
}

double impact_speed(const MaterialParameters& m, const ParticleArrays& p) {
  return m.expected_max_speed > 0.0 ? m.expected_max_speed : escape_speed(p);
}

namespace {
// The key that set k_N, and so every constant derived from it.
std::string stiffness_key(const MaterialParameters& m) {
  if (m.k_N > 0.0) return "k_N";
  return m.expected_max_speed > 0.0 ? "expected_max_speed" : "max_overlap_fraction";
}
}  // namespace

std::optional<MaterialFault> material_fault(const ResolvedMaterial& r) {
  const auto bad = [](double v) { return !(std::isfinite(v) && v > 0.0); };
  const struct {
    const char* what;
    double value;
  } derived[] = {{"k_N", r.k_N}, {"k_S", r.k_S}, {"contact time", r.contact_time}};
  for (const auto& d : derived) {
    if (!bad(d.value)) continue;
    const std::string key = std::string(d.what) == "k_S" && r.input.k_S > 0.0 ? "k_S" : stiffness_key(r.input);
    return MaterialFault{key, std::string("gives a derived ") + d.what + " of " + readable_number(d.value) +
                                  " on this pile (k_N " + readable_number(r.k_N) + " N/m, contact time " +
                                  readable_number(r.contact_time) +
                                  " s); allowed: values that make k_N, k_S and the contact time finite and > 0"};
  }
  return std::nullopt;
}

}  // namespace tidalfrag::dem
