#include "dem/engine/contact_engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace tidalfrag::dem {
namespace {

using contact::cross;

// Pairs are processed in batches of kBatch: a scalar pass gathers the touching pairs'
// particle data, pair constants and history into contiguous batch arrays (and zeroes
// the outputs and history of pairs that do not touch), a branch-free pass over the batch
// computes the forces (the compiler vectorises it; the arithmetic per pair is that of a
// scalar loop, so results do not depend on the vector width), and a scalar pass writes
// the forces and history back.
constexpr std::size_t kBatch = 32;

using Registry = contact::Registry;
constexpr int kHistory = Registry::history_width;
constexpr int kConstants = Registry::constant_width;

struct Batch {
  std::uint32_t pair[kBatch];
  // Inputs: centre offset j - i, radii, v_i - v_j, spins, predicted a_i - a_j, alphas.
  double ex[kBatch], ey[kBatch], ez[kBatch], ri[kBatch], rj[kBatch];
  double dvx[kBatch], dvy[kBatch], dvz[kBatch];
  double wix[kBatch], wiy[kBatch], wiz[kBatch], wjx[kBatch], wjy[kBatch], wjz[kBatch];
  double dax[kBatch], day[kBatch], daz[kBatch];
  double aix[kBatch], aiy[kBatch], aiz[kBatch], ajx[kBatch], ajy[kBatch], ajz[kBatch];
  double rr[kBatch];
  // The pieces' per-pair constants and history (in and out), registry order.
  double constant[kConstants > 0 ? kConstants : 1][kBatch];
  double history[kHistory > 0 ? kHistory : 1][kBatch];
  // Outputs: force on i, torque on i, torque on j, overlap fraction.
  double f[9][kBatch];
  double fraction[kBatch];
};

// One instance per normal law and set of optional pieces: each piece enters only when
// it is on (Registry::for_each_active, resolved at compile time), so a piece that is
// off costs nothing in the hot loop. n points from the pair's first particle (i) to its
// second (j); the contact point sits l_i = r_i - x/2 from i and l_j = r_j - x/2 from j,
// so l_i + l_j equals the centre distance and the pair's torques conserve angular
// momentum exactly.
template <std::size_t Law, unsigned Mask>
void batch_forces(const ContactEngine::Model& model, Batch& b, std::size_t count, double dt, double hp) {
  constexpr bool kReducedRadius = Registry::needs_reduced_radius(Law, Mask);
#pragma GCC ivdep
  for (std::size_t q = 0; q < count; ++q) {
    contact::PairKinematics k;
    const double ex = b.ex[q], ey = b.ey[q], ez = b.ez[q];
    const double d2 = ex * ex + ey * ey + ez * ez;
    k.ri = b.ri[q];
    k.rj = b.rj[q];
    k.s = k.ri + k.rj;
    const double d = std::sqrt(d2);
    const double inv_d = 1.0 / d;
    k.n[0] = ex * inv_d;
    k.n[1] = ey * inv_d;
    k.n[2] = ez * inv_d;
    const double* n = k.n;
    k.overlap = k.s - d;
    b.fraction[q] = k.overlap / std::min(k.ri, k.rj);
    k.li = k.ri - 0.5 * k.overlap;
    k.lj = k.rj - 0.5 * k.overlap;
    const double li = k.li, lj = k.lj;
    const double wi[3] = {b.wix[q], b.wiy[q], b.wiz[q]};
    const double wj[3] = {b.wjx[q], b.wjy[q], b.wjz[q]};
    // Velocity of i's surface relative to j's at the contact point.
    const double wsum[3] = {li * wi[0] + lj * wj[0], li * wi[1] + lj * wj[1], li * wi[2] + lj * wj[2]};
    double wxn[3];
    cross(wsum, n, wxn);
    k.vc[0] = b.dvx[q] + wxn[0];
    k.vc[1] = b.dvy[q] + wxn[1];
    k.vc[2] = b.dvz[q] + wxn[2];
    k.approach = k.vc[0] * n[0] + k.vc[1] * n[1] + k.vc[2] * n[2];
    // Dashpots act on the velocities predicted to the end of the step (v + a_old dt/2):
    // the half-step velocities lag by dt/2 and would bias the restitution by ~2% at
    // 30 steps per contact. Spring histories integrate the half-step velocities.
    k.vd[0] = k.vc[0];
    k.vd[1] = k.vc[1];
    k.vd[2] = k.vc[2];
    const double wpi[3] = {b.aix[q], b.aiy[q], b.aiz[q]}, wpj[3] = {b.ajx[q], b.ajy[q], b.ajz[q]};
    if (hp != 0.0) {
      const double wps[3] = {li * wpi[0] + lj * wpj[0], li * wpi[1] + lj * wpj[1], li * wpi[2] + lj * wpj[2]};
      double wpn[3];
      cross(wps, n, wpn);
      k.vd[0] += hp * (b.dax[q] + wpn[0]);
      k.vd[1] += hp * (b.day[q] + wpn[1]);
      k.vd[2] += hp * (b.daz[q] + wpn[2]);
    }
    k.approach_d = k.vd[0] * n[0] + k.vd[1] * n[1] + k.vd[2] * n[2];
    // Relative spin (rolling, twisting), half step and predicted.
    for (int a = 0; a < 3; ++a) k.wrel[a] = k.wd[a] = wi[a] - wj[a];
    if (hp != 0.0)
      for (int a = 0; a < 3; ++a) k.wd[a] += hp * (wpi[a] - wpj[a]);
    k.reduced_radius = kReducedRadius ? b.rr[q] : 0.0;  // R_r = r_i r_j / (r_i + r_j)

    // The pieces in registry order: the normal law first (|F_N| for the caps), then the
    // optional pieces, each with its slice of the constants and the history.
    contact::PairLoad load;
    Registry::for_each_active<Law, Mask>([&](auto piece) {
      constexpr std::size_t i = decltype(piece)::value;
      using Piece = Registry::Piece<i>;
      constexpr int co = Registry::constant_offset(i), ho = Registry::history_offset(i);
      double c[Piece::constant_count > 0 ? Piece::constant_count : 1];
      double h[Piece::history_width > 0 ? Piece::history_width : 1];
      for (int m = 0; m < Piece::constant_count; ++m) c[m] = b.constant[co + m][q];
      for (int m = 0; m < Piece::history_width; ++m) h[m] = b.history[ho + m][q];
      std::get<i>(model).apply(k, c, h, dt, load);
      for (int m = 0; m < Piece::history_width; ++m) b.history[ho + m][q] = h[m];
    });
    for (int a = 0; a < 3; ++a) {
      b.f[a][q] = load.fn * n[a] + load.ft[a];
      b.f[3 + a][q] = load.ti[a];
      b.f[6 + a][q] = load.tj[a];
    }
  }
}

template <std::size_t Law, unsigned Mask>
double pair_kernel(const ContactEngine::Model& model, const ContactEngine::PairConstants& pc,
                   const ParticleArrays& p, const NeighbourList& list, ContactHistory& h,
                   std::uint8_t* touched, double dt,
                   const ContactEngine::Predictor& pr, double* buffer, std::size_t begin, std::size_t end) {
  constexpr bool kReducedRadius = Registry::needs_reduced_radius(Law, Mask);
  double max_fraction = 0.0;
  Batch b;
  for (std::size_t b0 = begin; b0 < end; b0 += kBatch) {
    const std::size_t b1 = std::min(end, b0 + kBatch);
    std::size_t count = 0;
    for (std::size_t k = b0; k < b1; ++k) {
      const std::uint32_t i = list.first[k], j = list.second[k];
      const double ex = p.x[j] - p.x[i], ey = p.y[j] - p.y[i], ez = p.z[j] - p.z[i];
      const double d2 = ex * ex + ey * ey + ez * ez;
      const double ri = p.radius[i], rj = p.radius[j];
      const double s = ri + rj;
      if (d2 >= s * s) {
        // A pair apart now and at the last step has a zero entry and history already.
        if (!touched[k]) continue;
        touched[k] = 0;
        double* out = buffer + 9 * k;
        for (int q = 0; q < 9; ++q) out[q] = 0.0;
        Registry::for_each_active<Law, Mask>([&](auto piece) {
          constexpr std::size_t pi = decltype(piece)::value;
          constexpr int ho = Registry::history_offset(pi);
          for (int m = 0; m < Registry::Piece<pi>::history_width; ++m) h.column[ho + m][k] = 0.0;
        });
        continue;
      }
      touched[k] = 1;
      const std::size_t q = count++;
      b.pair[q] = static_cast<std::uint32_t>(k);
      b.ex[q] = ex; b.ey[q] = ey; b.ez[q] = ez;
      b.ri[q] = ri; b.rj[q] = rj;
      b.dvx[q] = p.vx[i] - p.vx[j]; b.dvy[q] = p.vy[i] - p.vy[j]; b.dvz[q] = p.vz[i] - p.vz[j];
      b.wix[q] = p.wx[i]; b.wiy[q] = p.wy[i]; b.wiz[q] = p.wz[i];
      b.wjx[q] = p.wx[j]; b.wjy[q] = p.wy[j]; b.wjz[q] = p.wz[j];
      if (pr.h != 0.0) {
        b.dax[q] = pr.ax[i] - pr.ax[j]; b.day[q] = pr.ay[i] - pr.ay[j]; b.daz[q] = pr.az[i] - pr.az[j];
        b.aix[q] = pr.alx[i]; b.aiy[q] = pr.aly[i]; b.aiz[q] = pr.alz[i];
        b.ajx[q] = pr.alx[j]; b.ajy[q] = pr.aly[j]; b.ajz[q] = pr.alz[j];
      }
      if constexpr (kReducedRadius) b.rr[q] = pc.reduced_radius[k];
      Registry::for_each_active<Law, Mask>([&](auto piece) {
        constexpr std::size_t pi = decltype(piece)::value;
        using Piece = Registry::Piece<pi>;
        constexpr int co = Registry::constant_offset(pi), ho = Registry::history_offset(pi);
        for (int m = 0; m < Piece::constant_count; ++m) b.constant[co + m][q] = pc.column[co + m][k];
        for (int m = 0; m < Piece::history_width; ++m) b.history[ho + m][q] = h.column[ho + m][k];
      });
    }
    if (pr.h == 0.0)
      for (std::size_t q = 0; q < count; ++q)
        b.dax[q] = b.day[q] = b.daz[q] = b.aix[q] = b.aiy[q] = b.aiz[q] = b.ajx[q] = b.ajy[q] = b.ajz[q] = 0.0;
    batch_forces<Law, Mask>(model, b, count, dt, pr.h);
    for (std::size_t q = 0; q < count; ++q) {
      const std::size_t k = b.pair[q];
      double* out = buffer + 9 * k;
      for (int a = 0; a < 9; ++a) out[a] = b.f[a][q];
      max_fraction = std::max(max_fraction, b.fraction[q]);
      Registry::for_each_active<Law, Mask>([&](auto piece) {
        constexpr std::size_t pi = decltype(piece)::value;
        constexpr int ho = Registry::history_offset(pi);
        for (int m = 0; m < Registry::Piece<pi>::history_width; ++m) h.column[ho + m][k] = b.history[ho + m][q];
      });
    }
  }
  return max_fraction;
}

// Every instance, indexed law * mask_count + mask.
template <std::size_t... K>
constexpr std::array<ContactEngine::Kernel, sizeof...(K)> make_kernels(std::index_sequence<K...>) {
  return {&pair_kernel<K / Registry::mask_count, static_cast<unsigned>(K % Registry::mask_count)>...};
}
constexpr auto kKernels = make_kernels(std::make_index_sequence<Registry::law_count * Registry::mask_count>{});

}  // namespace

