#pragma once
// The DEM effects of the aggregate and flyby stages (`effects:`, docs/scene_dem.md): the
// engine's five (SimulationOptions::effects; the optional contact pieces of
// dem/engine/contact/pieces.hpp name theirs) and the flyby's own three. The table is the
// only place their spelling lives; its order is the order of the names everywhere.
#include "core/effect_set.hpp"

namespace tidalfrag::dem {

enum class DemEffect {
  self_gravity,
  friction,
  rolling,
  twisting,
  cohesion,
  stellar_tide,  // flyby only (dem/flyby/tidal_field.hpp)
  sintering,     // flyby only
  planet,        // flyby only (dem/flyby/fragments.hpp, PlanetPotential)
};

}  // namespace tidalfrag::dem

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dem::DemEffect> {
  using E = tidalfrag::dem::DemEffect;
  static constexpr std::pair<E, const char*> entries[] = {
      {E::self_gravity, "self_gravity"}, {E::friction, "friction"},         {E::rolling, "rolling"},
      {E::twisting, "twisting"},         {E::cohesion, "cohesion"},         {E::stellar_tide, "stellar_tide"},
      {E::sintering, "sintering"},       {E::planet, "planet"}};
};

namespace tidalfrag::dem {

using DemEffects = EffectSet<DemEffect>;

// The effects the engine knows: self_gravity, friction, rolling, twisting, cohesion.
inline DemEffects engine_effects() {
  return {DemEffect::self_gravity, DemEffect::friction, DemEffect::rolling, DemEffect::twisting,
          DemEffect::cohesion};
}

}  // namespace tidalfrag::dem
