// DEM throughput and accuracy benchmark. Prints its figures.
//
//   bench_dem [--large] [--no-accuracy] [--no-settled] [--threads T] [--cache DIR] [--dense N,N,..]
//             [--normal-law linear|hertz] [AGGREGATE.h5 ...]
//
// Dense piles (bench/dem/dense_pile.hpp): jammed piles of 2,000 and 20,000 spheres
// (--large adds 100,000; --dense N,N picks sizes) with the paper's size distribution at
// the flyby's k_N, prepared once by a frictionless compressive collapse, unloading, a
// quench and the relax, and cached under out/bench/ (--cache DIR). Rows `jammed` time
// the pile under its own gravity (coordination ~5 at N = 20,000), rows `confined` the
// collapse's end state held by its field; the settled piles below carry about a third
// of that contact load. Every row prints the coordination, ns per contact per core,
// ns per particle per gravity evaluation, the phase split and CPU over wall time.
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
// the pile is first relaxed at that k_N, dem/flyby/relax.hpp), Barnes-Hut
// theta 0.5, gravity every step (k = 1) and every k = 20 steps. Prints particle-steps/s,
// time per phase, contacts, resident memory per particle, and the fitted cost exponent.
//
// Accuracy (smallest pile, spun at 1.2x breakup so it sheds and the gravity matters):
// against direct-sum gravity every step, the energy and position error of the tree for
// theta = 1, 0.7, 0.5, 0.3 and of the multi-rate schedule k = 5, 20, 100, with the wall
// time of each, and the RMS force error of the tree and of a k-step-old gravity field.
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "dem/aggregate/aggregate_builder.hpp"
#include "dem/aggregate/aggregate_io.hpp"
#include "dem/engine/build_info.hpp"
#include "dem/engine/gravity/gravity.hpp"
#include "dem/flyby/relax.hpp"
#include "dem/engine/simulation.hpp"
#include "dense_pile.hpp"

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

double g_skin_fraction = 0.5;  // --skin
int g_timed_steps = 0;          // --steps (0: 4e6 / N, at most 2,000)
std::string g_normal_law = "linear";  // --normal-law (timed rows and accuracy; the piles are prepared linear)

SimulationOptions engine_options(int k, double theta, const std::string& gravity, int threads) {
  SimulationOptions o;
  o.skin_fraction = g_skin_fraction;
  o.effects = engine_effects();
  o.gravity = gravity;
  o.opening_angle = theta;
  o.gravity_interval = k;
  o.threads = threads;
  return o;
}

MaterialParameters flyby_material() {
  MaterialParameters m;
  apply_friction_preset(m, FrictionPreset::phi35);
  m.normal_law = g_normal_law;
  return m;
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A linear central field a = -s r: the pile's mean interior gravity, s = G M / R^3 (R from
// the second moment), holds a jammed pile together in the contacts-only rows as its own
// gravity would; the collapse field holds the confined piles.
double mean_gravity_strength(const ParticleArrays& p) {
  const double R = second_moment_radius(p);
  return constants::G * p.total_mass() / (R * R * R);
}

class LinearCentralField : public ExternalField {
 public:
  explicit LinearCentralField(double s) : s_(s) {}
  void add_accelerations(double, const ParticleArrays& p, const std::uint32_t*, double* ax, double* ay, double* az) const override {
    for (std::size_t i = 0; i < p.size(); ++i) {
      ax[i] -= s_ * p.x[i];
      ay[i] -= s_ * p.y[i];
      az[i] -= s_ * p.z[i];
    }
  }

 private:
  double s_ = 0.0;
};

struct Mode {
  const char* name;  // tree: Barnes-Hut every k steps; field: contacts + a fixed central field
  int k;
};

struct Throughput {
  double rate = 0, ms_per_step = 0, cpu_per_wall = 0;
  PhaseTimings t;
  std::size_t contacts = 0, pairs = 0;
  std::uint64_t steps = 0, gravity_evaluations = 0;
  double bytes_per_particle = 0;
  double dt = 0;
};

// `confining` > 0: the pile is held by the field a = -confining r in every mode.
Throughput measure(const ParticleArrays& pile, const Mode& mode, int threads, double confining = 0.0) {
  ParticleArrays p = pile;
  spin_up(p, 0.3 * breakup_rate(p));
  const bool field = std::string(mode.name) == "field";
  const long before = resident_kib();
  Simulation sim(std::move(p), flyby_material(), engine_options(mode.k, 0.5, field ? "none" : "tree", threads));
  if (confining > 0.0) sim.add_external_field(std::make_shared<LinearCentralField>(confining));
  else if (field) sim.add_external_field(std::make_shared<LinearCentralField>(mean_gravity_strength(pile)));
  for (int s = 0; s < 2 * mode.k; ++s) sim.step();  // first neighbour list, tree, contact history
  const Diagnostics d0 = sim.quick_diagnostics();
  const std::size_t n = sim.particles().size();
  const int steps = g_timed_steps > 0 ? g_timed_steps
                                      : std::max(2 * mode.k, static_cast<int>(std::min<std::size_t>(2000, 4000000 / n)));
  const double cpu0 = cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) sim.step();
  const double wall = seconds_since(start);
  const double cpu = cpu_seconds() - cpu0;
  const Diagnostics d = sim.quick_diagnostics();
  Throughput r;
  r.rate = static_cast<double>(n) * steps / wall;
  r.ms_per_step = 1e3 * wall / steps;
  r.cpu_per_wall = cpu / wall;
  r.t.neighbours = d.timings.neighbours - d0.timings.neighbours;
  r.t.contacts = d.timings.contacts - d0.timings.contacts;
  r.t.gravity = d.timings.gravity - d0.timings.gravity;
  r.t.external = d.timings.external - d0.timings.external;
  r.t.integration = d.timings.integration - d0.timings.integration;
  r.contacts = d.contact_count;
  r.pairs = d.neighbour_pairs;
  r.steps = static_cast<std::uint64_t>(steps);
  r.gravity_evaluations = d.gravity_evaluations - d0.gravity_evaluations;
  r.bytes_per_particle = 1024.0 * static_cast<double>(resident_kib() - before) / static_cast<double>(n);
  r.dt = sim.time_step();
  return r;
}