void ContactHistory::resize(std::size_t n) {
  for (auto& v : column) v.assign(n, 0.0);
}

bool ContactHistory::held(std::size_t k) const {
  for (const auto& v : column)
    if (v[k] != 0.0) return true;
  return false;
}

ContactEngine::ContactEngine(const ResolvedMaterial& material, const DemEffects& effects,
                             double skin, int threads)
    : skin_(skin), threads_(std::max(1, threads)) {
  bool known = false;
  Registry::for_each([&](auto piece) {
    constexpr std::size_t i = decltype(piece)::value;
    using Piece = Registry::Piece<i>;
    std::get<i>(model_) = Piece::from(material);
    if constexpr (i < Registry::law_count) {
      if (material.input.normal_law == Piece::name) {
        law_ = i;
        known = true;
      }
    } else if (effects.has(Piece::effect)) {
      mask_ |= 1u << (i - Registry::law_count);
    }
  });
  if (!known) throw std::invalid_argument("ContactEngine: unknown normal law '" + material.input.normal_law + "'");
  select_kernel();
}

void ContactEngine::select_kernel() { kernel_ = kKernels[law_ * Registry::mask_count + mask_]; }

void ContactEngine::set_cohesion(double c_p) {
  constexpr std::size_t i = Registry::index_of<contact::Cohesion>();
  // Switched on without a rebuild: it must need no per-pair constants.
  static_assert(contact::Cohesion::constant_count == 0 && !contact::Cohesion::needs_reduced_radius);
  std::get<i>(model_).c_p = c_p;
  mask_ |= 1u << (i - Registry::law_count);
  select_kernel();
}

