// DEM throughput and accuracy benchmark (issue 4 "Speed"). Prints its figures.
//
//   bench_dem [--large] [--no-accuracy] [--threads T] [AGGREGATE.h5 ...]
//
// Each AGGREGATE.h5 is a settled rubble pile written by the aggregate stage (default:
// out/aggregate_small/aggregate.h5, N = 2,000, and out/aggregate_paper/aggregate.h5,
// N = 20,000, built by `tidalfrag run configs/aggregate_small.yaml` and
// `configs/aggregate_paper.yaml`). --large adds N ~ 100,000: five copies of the largest
// pile side by side (each settled, so the per-particle contact load is the real one).
//
// Throughput: every pile spins rigidly at 0.3 of the breakup rate (so particles move
// through the neighbour cells as a tumbling fragment does), all four contact components,
// phi35 material with k_N from 1% overlap at the escape speed (the flyby defaults;
// the pile is first relaxed at that k_N, dem/relax.hpp), Barnes-Hut
// theta 0.5, gravity every step (k = 1) and every k = 20 steps. Prints particle-steps/s,
// time per phase, contacts, resident memory per particle, and the fitted cost exponent.
//
// Accuracy (smallest pile, spun at 1.2x breakup so it sheds and the gravity matters):
// against direct-sum gravity every step, the energy and position error of the tree for
// theta = 1, 0.7, 0.5, 0.3 and of the multi-rate schedule k = 5, 20, 100, with the wall
// time of each, and the RMS force error of the tree and of a k-step-old gravity field.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "dem/aggregate_io.hpp"
#include "dem/gravity/gravity.hpp"
#include "dem/relax.hpp"
#include "dem/simulation.hpp"

using namespace tidalfrag;
using namespace tidalfrag::dem;
namespace fs = std::filesystem;

namespace {

long resident_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return 0;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Breakup spin rate of a uniform sphere of bulk density rho: sqrt(4 pi G rho / 3).
double breakup_rate(const ParticleArrays& p) {
  double extent = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) extent = std::max(extent, std::hypot(p.x[i], p.y[i], p.z[i]));
  const double rho = p.total_mass() / (4.0 / 3.0 * constants::pi * extent * extent * extent);
  return std::sqrt(4.0 * constants::pi * constants::G * rho / 3.0);
}

// Rigid rotation about z at rate w (v = w x r, every sphere spinning with the body).
void spin_up(ParticleArrays& p, double w) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = -w * p.y[i];
    p.vy[i] = w * p.x[i];
    p.vz[i] = 0.0;
    p.wx[i] = p.wy[i] = 0.0;
    p.wz[i] = w;
  }
}

// `copies` piles side by side along x, 2.2 body radii apart.
ParticleArrays replicate(const ParticleArrays& pile, int copies) {
  double extent = 0.0;
  for (std::size_t i = 0; i < pile.size(); ++i)
    extent = std::max(extent, std::hypot(pile.x[i], pile.y[i], pile.z[i]) + pile.radius[i]);
  ParticleArrays out;
  for (int c = 0; c < copies; ++c) {
    const double dx = (c - 0.5 * (copies - 1)) * 2.2 * extent;
    for (std::size_t i = 0; i < pile.size(); ++i) out.add_sphere(pile.x[i] + dx, pile.y[i], pile.z[i], pile.radius[i], pile.mass[i]);
  }
  out.set_uniform_sphere_inertia();
  return out;
}

SimulationOptions engine_options(int k, double theta, const std::string& gravity, int threads) {
  SimulationOptions o;
  o.effects = engine_effect_names();
  o.gravity = gravity;
  o.opening_angle = theta;
  o.gravity_interval = k;
  o.threads = threads;
  return o;
}

MaterialParameters flyby_material() {
  MaterialParameters m;
  apply_friction_preset(m, "phi35");
  return m;
}

struct Throughput {
  double rate = 0, ms_per_step = 0;
  PhaseTimings t;
  std::size_t contacts = 0, pairs = 0;
  double bytes_per_particle = 0;
  double dt = 0;
};

Throughput measure(const ParticleArrays& pile, int k, int threads) {
  ParticleArrays p = pile;
  spin_up(p, 0.3 * breakup_rate(p));
  const long before = resident_kib();
  Simulation sim(std::move(p), flyby_material(), engine_options(k, 0.5, "tree", threads));
  for (int s = 0; s < 2 * k; ++s) sim.step();  // first neighbour list, tree, contact history
  const PhaseTimings t0 = sim.quick_diagnostics().timings;
  const std::size_t n = sim.particles().size();
  const int steps = std::max(2 * k, static_cast<int>(std::min<std::size_t>(2000, 4000000 / n)));
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) sim.step();
  const double wall = seconds_since(start);
  const Diagnostics d = sim.quick_diagnostics();
  Throughput r;
  r.rate = static_cast<double>(n) * steps / wall;
  r.ms_per_step = 1e3 * wall / steps;
  r.t.neighbours = d.timings.neighbours - t0.neighbours;
  r.t.contacts = d.timings.contacts - t0.contacts;
  r.t.gravity = d.timings.gravity - t0.gravity;
  r.t.external = d.timings.external - t0.external;
  r.t.integration = d.timings.integration - t0.integration;
  r.contacts = d.contact_count;
  r.pairs = d.neighbour_pairs;
  r.bytes_per_particle = 1024.0 * static_cast<double>(resident_kib() - before) / static_cast<double>(n);
  r.dt = sim.time_step();
  return r;
}

