// Gravity cost and accuracy: time per evaluation and RMS/max relative force error of
// the tree for N = 2e3, 2e4, 1e5 and theta = 0.3 .. 1.0, the direct sum's cost, and
// the fitted cost exponent t ~ N^p per theta.
// Usage: bench_gravity [threads (default 2)] [repetitions (default 5)]
// The reference is the direct sum (all targets up to N = 2e4, a fixed sample of 2000
// targets at N = 1e5, where the full sum would take minutes).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <vector>

#include "dem/engine/gravity/force_error.hpp"
#include "dem/engine/gravity/gravity.hpp"
#include "dem/engine/gravity/softened_kernel.hpp"
#include "dem/engine/gravity/uniform_sphere_cloud.hpp"

using namespace tidalfrag::dem;

namespace {

struct Field {
  std::vector<double> x, y, z;
  explicit Field(std::size_t n = 0) : x(n), y(n), z(n) {}
};

double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

struct Timing {
  double wall_ms = 1e300;  // best of the repetitions: the least disturbed by other load
  double cpu_ms = 0.0;     // mean CPU time of all threads: robust when cores are shared
};

Timing time_evaluation(GravitySolver& solver, const SphereCloud& c, Field& a, int reps) {
  solver.accelerations(c.sources(), a.x.data(), a.y.data(), a.z.data());  // warm-up
  Timing t;
  const double cpu0 = process_cpu_ms();
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    solver.accelerations(c.sources(), a.x.data(), a.y.data(), a.z.data());
    const auto t1 = std::chrono::steady_clock::now();
    t.wall_ms = std::min(t.wall_ms, std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  t.cpu_ms = (process_cpu_ms() - cpu0) / reps;
  return t;
}

// Direct-sum accelerations at the listed targets only.
Field direct_at(const SphereCloud& c, const std::vector<std::size_t>& targets, double G) {
  Field a(targets.size());
  const long nt = static_cast<long>(targets.size());
#pragma omp parallel for schedule(dynamic, 8)
  for (long t = 0; t < nt; ++t) {
    const std::size_t i = targets[t];
    double sx = 0, sy = 0, sz = 0;
    for (std::size_t j = 0; j < c.x.size(); ++j) {
      if (j == i) continue;
      const double dx = c.x[i] - c.x[j], dy = c.y[i] - c.y[j], dz = c.z[i] - c.z[j];
      const double k = c.mass[j] * kernel::force_factor(dx * dx + dy * dy + dz * dz, c.radius[i] + c.radius[j]);
      sx -= k * dx; sy -= k * dy; sz -= k * dz;
    }
    a.x[t] = G * sx; a.y[t] = G * sy; a.z[t] = G * sz;
  }
  return a;
}

Field pick(const Field& a, const std::vector<std::size_t>& targets) {
  Field out(targets.size());
  for (std::size_t t = 0; t < targets.size(); ++t) {
    out.x[t] = a.x[targets[t]]; out.y[t] = a.y[targets[t]]; out.z[t] = a.z[targets[t]];
  }
  return out;
}

// Least-squares slope of log t against log N.
double cost_exponent(const std::vector<double>& n, const std::vector<double>& t) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double k = static_cast<double>(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(n[i]), y = std::log(t[i]);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  const std::vector<std::size_t> sizes = {2000, 20000, 100000};
  const std::vector<double> thetas = {0.3, 0.5, 0.7, 1.0};
  std::printf("bench_gravity: uniform 100 m sphere, dN/dr ~ r^-3, r_max/r_min = 3, packing 0.6;"
              " %d threads, best of %d\n", threads, reps);
  std::printf("%8s %8s %8s %12s %12s %12s %12s\n", "N", "solver", "theta", "wall_ms", "cpu_ms",
              "rms_err", "max_err");

  std::map<double, std::vector<double>> tree_times;
  std::vector<double> direct_n, direct_t;
  for (const std::size_t n : sizes) {
    SphereCloudSpec spec;
    spec.count = n;
    const SphereCloud cloud = make_uniform_sphere_cloud(spec);
    GravityOptions options;
    options.threads = threads;

    std::vector<std::size_t> targets;
    const std::size_t stride = n > 20000 ? n / 2000 : 1;
    for (std::size_t i = 0; i < n; i += stride) targets.push_back(i);
    Field reference;
    Field a(n);
    if (stride == 1) {
      auto direct = make_direct_gravity(options);
      const Timing t = time_evaluation(*direct, cloud, a, n > 5000 ? 1 : reps);
      reference = a;
      direct_n.push_back(static_cast<double>(n));
      direct_t.push_back(t.cpu_ms);
      std::printf("%8zu %8s %8s %12.3f %12.3f %12s %12s\n", n, "direct", "-", t.wall_ms, t.cpu_ms,
                  "0", "0");
    } else {
      reference = direct_at(cloud, targets, options.G);
    }
    for (const double theta : thetas) {
      options.opening_angle = theta;
      auto tree = make_tree_gravity(options);
      const Timing t = time_evaluation(*tree, cloud, a, reps);
      tree_times[theta].push_back(t.cpu_ms);
      const Field sample = stride == 1 ? a : pick(a, targets);
      const ForceError e = relative_force_error(sample.x, sample.y, sample.z, reference.x, reference.y, reference.z);
      std::printf("%8zu %8s %8.2f %12.3f %12.3f %12.3e %12.3e\n", n, "tree", theta, t.wall_ms,
                  t.cpu_ms, e.rms, e.max);
    }
  }
  std::printf("\ncost exponent p (cpu_ms ~ N^p, least squares over N = 2e3, 2e4, 1e5):\n");
  for (const double theta : thetas) {
    std::vector<double> ns(sizes.begin(), sizes.end());
    std::printf("  tree theta %.2f: p = %.2f\n", theta, cost_exponent(ns, tree_times[theta]));
  }
  std::printf("  direct (N = 2e3, 2e4): p = %.2f\n", cost_exponent(direct_n, direct_t));
  return 0;
}