void ContactEngine::set_threads(int threads) {
  threads_ = std::max(1, threads);
  list_.set_threads(threads_);
}

void ContactEngine::rebuild(const ParticleArrays& p, const std::vector<std::uint32_t>& ids) {
  list_.build(p, skin_, threads_, ids.data());
  const std::size_t np = list_.pair_count();
  history_.resize(np);
  buffer_.assign(9 * np, 0.0);
  touched_.assign(np, 1);  // restore_history may fill any pair's history
  resolve_pair_constants(p);
  ++rebuilds_;
}

void ContactEngine::resolve_pair_constants(const ParticleArrays& p) {
  // Per-pair constants of the pieces (reduced mass, radius and inertia enter only
  // through these), fixed while the list stands: the hot loop does no division or
  // square root for them.
  const std::size_t np = list_.pair_count();
  PairConstants& pc = pair_constants_;
  Registry::for_each([&](auto piece) {
    constexpr std::size_t i = decltype(piece)::value;
    constexpr int co = Registry::constant_offset(i);
    for (int m = 0; m < Registry::Piece<i>::constant_count; ++m) pc.column[co + m].resize(active(i) ? np : 0);
  });
  const bool reduced_radius = Registry::needs_reduced_radius(law_, mask_);
  pc.reduced_radius.resize(reduced_radius ? np : 0);
  const Model& model = model_;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = list_.first[k], j = list_.second[k];
    const double mi = p.mass[i], mj = p.mass[j];
    const double ri = p.radius[i], rj = p.radius[j];
    const double Ii = p.inertia[i], Ij = p.inertia[j];
    const contact::PairProperties pair{mi * mj / (mi + mj), ri * rj / (ri + rj), Ii * Ij / (Ii + Ij)};
    if (reduced_radius) pc.reduced_radius[k] = pair.reduced_radius;
    Registry::for_each_on(law_, mask_, [&](auto piece) {
      constexpr std::size_t pi = decltype(piece)::value;
      using Piece = Registry::Piece<pi>;
      constexpr int co = Registry::constant_offset(pi);
      double c[Piece::constant_count > 0 ? Piece::constant_count : 1];
      std::get<pi>(model).pair_constants(pair, c);
      for (int m = 0; m < Piece::constant_count; ++m) pc.column[co + m][k] = c[m];
    });
  }
}