double rms_relative(const std::vector<double>& ax, const std::vector<double>& ay, const std::vector<double>& az,
                    const std::vector<double>& bx, const std::vector<double>& by, const std::vector<double>& bz) {
  double e2 = 0.0;
  for (std::size_t i = 0; i < ax.size(); ++i) {
    const double b2 = bx[i] * bx[i] + by[i] * by[i] + bz[i] * bz[i];
    e2 += (std::pow(ax[i] - bx[i], 2) + std::pow(ay[i] - by[i], 2) + std::pow(az[i] - bz[i], 2)) / b2;
  }
  return std::sqrt(e2 / static_cast<double>(ax.size()));
}

struct Field {
  std::vector<double> x, y, z;
};

Field gravity_of(const ParticleArrays& p, const std::string& solver, double theta) {
  GravitySources src{p.size(), p.x.data(), p.y.data(), p.z.data(), p.mass.data(), p.radius.data()};
  Field f{std::vector<double>(p.size()), std::vector<double>(p.size()), std::vector<double>(p.size())};
  GravityOptions g;
  g.opening_angle = theta;
  auto solver_ptr = solver == "direct" ? make_direct_gravity() : make_tree_gravity(g);
  solver_ptr->accelerations(src, f.x.data(), f.y.data(), f.z.data());
  return f;
}

void accuracy(const ParticleArrays& pile, int threads) {
  ParticleArrays start = pile;
  spin_up(start, 1.2 * breakup_rate(start));
  const std::size_t n = start.size();
  const int steps = 3000;
  std::printf("\n# accuracy at N = %zu, spun at 1.2x breakup, %d steps, reference: direct sum every step\n", n, steps);

  struct Outcome {
    ParticleArrays p;
    double energy, wall;
  };
  auto run = [&](int k, double theta, const std::string& solver) {
    Simulation sim(start, flyby_material(), engine_options(k, theta, solver, threads));
    const auto t = std::chrono::steady_clock::now();
    for (int s = 0; s < steps; ++s) sim.step();
    return Outcome{sim.particles(), sim.diagnostics().total_energy(), seconds_since(t)};
  };
  Simulation probe(start, flyby_material(), engine_options(1, 0.5, "direct", threads));
  const double e0 = probe.diagnostics().total_energy();
  const double scale = std::fabs(e0);
  const Outcome ref = run(1, 0.5, "direct");
  double extent = 0.0;
  for (std::size_t i = 0; i < n; ++i) extent = std::max(extent, std::hypot(start.x[i], start.y[i], start.z[i]));
  std::printf("reference: E change over the run %.3e |E0| (dissipation), wall %.2f s, dt %.3e s\n",
              (ref.energy - e0) / scale, ref.wall, probe.time_step());
  std::printf("%-22s %12s %14s %10s\n", "setting", "dE/|E0|", "RMS dx / R", "wall s");
  auto report = [&](const std::string& label, const Outcome& o) {
    double d2 = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      d2 += std::pow(o.p.x[i] - ref.p.x[i], 2) + std::pow(o.p.y[i] - ref.p.y[i], 2) + std::pow(o.p.z[i] - ref.p.z[i], 2);
    std::printf("%-22s %12.3e %14.3e %10.2f\n", label.c_str(), (o.energy - ref.energy) / scale,
                std::sqrt(d2 / static_cast<double>(n)) / extent, o.wall);
  };
  for (double theta : {1.0, 0.7, 0.5, 0.3}) {
    char label[64];
    std::snprintf(label, sizeof label, "tree theta %.1f, k=1", theta);
    report(label, run(1, theta, "tree"));
  }
  for (int k : {5, 20, 100}) {
    char label[64];
    std::snprintf(label, sizeof label, "tree theta 0.5, k=%d", k);
    report(label, run(k, 0.5, "tree"));
  }

  // Force errors on the settled pile and on the shedding one k steps apart.
  const Field direct = gravity_of(pile, "direct", 0.0);
  std::printf("\nRMS relative force error against the direct sum (settled pile, N = %zu):\n", n);
  for (double theta : {1.0, 0.7, 0.5, 0.3, 0.2}) {
    const Field tree = gravity_of(pile, "tree", theta);
    std::printf("  theta %.1f: %.3e\n", theta, rms_relative(tree.x, tree.y, tree.z, direct.x, direct.y, direct.z));
  }
  std::printf("RMS relative error of a gravity field k steps old (direct sum, shedding pile):\n");
  Simulation sim(start, flyby_material(), engine_options(1, 0.5, "direct", threads));
  const Field at0 = gravity_of(sim.particles(), "direct", 0.0);
  int done = 0;
  for (int k : {5, 20, 100, 500}) {
    for (; done < k; ++done) sim.step();
    const Field now = gravity_of(sim.particles(), "direct", 0.0);
    std::printf("  k = %3d: %.3e\n", k, rms_relative(at0.x, at0.y, at0.z, now.x, now.y, now.z));
  }
}

