#pragma once
// What a contact piece (dem/engine/contact/*.hpp) is given and what it adds, and what
// it declares so the contact engine (dem/engine/contact_engine.cpp) can compose it
// without knowing it: the shapes the pieces' `apply`, `pair_constants` and `energy`
// share. A piece declares
//   history_width, history (HistorySpec; its columns in a checkpoint),
//   constant_count and pair_constants(PairProperties, double*): per-pair constants,
//     resolved at each neighbour rebuild,
//   needs_reduced_radius: whether `apply` reads PairKinematics::reduced_radius,
//   apply(PairKinematics, constants, history, dt, PairLoad&): its force and torques,
//   energy(PairGeometry, history) and energy_account: what it stores,
//   from(ResolvedMaterial): the piece resolved from the material,
// and, an optional piece, the engine effect that switches it on (effect, a DemEffect of
// dem/engine/effects.hpp); a normal law, its scene name and its contact time
// (dem/engine/contact/pieces.hpp).
#include "dem/engine/effects.hpp"

namespace tidalfrag::dem::contact {

// The pair as the kernel sees it at one step: i is the pair's first sphere, j its second.
struct PairKinematics {
  double n[3];                    // unit normal from i to j
  double overlap;                 // x = r_i + r_j - d
  double ri, rj, s;               // radii and their sum
  double li, lj;                  // centre to contact point: r_i - x/2, r_j - x/2
  double vc[3];                   // velocity of i's surface relative to j's at the contact (half step)
  double vd[3];                   // the same predicted to the end of the step (what dashpots see)
  double approach, approach_d;    // vc . n, vd . n
  double wrel[3], wd[3];          // w_i - w_j (half step), and predicted
  double reduced_radius;          // R_r = r_i r_j / (r_i + r_j), set when a piece needs it
};

// What the pieces add up for the pair.
struct PairLoad {
  double fn = 0.0;                // force on i along n (normal law, cohesion)
  double normal_magnitude = 0.0;  // |F_N| of the normal law, for the Coulomb-type caps
  double ft[3] = {0.0, 0.0, 0.0}; // tangential force on i
  double ti[3] = {0.0, 0.0, 0.0}; // torque on i
  double tj[3] = {0.0, 0.0, 0.0}; // torque on j
};

// The pair's reduced quantities, from which the per-pair constants are resolved.
struct PairProperties {
  double reduced_mass;     // m_i m_j / (m_i + m_j)
  double reduced_radius;   // r_i r_j / (r_i + r_j)
  double reduced_inertia;  // I_i I_j / (I_i + I_j)
};

// The pair's geometry for the stored-energy diagnostic.
struct PairGeometry {
  double ri, rj, overlap, reduced_radius;
};

// Where a piece's stored energy is counted (Diagnostics::spring_energy or cohesion_energy).
enum class EnergyAccount { spring, cohesion };

// A piece's history in a checkpoint: dataset `contacts/<name>`, one column per value.
struct HistorySpec {
  const char* name;
  const char* units;
  const char* description;
};

}  // namespace tidalfrag::dem::contact