ContactState ContactEngine::state(const std::vector<std::uint32_t>& ids, bool sorted) const {
  const std::size_t np = list_.pair_count();
  const ContactHistory& g = history_;
  const auto held = [&](std::size_t k) { return g.held(k); };
  // The pairs that hold a history, in list order, found in parallel: fixed chunks are
  // counted, their counts summed in order, and each chunk fills its own range (this runs
  // at every neighbour rebuild, over every listed pair).
  constexpr std::size_t kChunks = 64;
  std::vector<std::size_t> start(kChunks + 1, 0);
  const auto chunk_begin = [&](std::size_t c) { return np * c / kChunks; };
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t c = 0; c < kChunks; ++c) {
    std::size_t n = 0;
    for (std::size_t k = chunk_begin(c); k < chunk_begin(c + 1); ++k) n += held(k);
    start[c + 1] = n;
  }
  for (std::size_t c = 0; c < kChunks; ++c) start[c + 1] += start[c];
  const std::size_t m = start[kChunks];
  std::vector<std::uint32_t> order(m);
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t c = 0; c < kChunks; ++c) {
    std::size_t q = start[c];
    for (std::size_t k = chunk_begin(c); k < chunk_begin(c + 1); ++k)
      if (held(k)) order[q++] = static_cast<std::uint32_t>(k);
  }
  if (sorted) {
    const auto key = [&](std::uint32_t k) {
      return (std::uint64_t{ids[list_.first[k]]} << 32) | ids[list_.second[k]];
    };
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  }
  ContactState out;
  out.first.resize(m);
  out.second.resize(m);
  out.history.resize(m);
  ContactHistory& h = out.history;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t q = 0; q < m; ++q) {
    const std::uint32_t k = order[q];
    out.first[q] = ids[list_.first[k]];
    out.second[q] = ids[list_.second[k]];
    for (int c = 0; c < ContactHistory::width; ++c) h.column[c][q] = g.column[c][k];
  }
  return out;
}

