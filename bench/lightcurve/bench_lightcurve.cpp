// Benchmark: the 'Oumuamua light-curve comparison for 100 fragments x 1,000 isotropic
// orientations (the lightcurve stage's default sampling: 4 days of the 2017 apparition
// at 385 samples, a 24 x 12 ellipsoid mesh, 800 periodogram frequencies). Prints wall
// and CPU time, the cost per light curve and the match statistics it computed.
//   bench_lightcurve [--fragments N] [--draws M] [--threads T] [--samples S]
//                    [--longitudes L --latitudes B]
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "core/constants.hpp"
#include "lightcurve/comparison.hpp"
#include "lightcurve/geometry.hpp"

using namespace tidalfrag::lightcurve;

namespace {
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
double uniform(std::uint64_t& s) {  // xorshift64*: a fixed, portable fragment population
  s ^= s >> 12;
  s ^= s << 25;
  s ^= s >> 27;
  return static_cast<double>((s * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}
}  // namespace

int main(int argc, char** argv) {
  int fragments = 100, threads = omp_get_max_threads();
  std::size_t draws = 1000, samples = 385;
  int lon = 24, lat = 12;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const long v = std::atol(argv[i + 1]);
    if (a == "--fragments") fragments = static_cast<int>(v);
    else if (a == "--draws") draws = static_cast<std::size_t>(v);
    else if (a == "--threads") threads = static_cast<int>(v);
    else if (a == "--samples") samples = static_cast<std::size_t>(v);
    else if (a == "--longitudes") lon = static_cast<int>(v);
    else if (a == "--latitudes") lat = static_cast<int>(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const auto g = orbit_geometry(oumuamua_orbit(), julian_date(2017, 10, 25.0), 4 * tidalfrag::constants::day, samples);
  ComparisonSettings s;
  s.draws = draws;
  s.threads = threads;
  s.mesh_longitudes = lon;
  s.mesh_latitudes = lat;
  s.grid = {2.0 / (96 * tidalfrag::constants::hour), 2.0 / (2 * tidalfrag::constants::hour), 800};
  // A fragment population like the flyby's: b/a in [0.3, 1], c/a in [0.15, b/a], rotation
  // index in [-1, 1], effective spin periods 4-20 h.
  std::uint64_t state = 0x9E3779B97F4A7C15ULL;
  std::vector<BodyModel> bodies;
  for (int k = 0; k < fragments; ++k) {
    const double ba = 0.3 + 0.7 * uniform(state);
    const double ca = 0.15 + (ba - 0.15) * uniform(state);
    const double lambda = -1.0 + 2.0 * uniform(state);
    const double period = (4.0 + 16.0 * uniform(state)) * tidalfrag::constants::hour;
    bodies.push_back(ideal_body("f" + std::to_string(k), ba, ca, lambda, period));
  }
  const EllipsoidMesh probe(1, 0.5, 0.3, lon, lat);
  std::printf("bench_lightcurve: %d fragments x %zu orientations, %zu samples over 4 d, %zu facets, "
              "%zu periodogram frequencies, %d threads\n",
              fragments, draws, samples, probe.facets(), s.grid.count, threads);
  const double c0 = cpu_seconds();
  const auto w0 = std::chrono::steady_clock::now();
  double match = 0, amp = 0, median_sum = 0;
  for (int k = 0; k < fragments; ++k) {
    const auto r = compare_body(bodies[k], g, s, static_cast<std::uint64_t>(k));
    match += r.fraction_match;
    amp += r.fraction_amplitude;
    median_sum += r.amplitude_p50;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const double cpu = cpu_seconds() - c0;
  const double curves = static_cast<double>(fragments) * static_cast<double>(draws);
  std::printf("wall %.2f s, cpu %.2f s, %.1f us cpu per light curve (%.3f us per sample)\n", wall, cpu,
              1e6 * cpu / curves, 1e6 * cpu / (curves * samples));
  std::printf("mean over fragments: P(amp >= 2.5 mag) = %.4f, P(match) = %.4f, median amplitude %.3f mag\n",
              amp / fragments, match / fragments, median_sum / fragments);
  return 0;
}