void print_header(int threads) {
  std::printf("# DEM throughput, %d threads, %s; piles spinning rigidly at 0.3x breakup, all four contact\n"
              "# components (phi35, k_N from 1%% overlap at the escape speed), tree gravity theta 0.5 every k steps\n"
              "# (tree) or contacts plus a fixed central field (field); jammed: under its own gravity; confined: held\n"
              "# by the collapse field (in both modes). coord = 2 contacts / N; listed = 2 listed pairs / N (the\n"
              "# Verlet list the contact kernel tests every step); ns/cont = contact\n"
              "# phase wall x threads per contact per step; ns/p/grav = gravity phase wall per particle per\n"
              "# evaluation; cpu/wall = process CPU time over wall time (the box is shared)\n",
              threads, build_instruction_set().c_str());
  std::printf("%-8s %7s %5s %3s %9s %13s %8s %5s | %5s %6s %7s %8s | %6s %6s %6s %6s %6s | %6s\n", "pile", "N", "mode",
              "k", "dt s", "particle-st/s", "ms/step", "cpu/w", "coord", "listed", "ns/cont", "ns/p/grv", "neigh%", "cont%",
              "grav%", "ext%", "integ%", "B/part");
}

void print_row(const char* kind, std::size_t n, const Mode& mode, const Throughput& r, int threads) {
  const double tot = r.t.total();
  const double contact_steps = static_cast<double>(r.contacts) * static_cast<double>(r.steps);
  const double ns_contact = contact_steps > 0 ? 1e9 * r.t.contacts * threads / contact_steps : 0.0;
  const double ns_grav = r.gravity_evaluations ? 1e9 * r.t.gravity / (static_cast<double>(r.gravity_evaluations) * n) : 0.0;
  std::printf("%-8s %7zu %5s %3d %9.3e %13.3e %8.3f %5.2f | %5.2f %6.2f %7.1f %8.1f | %6.1f %6.1f %6.1f %6.1f %6.1f | %6.0f\n",
              kind, n, mode.name, mode.k, r.dt, r.rate, r.ms_per_step, r.cpu_per_wall,
              2.0 * static_cast<double>(r.contacts) / static_cast<double>(n),
              2.0 * static_cast<double>(r.pairs) / static_cast<double>(n), ns_contact, ns_grav,
              100 * r.t.neighbours / tot, 100 * r.t.contacts / tot, 100 * r.t.gravity / tot, 100 * r.t.external / tot,
              100 * r.t.integration / tot, r.bytes_per_particle);
  std::fflush(stdout);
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
  for (int k : {5, 20, 50, 100, 500}) {
    for (; done < k; ++done) sim.step();
    const Field now = gravity_of(sim.particles(), "direct", 0.0);
    std::printf("  k = %3d: %.3e\n", k, rms_relative(at0.x, at0.y, at0.z, now.x, now.y, now.z));
  }
}