void ContactEngine::restore_history(const ContactState& s, const std::vector<std::uint32_t>& ids) {
  // The carried pairs bucketed by their first id (a counting sort, O(N + pairs)); each
  // pair of the list then looks for its partner among a handful of entries.
  const std::size_t n = ids.size(), m = s.first.size();
  std::vector<std::uint32_t> start(n + 1, 0), entry(m);
  for (std::size_t q = 0; q < m; ++q) {
    if (s.first[q] >= s.second[q] || s.second[q] >= n)
      throw std::invalid_argument("contact history: pair (" + std::to_string(s.first[q]) + ", " +
                                  std::to_string(s.second[q]) + ") is not (lower id, higher id) of " +
                                  std::to_string(n) + " particles");
    ++start[s.first[q] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t q = 0; q < m; ++q) entry[fill[s.first[q]]++] = static_cast<std::uint32_t>(q);
  const ContactHistory& old = s.history;
  const std::size_t np = list_.pair_count();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t a = ids[list_.first[k]], b = ids[list_.second[k]];
    for (std::uint32_t e = start[a]; e < start[a + 1]; ++e) {
      const std::uint32_t q = entry[e];
      if (s.second[q] != b) continue;
      for (int c = 0; c < ContactHistory::width; ++c) history_.column[c][k] = old.column[c][q];
      break;
    }
  }
}

double ContactEngine::compute(const ParticleArrays& p, double dt, double* ax, double* ay,
                              double* az, double* alx, double* aly, double* alz) {
  // ax.. still hold the previous step's accelerations: they predict the velocities.
  const Predictor pr{ax, ay, az, alx, aly, alz, 0.5 * dt};
  const std::size_t np = list_.pair_count();
  const std::size_t n = p.size();
  double max_fraction = 0.0;
  double* buf = buffer_.data();
#pragma omp parallel num_threads(threads_) reduction(max : max_fraction)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::size_t begin = np * t / nt, end = np * (t + 1) / nt;
    max_fraction = kernel_(model_, pair_constants_, p, list_, history_, touched_.data(), dt, pr, buf, begin, end);
#pragma omp barrier
    // Gather in the fixed CSR order: the sums do not depend on the schedule.
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      double f0 = 0, f1 = 0, f2 = 0, t0 = 0, t1 = 0, t2 = 0;
      for (std::uint32_t e = list_.offset[i]; e < list_.offset[i + 1]; ++e) {
        const std::uint32_t entry = list_.incident[e];
        const double* b = buf + 9 * static_cast<std::size_t>(entry & ~NeighbourList::second_flag);
        if (entry & NeighbourList::second_flag) {
          f0 -= b[0]; f1 -= b[1]; f2 -= b[2];
          t0 += b[6]; t1 += b[7]; t2 += b[8];
        } else {
          f0 += b[0]; f1 += b[1]; f2 += b[2];
          t0 += b[3]; t1 += b[4]; t2 += b[5];
        }
      }
      const double inv_m = 1.0 / p.mass[i], inv_I = 1.0 / p.inertia[i];
      ax[i] = f0 * inv_m; ay[i] = f1 * inv_m; az[i] = f2 * inv_m;
      alx[i] = t0 * inv_I; aly[i] = t1 * inv_I; alz[i] = t2 * inv_I;
    }
  }
  return max_fraction;
}

