#pragma once
// Self-gravity of a rubble pile of spheres (docs/model.md section 5: "Self-gravity between
// all particles (tree code with opening angle; direct sum as the reference)").
//
// Two solvers behind one interface:
//   direct: O(N^2) pairwise sum, the reference;
//   tree:   Barnes-Hut octree (Barnes & Hut 1986) with monopole + quadrupole moments,
//           built in O(N log N) on Morton-sorted particles and walked once per group
//           of <= 32 neighbouring targets (Barnes 1990); the group's interaction
//           lists are then summed per target in vectorised loops.
//
// Pair kernel. Spheres i, j with centre distance r and contact distance s = r_i + r_j:
//   r >= s: exact Newtonian point-mass field, |a_i| = G m_j / r^2 (the exterior field of
//           a uniform sphere is that of a point mass, so this is exact for spheres);
//   r <  s: touching/overlapping spheres (the contact model holds them apart) use a
//           bounded, C1-smooth polynomial softening, with u = r/s,
//             a_i = -G m_j (x_i - x_j) (5/2 - 3/2 u^2) / s^3,
//             phi = -G m_j (15/8 - 5/4 u^2 + 3/8 u^4) / s,
//           which matches the 1/r^2 force and its first derivative at contact (u = 1)
//           and is finite (zero) at u = 0; peak |a| = 1.242 G m_j / s^2 at u = sqrt(5/9).
//           See softened_kernel.hpp.
// The tree never approximates a node that could hold a sphere in contact with the
// target, so tree forces converge to the direct (softened) sum as theta -> 0.
//
// Threads: OpenMP over targets (direct) or target groups (tree), each target summing
// in a fixed order, no atomics or reductions, so results are bitwise identical across
// runs and thread counts on one machine (the tree's list loops are compiled per
// instruction set, so another CPU may differ in the last bits).
// Every input radius must be > 0 and every mass >= 0 (checked; throws
// std::invalid_argument otherwise).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "core/choice.hpp"
#include "core/constants.hpp"

namespace tidalfrag::dem {

// Non-owning views of structure-of-arrays particle data (e.g. ParticleArrays).
struct GravitySources {
  std::size_t n = 0;
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;
  const double* mass = nullptr;
  const double* radius = nullptr;
  // Optional: a distinct name for each source (the DEM engine's caller ids). Given,
  // every result is the same bit for bit whatever order the sources come in: the
  // direct sum runs in id order and the tree breaks ties between equal Morton keys by id.
  const std::uint32_t* id = nullptr;
};

struct GravityOptions {
  // Barnes-Hut opening angle: a node of side l whose centre of mass is offset delta
  // from its box centre is used as a multipole for targets at distance
  // d > l/theta + delta (Barnes 1994), tested for a whole group of nearby targets at
  // once (Barnes 1990). Tree only; allowed range (0, 1.5].
  double opening_angle = 0.5;
  // Largest particle count in a tree leaf (1 .. 256). Tree only.
  std::size_t leaf_size = 8;
  // Include the quadrupole moment in accepted nodes (otherwise monopole only).
  bool quadrupole = true;
  double G = tidalfrag::constants::G;
  // OpenMP threads for one evaluation; 0 = OpenMP's current default.
  int threads = 0;
};

class GravitySolver {
 public:
  virtual ~GravitySolver() = default;
  // Overwrites ax, ay, az (size n) with the self-gravity accelerations (m/s^2).
  // Deterministic for a fixed thread count.
  virtual void accelerations(const GravitySources& s, double* ax, double* ay, double* az) = 0;
  // Total self-gravity potential energy (J), U = 1/2 sum_i m_i phi_i, using the same
  // kernel (and, for the tree, the same nodes and moments) as the forces.
  virtual double potential_energy(const GravitySources& s) = 0;
  virtual std::string name() const = 0;  // "direct" or "tree"
  // OpenMP threads for the evaluations from now on (GravityOptions::threads; the
  // engine's count changed). Changes no result: each target sums in a fixed order.
  virtual void set_threads(int threads) = 0;
};

std::unique_ptr<GravitySolver> make_direct_gravity(const GravityOptions& options = {});
std::unique_ptr<GravitySolver> make_tree_gravity(const GravityOptions& options = {});

// The solvers by the names a scene gives them (integration.gravity_solver).
enum class GravityMethod { tree, direct };
std::unique_ptr<GravitySolver> make_gravity(GravityMethod method, const GravityOptions& options = {});
// By name, for SimulationOptions::gravity: "direct" or "tree" (throws
// std::invalid_argument naming the allowed values otherwise).
std::unique_ptr<GravitySolver> make_gravity(const std::string& name,
                                            const GravityOptions& options = {});

}  // namespace tidalfrag::dem

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dem::GravityMethod> {
  using M = dem::GravityMethod;
  static constexpr std::pair<M, const char*> entries[] = {{M::tree, "tree"}, {M::direct, "direct"}};
};
