// Material calibration by spin-up (the procedure of Zhang et al. 2017, 2018 for
// pkdgrav's presets): a settled pile is spun up slowly about z, in small rigid
// increments each followed by a settling interval, until it fails (its largest
// principal moment of inertia grows by more than `--deform` above the smallest value it
// has had (the pile first compacts a little), or a sphere leaves 1.5 body radii). The
// failure spin is the body's own (I^-1 L)_z, midway between the last sample that held
// and the first that failed. The failure spin is compared with the
// Drucker-Prager limit for a uniform rotating sphere (Holsapple 2007, volume-averaged
// stresses):
//   sigma_x = sigma_y = S (W - 4/3), sigma_z = -S 4/3,  S = pi G rho^2 a^2 / 5,  W = w^2/(pi G rho)
//   sqrt(J2) = S W / sqrt(3) <= k - s I1,  I1 = S (2 W - 4),  s = 2 sin(phi) / (sqrt(3) (3 - sin(phi)))
// so W_fail = (k/S + 4 s) / (1/sqrt(3) + 2 s). Without cohesion the measured W gives
// s = W / (sqrt(3) (4 - 2 W)) and sin(phi) = 3 sqrt(3) s / (2 + sqrt(3) s); with
// cohesion, k = S [W (1/sqrt(3) + 2 s) - 4 s] for the friction angle given (--phi).
//
//   spin_failure AGGREGATE.h5 PRESET [options]
//     --cohesion PA      interparticle c_p (default 0: cohesionless)
//     --phi DEG          friction angle used to turn a cohesive failure spin into C
//                        (default: the preset's paper value)
//     --start F          first spin, in units of w_orb = sqrt(4/3 pi G rho) (default 0.5)
//     --increment F      relative spin increment per interval (default 0.02)
//     --interval T       settling interval per increment, in free-fall times (default 0.25)
//     --deform F         failure threshold on I_max growth (default 0.01)
//     --max F            give up above this spin / w_orb (default 3)
//     --overlap F --speed V --steps-per-contact N   contact set-up (defaults 0.05, 0.05 m/s, 15)
//     --gravity-interval K  self-gravity refreshed every K steps (default 2)
//     --tree-above N     Barnes-Hut tree (theta 0.5) above N spheres, direct sums below
//                        (default 3000)
//     --threads N
// Prints one line per increment and a summary line starting with "RESULT".
#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "core/constants.hpp"
#include "dem/aggregate/aggregate_io.hpp"
#include "dem/engine/material.hpp"
#include "dem/flyby/relax.hpp"
#include "dem/engine/simulation.hpp"

using namespace tidalfrag;
using namespace tidalfrag::dem;

namespace {

struct Shape {
  Eigen::Vector3d centre, velocity;
  double i_max = 0.0, i_min = 0.0;  // principal moments of the sphere centres (kg m^2)
  double omega_z = 0.0;             // (I^-1 L)_z, spheres' own inertia included
  double outer = 0.0;               // largest centre distance from the centre of mass
};

Shape shape_of(const ParticleArrays& p) {
  Shape s;
  double M = 0.0;
  s.centre.setZero();
  s.velocity.setZero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    M += p.mass[i];
    s.centre += p.mass[i] * Eigen::Vector3d(p.x[i], p.y[i], p.z[i]);
    s.velocity += p.mass[i] * Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]);
  }
  s.centre /= M;
  s.velocity /= M;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero(), Ifull = Eigen::Matrix3d::Zero();
  Eigen::Vector3d L = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.x[i], p.y[i], p.z[i]) - s.centre;
    const Eigen::Vector3d u = Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]) - s.velocity;
    const Eigen::Matrix3d Ii = p.mass[i] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    I += Ii;
    Ifull += Ii + p.inertia[i] * Eigen::Matrix3d::Identity();
    L += p.mass[i] * d.cross(u) + p.inertia[i] * Eigen::Vector3d(p.wx[i], p.wy[i], p.wz[i]);
    s.outer = std::max(s.outer, d.norm());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  s.i_min = eig.eigenvalues()[0];
  s.i_max = eig.eigenvalues()[2];
  s.omega_z = Ifull.ldlt().solve(L)[2];
  return s;
}

void spin_up_by(Simulation& sim, double d_omega) {
  const Shape s = shape_of(sim.particles());
  sim.edit_particles([&](ParticleArrays& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.vx[i] += -d_omega * (p.y[i] - s.centre[1]);
      p.vy[i] += d_omega * (p.x[i] - s.centre[0]);
      p.wz[i] += d_omega;
    }
  });
}

double dp_limit_W(double phi_deg, double k_over_S) {
  const double sp = std::sin(phi_deg * constants::pi / 180.0);
  const double s = 2.0 * sp / (std::sqrt(3.0) * (3.0 - sp));
  return (k_over_S + 4.0 * s) / (1.0 / std::sqrt(3.0) + 2.0 * s);
}

double phi_from_W(double W) {
  if (!(W > 0.0 && W < 2.0)) return std::nan("");
  const double s = W / (std::sqrt(3.0) * (4.0 - 2.0 * W));
  return std::asin(3.0 * std::sqrt(3.0) * s / (2.0 + std::sqrt(3.0) * s)) * 180.0 / constants::pi;
}