ContactSummary ContactEngine::summary(const ParticleArrays& p, const std::uint32_t* ids) const {
  // Each touching pair's values first, then the sums in the order of the pairs' caller
  // ids when given: the list runs in slot order, which depends on when it was built
  // (a resumed run rebuilds it at the restart), so a sum in list order would differ in
  // the last bits between a resumed run and an uninterrupted one.
  struct Touching {
    std::uint64_t key;
    double fraction, spring, cohesive;
    std::uint32_t i, j;
  };
  std::vector<Touching> touching;
  const Model& c = model_;
  const ContactHistory& h = history_;
  for (std::size_t k = 0; k < list_.pair_count(); ++k) {
    const std::uint32_t i = list_.first[k], j = list_.second[k];
    const double ex = p.x[j] - p.x[i], ey = p.y[j] - p.y[i], ez = p.z[j] - p.z[i];
    const double ri = p.radius[i], rj = p.radius[j];
    const double d = std::sqrt(ex * ex + ey * ey + ez * ez);
    const double overlap = ri + rj - d;
    if (overlap <= 0.0) continue;
    const contact::PairGeometry g{ri, rj, overlap, ri * rj / (ri + rj)};
    double spring = 0.0, cohesive = 0.0;
    Registry::for_each_on(law_, mask_, [&](auto piece) {
      constexpr std::size_t pi = decltype(piece)::value;
      using Piece = Registry::Piece<pi>;
      constexpr int ho = Registry::history_offset(pi);
      double hist[Piece::history_width > 0 ? Piece::history_width : 1];
      for (int m = 0; m < Piece::history_width; ++m) hist[m] = h.column[ho + m][k];
      const double e = std::get<pi>(c).energy(g, hist);
      (Piece::energy_account == contact::EnergyAccount::cohesion ? cohesive : spring) += e;
    });
    const std::uint64_t key = ids ? (std::uint64_t{ids[i]} << 32) | ids[j] : k;
    touching.push_back({key, overlap / std::min(ri, rj), spring, cohesive, i, j});
  }
  if (ids)
    std::sort(touching.begin(), touching.end(), [](const Touching& a, const Touching& b) { return a.key < b.key; });
  ContactSummary s;
  for (const Touching& t : touching) {
    ++s.contacts;
    s.sum_overlap_fraction += t.fraction;
    if (t.fraction > s.max_overlap_fraction) {
      s.max_overlap_fraction = t.fraction;
      s.max_i = t.i;
      s.max_j = t.j;
    }
    s.spring_energy += t.spring;
    s.cohesion_energy += t.cohesive;
  }
  return s;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> ContactEngine::touching_pairs(
    const ParticleArrays& p) const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t k = 0; k < list_.pair_count(); ++k) {
    const std::uint32_t i = list_.first[k], j = list_.second[k];
    const double ex = p.x[j] - p.x[i], ey = p.y[j] - p.y[i], ez = p.z[j] - p.z[i];
    const double s = p.radius[i] + p.radius[j];
    if (ex * ex + ey * ey + ez * ez < s * s) out.emplace_back(i, j);
  }
  return out;
}

}  // namespace tidalfrag::dem
