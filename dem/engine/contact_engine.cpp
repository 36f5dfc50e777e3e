#include "dem/engine/contact_engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>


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

struct Batch {
  std::uint32_t pair[kBatch];
  // Inputs: centre offset j - i, radii, v_i - v_j, spins, predicted a_i - a_j, alphas.
  double ex[kBatch], ey[kBatch], ez[kBatch], ri[kBatch], rj[kBatch];
  double dvx[kBatch], dvy[kBatch], dvz[kBatch];
  double wix[kBatch], wiy[kBatch], wiz[kBatch], wjx[kBatch], wjy[kBatch], wjz[kBatch];
  double dax[kBatch], day[kBatch], daz[kBatch];
  double aix[kBatch], aiy[kBatch], aiz[kBatch], ajx[kBatch], ajy[kBatch], ajz[kBatch];
  double c_n[kBatch], c_s[kBatch], c_r[kBatch], c_t[kBatch], rr[kBatch];
  // History (in and out).
  double sx[kBatch], sy[kBatch], sz[kBatch], rx[kBatch], ry[kBatch], rz[kBatch], tw[kBatch];
  // Outputs: force on i, torque on i, torque on j, overlap fraction.
  double f[9][kBatch];
  double fraction[kBatch];
};

// One instance per set of components: each piece of dem/engine/contact/ enters only when its
// effect is on (if constexpr), so an effect that is off costs nothing in the hot loop.
// n points from the pair's first particle (i) to its second (j); the contact point sits
// l_i = r_i - x/2 from i and l_j = r_j - x/2 from j, so l_i + l_j equals the centre
// distance and the pair's torques conserve angular momentum exactly.
template <bool Friction, bool Rolling, bool Twisting, bool Cohesion>
void batch_forces(const ContactEngine::Model& c, Batch& b, std::size_t count, double dt, double hp) {
#pragma GCC ivdep
  for (std::size_t q = 0; q < count; ++q) {
    const double ex = b.ex[q], ey = b.ey[q], ez = b.ez[q];
    const double d2 = ex * ex + ey * ey + ez * ez;
    const double ri = b.ri[q], rj = b.rj[q];
    const double s = ri + rj;
    const double d = std::sqrt(d2);
    const double inv_d = 1.0 / d;
    const double n[3] = {ex * inv_d, ey * inv_d, ez * inv_d};
    const double overlap = s - d;
    b.fraction[q] = overlap / std::min(ri, rj);
    const double li = ri - 0.5 * overlap, lj = rj - 0.5 * overlap;
    const double wi[3] = {b.wix[q], b.wiy[q], b.wiz[q]};
    const double wj[3] = {b.wjx[q], b.wjy[q], b.wjz[q]};
    // Velocity of i's surface relative to j's at the contact point.
    const double wsum[3] = {li * wi[0] + lj * wj[0], li * wi[1] + lj * wj[1], li * wi[2] + lj * wj[2]};
    double wxn[3];
    cross(wsum, n, wxn);
    const double vc[3] = {b.dvx[q] + wxn[0], b.dvy[q] + wxn[1], b.dvz[q] + wxn[2]};
    const double approach = vc[0] * n[0] + vc[1] * n[1] + vc[2] * n[2];
    // Dashpots act on the velocities predicted to the end of the step (v + a_old dt/2):
    // the half-step velocities lag by dt/2 and would bias the restitution by ~2% at
    // 30 steps per contact. Spring histories integrate the half-step velocities.
    double vd[3] = {vc[0], vc[1], vc[2]};
    const double wpi[3] = {b.aix[q], b.aiy[q], b.aiz[q]}, wpj[3] = {b.ajx[q], b.ajy[q], b.ajz[q]};
    if (hp != 0.0) {
      const double wps[3] = {li * wpi[0] + lj * wpj[0], li * wpi[1] + lj * wpj[1], li * wpi[2] + lj * wpj[2]};
      double wpn[3];
      cross(wps, n, wpn);
      vd[0] += hp * (b.dax[q] + wpn[0]);
      vd[1] += hp * (b.day[q] + wpn[1]);
      vd[2] += hp * (b.daz[q] + wpn[2]);
    }
    const double approach_d = vd[0] * n[0] + vd[1] * n[1] + vd[2] * n[2];

    // Normal spring-dashpot, pushing i away from j.
    const double normal = c.normal.force(overlap, b.c_n[q], approach_d);
    const double normal_magnitude = std::fabs(normal);
    double fn = -normal;  // along n, on i
    if constexpr (Cohesion) fn += c.cohesion.force(ri, rj, s);
    double f[3] = {fn * n[0], fn * n[1], fn * n[2]};
    double ti[3] = {0.0, 0.0, 0.0}, tj[3] = {0.0, 0.0, 0.0};

    if constexpr (Friction) {
      const double ut[3] = {vc[0] - approach * n[0], vc[1] - approach * n[1], vc[2] - approach * n[2]};
      const double ud[3] = {vd[0] - approach_d * n[0], vd[1] - approach_d * n[1], vd[2] - approach_d * n[2]};
      double sp[3] = {b.sx[q], b.sy[q], b.sz[q]};
      double ft[3];
      c.tangential.force(n, ut, ud, b.c_s[q], normal_magnitude, dt, sp, ft);
      b.sx[q] = sp[0];
      b.sy[q] = sp[1];
      b.sz[q] = sp[2];
      for (int a = 0; a < 3; ++a) f[a] += ft[a];
      contact::TangentialSpring::torques(n, ft, li, lj, ti, tj);
    }

    if constexpr (Rolling || Twisting) {
      const double rr = b.rr[q];  // R_r = r_i r_j / (r_i + r_j)
      const double wrel[3] = {wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2]};
      const double wn = wrel[0] * n[0] + wrel[1] * n[1] + wrel[2] * n[2];
      double wd[3] = {wrel[0], wrel[1], wrel[2]};
      if (hp != 0.0) {
        wd[0] += hp * (wpi[0] - wpj[0]);
        wd[1] += hp * (wpi[1] - wpj[1]);
        wd[2] += hp * (wpi[2] - wpj[2]);
      }
      const double wdn = wd[0] * n[0] + wd[1] * n[1] + wd[2] * n[2];
      if constexpr (Rolling) {
        const double wr[3] = {wrel[0] - wn * n[0], wrel[1] - wn * n[1], wrel[2] - wn * n[2]};
        const double wrd[3] = {wd[0] - wdn * n[0], wd[1] - wdn * n[1], wd[2] - wdn * n[2]};
        double th[3] = {b.rx[q], b.ry[q], b.rz[q]};
        double m[3];
        c.rolling.torque(n, wr, wrd, rr, b.c_r[q], normal_magnitude, dt, th, m);
        b.rx[q] = th[0];
        b.ry[q] = th[1];
        b.rz[q] = th[2];
        for (int a = 0; a < 3; ++a) {
          ti[a] += m[a];
          tj[a] -= m[a];
        }
      }
      if constexpr (Twisting) {
        double th = b.tw[q];
        const double m = c.twisting.torque(wn, wdn, rr, b.c_t[q], normal_magnitude, dt, th);
        b.tw[q] = th;
        for (int a = 0; a < 3; ++a) {
          ti[a] += m * n[a];
          tj[a] -= m * n[a];
        }
      }
    }
    b.f[0][q] = f[0]; b.f[1][q] = f[1]; b.f[2][q] = f[2];
    b.f[3][q] = ti[0]; b.f[4][q] = ti[1]; b.f[5][q] = ti[2];
    b.f[6][q] = tj[0]; b.f[7][q] = tj[1]; b.f[8][q] = tj[2];
  }
}

