// Direct O(N^2) summation: the reference the tree is measured against.
// Each target sums over all sources in index order, or id order when the sources have
// ids (no reductions across threads), so the result does not depend on the thread
// count, the schedule or, with ids, the order of the sources.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "dem/engine/gravity/gravity.hpp"
#include "dem/engine/gravity/softened_kernel.hpp"
#include "dem/engine/gravity/source_checks.hpp"

namespace tidalfrag::dem {
namespace {

class DirectGravity final : public GravitySolver {
 public:
  explicit DirectGravity(const GravityOptions& options) : options_(options) {
    detail::check_gravity_options(options_, "direct");
  }

  void accelerations(const GravitySources& s, double* ax, double* ay, double* az) override {
    detail::check_gravity_sources(s, "direct");
    const long n = static_cast<long>(s.n);
    const double G = options_.G;
    const std::uint32_t* by_id = source_order(s);
#pragma omp parallel for schedule(dynamic, 32) num_threads(detail::gravity_threads(options_))
    for (long i = 0; i < n; ++i) {
      const double xi = s.x[i], yi = s.y[i], zi = s.z[i], ri = s.radius[i];
      double sx = 0.0, sy = 0.0, sz = 0.0;
      for (long q = 0; q < n; ++q) {
        const long j = by_id[q];
        if (j == i) continue;
        const double dx = xi - s.x[j], dy = yi - s.y[j], dz = zi - s.z[j];
        const double k = s.mass[j] * kernel::force_factor(dx * dx + dy * dy + dz * dz,
                                                          ri + s.radius[j]);
        sx -= k * dx;
        sy -= k * dy;
        sz -= k * dz;
      }
      ax[i] = G * sx;
      ay[i] = G * sy;
      az[i] = G * sz;
    }
  }

  double potential_energy(const GravitySources& s) override {
    detail::check_gravity_sources(s, "direct");
    const long n = static_cast<long>(s.n);
    // phi_i per target, then a serial sum: a parallel reduction would make the last
    // bits depend on how the threads split the work.
    phi_.assign(s.n, 0.0);
    const std::uint32_t* by_id = source_order(s);
#pragma omp parallel for schedule(dynamic, 32) num_threads(detail::gravity_threads(options_))
    for (long i = 0; i < n; ++i) {
      const double xi = s.x[i], yi = s.y[i], zi = s.z[i], ri = s.radius[i];
      double p = 0.0;
      for (long q = 0; q < n; ++q) {
        const long j = by_id[q];
        if (j == i) continue;
        const double dx = xi - s.x[j], dy = yi - s.y[j], dz = zi - s.z[j];
        p += s.mass[j] * kernel::potential_factor(dx * dx + dy * dy + dz * dz,
                                                  ri + s.radius[j]);
      }
      phi_[i] = p;
    }
    double u = 0.0;
    for (long q = 0; q < n; ++q) u += s.mass[by_id[q]] * phi_[by_id[q]];
    return -0.5 * options_.G * u;
  }

  std::string name() const override { return "direct"; }
  void set_threads(int threads) override { options_.threads = std::max(0, threads); }

 private:
  // The sources' indices in summation order: by id when given, else 0 .. n-1.
  const std::uint32_t* source_order(const GravitySources& s) {
    by_id_.resize(s.n);
    for (std::size_t k = 0; k < s.n; ++k) by_id_[s.id ? s.id[k] : k] = static_cast<std::uint32_t>(k);
    return by_id_.data();
  }

  GravityOptions options_;
  std::vector<double> phi_;
  std::vector<std::uint32_t> by_id_;
};

}  // namespace

std::unique_ptr<GravitySolver> make_direct_gravity(const GravityOptions& options) {
  return std::make_unique<DirectGravity>(options);
}

}  // namespace tidalfrag::dem