void usage() {
  std::printf(
      "bench_dem [--large] [--no-accuracy] [--no-settled] [--threads T] [--cache DIR] [--dense N,N,..]\n"
      "          [--modes tree1,tree20,tree50,field] [--no-confined] [--skin F] [--steps S]\n"
      "          [--normal-law linear|hertz] [AGGREGATE.h5 ...]\n"
      "  DEM throughput (particle-steps/s, per-contact and per-particle cost, time per phase,\n"
      "  memory) on jammed piles of 2,000 and 20,000 spheres (prepared once, cached in DIR,\n"
      "  default out/bench) and on settled piles from the aggregate stage (default:\n"
      "  out/aggregate_small/aggregate.h5, out/aggregate_paper/aggregate.h5), and the accuracy\n"
      "  each setting costs. --large adds a jammed pile of 100,000 and five copies of the largest\n"
      "  settled pile; --no-settled skips the settled piles. --modes picks the jammed rows (treeK:\n"
      "  Barnes-Hut every K steps, field: contacts and a fixed field), --no-confined drops the\n"
      "  confined rows, --skin sets the Verlet skin as a fraction of the smallest radius (0.5),\n"
      "  --steps the timed steps per row (default 4e6 / N, at most 2,000).\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> files;
  bool large = false, with_accuracy = true, settled = true;
  int threads = omp_get_max_threads();
  double relax_contact_times = 200.0;
  fs::path cache = "out/bench";
  std::vector<std::size_t> dense_sizes = {2000, 20000};
  std::vector<Mode> jammed_modes = {{"tree", 1}, {"tree", 20}, {"tree", 50}, {"field", 1}};
  bool confined_rows = true;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--large") large = true;
    else if (arg == "--no-accuracy") with_accuracy = false;
    else if (arg == "--no-settled") settled = false;
    else if (arg == "--threads" && a + 1 < argc) threads = std::atoi(argv[++a]);
    else if (arg == "--relax" && a + 1 < argc) relax_contact_times = std::atof(argv[++a]);
    else if (arg == "--cache" && a + 1 < argc) cache = argv[++a];
    else if (arg == "--dense" && a + 1 < argc) {
      dense_sizes.clear();
      for (std::string list = argv[++a]; !list.empty();) {
        const auto comma = list.find(',');
        dense_sizes.push_back(std::stoul(list.substr(0, comma)));
        list = comma == std::string::npos ? "" : list.substr(comma + 1);
      }
    }
    else if (arg == "--modes" && a + 1 < argc) {
      jammed_modes.clear();
      for (std::string list = argv[++a]; !list.empty();) {
        const auto comma = list.find(',');
        const std::string m = list.substr(0, comma);
        if (m == "field") jammed_modes.push_back({"field", 1});
        else if (m.rfind("tree", 0) == 0 && m.size() > 4) jammed_modes.push_back({"tree", std::atoi(m.c_str() + 4)});
        else { usage(); return 2; }
        list = comma == std::string::npos ? "" : list.substr(comma + 1);
      }
    }
    else if (arg == "--no-confined") confined_rows = false;
    else if (arg == "--skin" && a + 1 < argc) g_skin_fraction = std::atof(argv[++a]);
    else if (arg == "--steps" && a + 1 < argc) g_timed_steps = std::atoi(argv[++a]);
    else if (arg == "--normal-law" && a + 1 < argc) g_normal_law = argv[++a];
    else if (arg == "-h" || arg == "--help") { usage(); return 0; }
    else if (!arg.empty() && arg[0] == '-') { usage(); return 2; }
    else files.emplace_back(arg);
  }
  if (threads < 1) {
    std::fprintf(stderr, "bench_dem: --threads must be >= 1\n");
    return 2;
  }
  if (files.empty() && settled)
    for (const char* f : {"out/aggregate_small/aggregate.h5", "out/aggregate_paper/aggregate.h5"})
      if (fs::exists(f)) files.emplace_back(f);

  if (large && dense_sizes.size() == 2) dense_sizes.push_back(100000);
  std::vector<bench::DensePile> dense;
  for (std::size_t n : dense_sizes) {
    bench::DensePileReport rep;
    dense.push_back(bench::dense_pile(n, 1, threads, cache, &rep));
    std::printf("# dense pile N = %zu: %s%s, packing %.3f; coordination released %.2f, confined %.2f (field %.2e /s^2,"
                " %.0fx the mean gravity)",
                n, rep.from_cache ? "read from " : "prepared and cached in ", rep.path.c_str(), rep.packing,
                rep.coordination, rep.confined_coordination, dense.back().confining_strength,
                dense.back().confining_strength / mean_gravity_strength(dense.back().released));
    if (!rep.from_cache) std::printf(", %.1f s wall, %llu steps", rep.prepare_wall, static_cast<unsigned long long>(rep.steps));
    std::printf("\n");
    std::fflush(stdout);
  }

  std::vector<ParticleArrays> piles;
  for (const auto& f : files) {
    // Re-equilibrate at the flyby's k_N first, as the flyby stage does (dem/flyby/relax.hpp).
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
  if (large && !piles.empty()) piles.push_back(replicate(piles.back(), 5));

  print_header(threads);
  for (const auto& pile : dense) {
    for (const Mode& mode : jammed_modes)
      print_row("jammed", pile.released.size(), mode, measure(pile.released, mode, threads), threads);
    if (confined_rows)
      for (const Mode& mode : {Mode{"tree", 20}, Mode{"field", 1}})
      print_row("confined", pile.confined.size(), mode, measure(pile.confined, mode, threads, pile.confining_strength),
                threads);
  }
  std::vector<double> logn, logt;
  for (const auto& pile : piles) {
    for (const Mode& mode : {Mode{"tree", 1}, Mode{"tree", 20}}) {
      const Throughput r = measure(pile, mode, threads);
      print_row("settled", pile.size(), mode, r, threads);
      if (mode.k == 20) {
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
    std::printf("cost per step ~ N^%.2f (settled piles, k = 20)\n", sxy / sxx);
  }
  if (with_accuracy) accuracy(piles.empty() ? dense.front().released : piles.front(), threads);
  return 0;
}