template <bool Friction, bool Rolling, bool Twisting, bool Cohesion>
double pair_kernel(const ContactEngine::Model& c, const ContactEngine::PairConstants& pc,
                   const ParticleArrays& p, const NeighbourList& list, ContactHistory& h,
                   std::uint8_t* touched, double dt,
                   const ContactEngine::Predictor& pr, double* buffer, std::size_t begin, std::size_t end) {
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
        if constexpr (Friction) h.sx[k] = h.sy[k] = h.sz[k] = 0.0;
        if constexpr (Rolling) h.rx[k] = h.ry[k] = h.rz[k] = 0.0;
        if constexpr (Twisting) h.twist[k] = 0.0;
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
      b.c_n[q] = pc.normal_dashpot[k];
      if constexpr (Friction) {
        b.c_s[q] = pc.tangential_dashpot[k];
        b.sx[q] = h.sx[k]; b.sy[q] = h.sy[k]; b.sz[q] = h.sz[k];
      }
      if constexpr (Rolling || Twisting) b.rr[q] = pc.reduced_radius[k];
      if constexpr (Rolling) {
        b.c_r[q] = pc.rolling_dashpot[k];
        b.rx[q] = h.rx[k]; b.ry[q] = h.ry[k]; b.rz[q] = h.rz[k];
      }
      if constexpr (Twisting) {
        b.c_t[q] = pc.twisting_dashpot[k];
        b.tw[q] = h.twist[k];
      }
    }
    if (pr.h == 0.0)
      for (std::size_t q = 0; q < count; ++q)
        b.dax[q] = b.day[q] = b.daz[q] = b.aix[q] = b.aiy[q] = b.aiz[q] = b.ajx[q] = b.ajy[q] = b.ajz[q] = 0.0;
    batch_forces<Friction, Rolling, Twisting, Cohesion>(c, b, count, dt, pr.h);
    for (std::size_t q = 0; q < count; ++q) {
      const std::size_t k = b.pair[q];
      double* out = buffer + 9 * k;
      for (int a = 0; a < 9; ++a) out[a] = b.f[a][q];
      max_fraction = std::max(max_fraction, b.fraction[q]);
      if constexpr (Friction) {
        h.sx[k] = b.sx[q]; h.sy[k] = b.sy[q]; h.sz[k] = b.sz[q];
      }
      if constexpr (Rolling) {
        h.rx[k] = b.rx[q]; h.ry[k] = b.ry[q]; h.rz[k] = b.rz[q];
      }
      if constexpr (Twisting) h.twist[k] = b.tw[q];
    }
  }
  return max_fraction;
}