void usage() {
  std::printf(
      "bench_dem [--large] [--no-accuracy] [--threads T] [AGGREGATE.h5 ...]\n"
      "  DEM throughput (particle-steps/s, time per phase, memory) on settled piles and the\n"
      "  accuracy each setting costs. Default piles: out/aggregate_small/aggregate.h5 and\n"
      "  out/aggregate_paper/aggregate.h5 (build with tidalfrag run configs/aggregate_*.yaml).\n"
      "  --large adds five copies of the largest pile (N ~ 100,000).\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> files;
  bool large = false, with_accuracy = true;
  int threads = omp_get_max_threads();
  double relax_contact_times = 200.0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--large") large = true;
    else if (arg == "--no-accuracy") with_accuracy = false;
    else if (arg == "--threads" && a + 1 < argc) threads = std::atoi(argv[++a]);
    else if (arg == "--relax" && a + 1 < argc) relax_contact_times = std::atof(argv[++a]);
    else if (arg == "-h" || arg == "--help") { usage(); return 0; }
    else if (!arg.empty() && arg[0] == '-') { usage(); return 2; }
    else files.emplace_back(arg);
  }
  if (files.empty())
    for (const char* f : {"out/aggregate_small/aggregate.h5", "out/aggregate_paper/aggregate.h5"})
      if (fs::exists(f)) files.emplace_back(f);
  if (files.empty()) {
    std::fprintf(stderr, "bench_dem: no settled pile found; build one with\n"
                         "  build/tidalfrag run configs/aggregate_small.yaml\n");
    usage();
    return 2;
  }
  std::vector<ParticleArrays> piles;
  for (const auto& f : files) {
    // Re-equilibrate at the flyby's k_N first, as the flyby stage does (dem/relax.hpp).
    RelaxReport rr;
    const auto t = std::chrono::steady_clock::now();
    piles.push_back(relax_under_contact_law(read_aggregate(f).particles, flyby_material(),
                                            engine_options(20, 0.5, "tree", threads), relax_contact_times, &rr));
    std::printf("# %s: N = %zu, relaxed at the flyby k_N in %.1f s wall (%llu steps): max overlap %.3e%% -> %.3e%%,"
                " radius change %.2e, K/|U| %.1e, %zu contacts\n", f.c_str(), piles.back().size(), seconds_since(t),
                static_cast<unsigned long long>(rr.steps), 100 * rr.max_overlap_before, 100 * rr.max_overlap_after,
                rr.radius_change, rr.kinetic_to_potential, rr.contacts_after);
  }
  std::sort(piles.begin(), piles.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
  if (large) piles.push_back(replicate(piles.back(), 5));

  std::printf("# DEM throughput, %d threads, settled piles spinning at 0.3x breakup, all four contact\n"
              "# components (phi35, k_N from 1%% overlap at the escape speed), tree gravity theta 0.5\n", threads);
  std::printf("%8s %4s %10s %14s %9s | %7s %7s %7s %7s | %8s %8s %8s\n", "N", "k", "dt s", "particle-st/s",
              "ms/step", "neigh%", "cont%", "grav%", "integ%", "contacts", "c/part", "B/part");
  std::vector<double> logn, logt;
  for (const auto& pile : piles) {
    for (int k : {1, 20}) {
      const Throughput r = measure(pile, k, threads);
      const double tot = r.t.total();
      std::printf("%8zu %4d %10.3e %14.3e %9.3f | %7.1f %7.1f %7.1f %7.1f | %8zu %8.2f %8.0f\n", pile.size(), k,
                  r.dt, r.rate, r.ms_per_step, 100 * r.t.neighbours / tot, 100 * r.t.contacts / tot,
                  100 * r.t.gravity / tot, 100 * r.t.integration / tot, r.contacts,
                  2.0 * r.contacts / static_cast<double>(pile.size()), r.bytes_per_particle);
      std::fflush(stdout);
      if (k == 20) {
        logn.push_back(std::log(static_cast<double>(pile.size())));
        logt.push_back(std::log(r.ms_per_step));
      }
    }
  }
  if (logn.size() >= 2) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < logn.size(); ++i) { mx += logn[i]; my += logt[i]; }
    mx /= logn.size();
    my /= logn.size();
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < logn.size(); ++i) {
      sxy += (logn[i] - mx) * (logt[i] - my);
      sxx += (logn[i] - mx) * (logn[i] - mx);
    }
    std::printf("cost per step ~ N^%.2f (k = 20)\n", sxy / sxx);
  }
  if (with_accuracy) accuracy(piles.front(), threads);
  return 0;
}