double k_from_W(double W, double phi_deg, double S) {
  const double sp = std::sin(phi_deg * constants::pi / 180.0);
  const double s = 2.0 * sp / (std::sqrt(3.0) * (3.0 - sp));
  return S * (W * (1.0 / std::sqrt(3.0) + 2.0 * s) - 4.0 * s);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s AGGREGATE.h5 PRESET [--cohesion PA] [--phi DEG] [--start F] "
                         "[--increment F] [--interval T_FF] [--deform F] [--max F] [--overlap F] "
                         "[--speed V] [--steps-per-contact N] [--gravity-interval K] [--tree-above N] [--threads N]\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1], preset = argv[2];
  std::map<std::string, double> opt = {{"--cohesion", 0.0}, {"--phi", -1.0},     {"--start", 0.5},
                                       {"--increment", 0.02}, {"--interval", 0.25}, {"--deform", 0.01},
                                       {"--max", 3.0},        {"--overlap", 0.05},  {"--speed", 0.05},
                                       {"--steps-per-contact", 15.0}, {"--threads", 1.0},
                                       {"--gravity-interval", 2.0}, {"--tree-above", 3000.0}};
  for (int a = 3; a + 1 < argc; a += 2) {
    if (!opt.count(argv[a])) {
      std::fprintf(stderr, "unknown option %s\n", argv[a]);
      return 2;
    }
    opt[argv[a]] = std::atof(argv[a + 1]);
  }
  const std::map<std::string, double> paper_phi = {{"phi27", 27}, {"phi32", 32}, {"phi35", 35}, {"phi38", 38}};
  if (!paper_phi.count(preset)) {
    std::fprintf(stderr, "preset must be one of phi27 phi32 phi35 phi38\n");
    return 2;
  }
  const double phi_for_C = opt["--phi"] > 0 ? opt["--phi"] : paper_phi.at(preset);

  StoredAggregate agg = read_aggregate(path);
  MaterialParameters m;
  apply_friction_preset(m, choice_from_name<FrictionPreset>(preset));
  m.cohesion = opt["--cohesion"];
  m.max_overlap_fraction = opt["--overlap"];
  m.expected_max_speed = opt["--speed"];
  SimulationOptions o;
  o.effects = {DemEffect::self_gravity, DemEffect::friction, DemEffect::rolling, DemEffect::twisting};
  if (m.cohesion > 0) o.effects.add(DemEffect::cohesion);
  o.gravity = static_cast<double>(agg.particles.size()) <= opt["--tree-above"] ? "direct" : "tree";
  o.gravity_interval = static_cast<int>(opt["--gravity-interval"]);
  o.steps_per_contact = opt["--steps-per-contact"];
  o.threads = static_cast<int>(opt["--threads"]);

  const double rho = agg.bulk_density, a = agg.body_radius, G = constants::G;
  const double w_orb = std::sqrt(4.0 / 3.0 * constants::pi * G * rho);
  const double t_ff = std::sqrt(3.0 * constants::pi / (32.0 * G * rho));
  const double S = constants::pi * G * rho * rho * a * a / 5.0;

  RelaxReport rr;
  ParticleArrays pile = relax_under_contact_law(std::move(agg.particles), m, o, 200.0, &rr);
  Simulation sim(std::move(pile), m, o);
  const Shape s0 = shape_of(sim.particles());
  std::printf("# %s, N = %zu, R = %.2f m, rho = %.1f kg/m^3, c_p = %g Pa, dt = %.3g s; w_orb = %.4g rad/s "
              "(P %.3f h), t_ff = %.0f s, S = pi G rho^2 a^2/5 = %.3g Pa\n",
              preset.c_str(), sim.particles().size(), a, rho, m.cohesion, sim.time_step(), w_orb,
              2 * constants::pi / w_orb / constants::hour, t_ff, S);
  std::printf("# w/w_orb (measured)  W=w^2/(piGrho)  I_max/min(I_max)-1  outer/R  steps\n");

  double target = opt["--start"] * w_orb;
  spin_up_by(sim, target);
  double last_stable = 0.0, failed_at = std::nan(""), i_max_least = s0.i_max;
  const double interval = opt["--interval"] * t_ff;
  while (target <= opt["--max"] * w_orb) {
    sim.advance_to(sim.time() + interval);
    const Shape s = shape_of(sim.particles());
    i_max_least = std::min(i_max_least, s.i_max);
    const double growth = s.i_max / i_max_least - 1.0;
    const double W = s.omega_z * s.omega_z / (constants::pi * G * rho);
    std::printf("%8.4f  %8.4f  %10.5f  %6.3f  %llu\n", s.omega_z / w_orb, W, growth, s.outer / a,
                static_cast<unsigned long long>(sim.step_count()));
    std::fflush(stdout);
    if (growth > opt["--deform"] || s.outer > 1.5 * a) {
      failed_at = s.omega_z;
      break;
    }
    last_stable = s.omega_z;
    const double d = opt["--increment"] * target;
    spin_up_by(sim, d);
    target += d;
  }
  // The failure spin: the last spin held, the first one failed; quote their mean.
  const double w_fail = std::isnan(failed_at) ? std::nan("") : 0.5 * (last_stable + failed_at);
  const double W = w_fail * w_fail / (constants::pi * G * rho);
  const double W_dp0 = dp_limit_W(paper_phi.at(preset), 0.0);
  std::printf("RESULT preset %s c_p %g Pa N %zu: failure w/w_orb %.4f (between %.4f and %.4f), W %.4f, "
              "period %.3f h; DP sphere at paper phi %g deg, C = 0: W %.4f (w/w_orb %.4f); ",
              preset.c_str(), m.cohesion, sim.particles().size(), w_fail / w_orb, last_stable / w_orb,
              failed_at / w_orb, W, 2 * constants::pi / w_fail / constants::hour, paper_phi.at(preset), W_dp0,
              std::sqrt(W_dp0 * 0.75));
  if (m.cohesion == 0.0)
    std::printf("measured phi %.1f deg\n", phi_from_W(W));
  else
    std::printf("measured C %.3g Pa at phi %g deg\n", k_from_W(W, phi_for_C, S), phi_for_C);
  return 0;
}