template <bool F, bool R, bool T>
auto pick_cohesion(bool c) {
  return c ? &pair_kernel<F, R, T, true> : &pair_kernel<F, R, T, false>;
}
template <bool F, bool R>
auto pick_twisting(bool t, bool c) {
  return t ? pick_cohesion<F, R, true>(c) : pick_cohesion<F, R, false>(c);
}
template <bool F>
auto pick_rolling(bool r, bool t, bool c) {
  return r ? pick_twisting<F, true>(t, c) : pick_twisting<F, false>(t, c);
}

}  // namespace

void ContactHistory::resize(std::size_t n) {
  for (auto* v : {&sx, &sy, &sz, &rx, &ry, &rz, &twist}) v->assign(n, 0.0);
}

ContactEngine::ContactEngine(const ResolvedMaterial& material, ContactComponents components,
                             double skin, int threads)
    : components_(components), skin_(skin), threads_(std::max(1, threads)) {
  const MaterialParameters& in = material.input;
  const contact::ViscousDamping normal_damping(in.eps_N), slip_damping(in.eps_S);
  model_.normal = {material.k_N, normal_damping};
  model_.tangential = {material.k_S, in.mu_S, slip_damping};
  model_.rolling = {material.k_N, in.mu_R, in.beta, slip_damping};
  model_.twisting = {material.k_S, in.mu_T, in.mu_S, in.beta, slip_damping};
  model_.cohesion = {in.cohesion, in.beta};
  kernel_ = components.friction
                ? pick_rolling<true>(components.rolling, components.twisting, components.cohesion)
                : pick_rolling<false>(components.rolling, components.twisting, components.cohesion);
}

void ContactEngine::set_cohesion(double c_p) {
  model_.cohesion.c_p = c_p;
  if (!components_.cohesion) {
    components_.cohesion = true;
    kernel_ = components_.friction
                  ? pick_rolling<true>(components_.rolling, components_.twisting, true)
                  : pick_rolling<false>(components_.rolling, components_.twisting, true);
  }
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
  pc.normal_dashpot.resize(np);
  pc.reduced_radius.resize(components_.rolling || components_.twisting ? np : 0);
  pc.tangential_dashpot.resize(components_.friction ? np : 0);
  pc.rolling_dashpot.resize(components_.rolling ? np : 0);
  pc.twisting_dashpot.resize(components_.twisting ? np : 0);
  const Model& c = model_;
  const ContactComponents cc = components_;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = list_.first[k], j = list_.second[k];
    const double mi = p.mass[i], mj = p.mass[j];
    const double mu = mi * mj / (mi + mj);
    pc.normal_dashpot[k] = c.normal.dashpot(mu);
    if (cc.friction) pc.tangential_dashpot[k] = c.tangential.dashpot(mu);
    if (cc.rolling || cc.twisting) {
      const double ri = p.radius[i], rj = p.radius[j];
      const double rr = ri * rj / (ri + rj);
      const double Ii = p.inertia[i], Ij = p.inertia[j];
      const double I_red = Ii * Ij / (Ii + Ij);
      pc.reduced_radius[k] = rr;
      if (cc.rolling) pc.rolling_dashpot[k] = c.rolling.dashpot(rr, I_red);
      if (cc.twisting) pc.twisting_dashpot[k] = c.twisting.dashpot(rr, I_red);
    }
  }
}

ContactState ContactEngine::state(const std::vector<std::uint32_t>& ids, bool sorted) const {
  const std::size_t np = list_.pair_count();
  const ContactHistory& g = history_;
  const auto held = [&](std::size_t k) {
    return !(g.sx[k] == 0.0 && g.sy[k] == 0.0 && g.sz[k] == 0.0 && g.rx[k] == 0.0 && g.ry[k] == 0.0 &&
             g.rz[k] == 0.0 && g.twist[k] == 0.0);
  };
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
    h.sx[q] = g.sx[k]; h.sy[q] = g.sy[k]; h.sz[q] = g.sz[k];
    h.rx[q] = g.rx[k]; h.ry[q] = g.ry[k]; h.rz[q] = g.rz[k];
    h.twist[q] = g.twist[k];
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
      history_.sx[k] = old.sx[q]; history_.sy[k] = old.sy[q]; history_.sz[k] = old.sz[q];
      history_.rx[k] = old.rx[q]; history_.ry[k] = old.ry[q]; history_.rz[k] = old.rz[q];
      history_.twist[k] = old.twist[q];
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

ContactSummary ContactEngine::summary(const ParticleArrays& p) const {
  ContactSummary s;
  const Model& c = model_;
  const ContactHistory& h = history_;
  for (std::size_t k = 0; k < list_.pair_count(); ++k) {
    const std::uint32_t i = list_.first[k], j = list_.second[k];
    const double ex = p.x[j] - p.x[i], ey = p.y[j] - p.y[i], ez = p.z[j] - p.z[i];
    const double ri = p.radius[i], rj = p.radius[j];
    const double d = std::sqrt(ex * ex + ey * ey + ez * ez);
    const double overlap = ri + rj - d;
    if (overlap <= 0.0) continue;
    ++s.contacts;
    const double fraction = overlap / std::min(ri, rj);
    s.sum_overlap_fraction += fraction;
    if (fraction > s.max_overlap_fraction) {
      s.max_overlap_fraction = fraction;
      s.max_i = i;
      s.max_j = j;
    }
    const double rr = ri * rj / (ri + rj);
    double e = c.normal.stored_energy(overlap);
    if (components_.friction) {
      const double sp[3] = {h.sx[k], h.sy[k], h.sz[k]};
      e += c.tangential.stored_energy(sp);
    }
    if (components_.rolling) {
      const double th[3] = {h.rx[k], h.ry[k], h.rz[k]};
      e += c.rolling.stored_energy(rr, th);
    }
    if (components_.twisting) e += c.twisting.stored_energy(rr, h.twist[k]);
    s.spring_energy += e;
    if (components_.cohesion) s.cohesion_energy += c.cohesion.stored_energy(ri, rj, overlap);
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
