#include "dem/contact_engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"

namespace tidalfrag::dem {
namespace {

// 2 |ln eps| / sqrt(pi^2 + ln^2 eps): the damping coefficient is this times sqrt(k m).
double damping_factor(double eps) {
  const double l = std::log(eps);
  return 2.0 * std::fabs(l) / std::sqrt(constants::pi * constants::pi + l * l);
}

inline void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// Rotates a stored tangent-plane vector into the current tangent plane (normal n)
// at unchanged length, so a spring stretched in the old contact frame keeps its
// energy when the pair rolls or the pair rotates as a whole.
inline void rotate_into_plane(double v[3], const double n[3]) {
  const double old2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (old2 == 0.0) return;
  const double vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
  v[0] -= vn * n[0];
  v[1] -= vn * n[1];
  v[2] -= vn * n[2];
  const double new2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (new2 > 0.0) {
    const double s = std::sqrt(old2 / new2);
    v[0] *= s;
    v[1] *= s;
    v[2] *= s;
  }
}

// One instance per set of components. n points from the pair's first particle (i) to
// its second (j); the contact point sits l_i = r_i - x/2 from i and l_j = r_j - x/2
// from j, so l_i + l_j equals the centre distance and the pair's torques conserve
// angular momentum exactly.
template <bool Friction, bool Rolling, bool Twisting, bool Cohesion>
double pair_kernel(const ContactEngine::Constants& c, const ParticleArrays& p,
                   const NeighbourList& list, ContactHistory& h, double dt, const ContactEngine::Predictor& pr,
                   double* buffer, std::size_t begin, std::size_t end) {
  double max_fraction = 0.0;
  for (std::size_t k = begin; k < end; ++k) {
    double* out = buffer + 9 * k;
    const std::uint32_t i = list.first[k], j = list.second[k];
    const double ex = p.x[j] - p.x[i], ey = p.y[j] - p.y[i], ez = p.z[j] - p.z[i];
    const double d2 = ex * ex + ey * ey + ez * ez;
    const double ri = p.radius[i], rj = p.radius[j];
    const double s = ri + rj;
    if (d2 >= s * s) {
      for (int q = 0; q < 9; ++q) out[q] = 0.0;
      if (Friction) h.sx[k] = h.sy[k] = h.sz[k] = 0.0;
      if (Rolling) h.rx[k] = h.ry[k] = h.rz[k] = 0.0;
      if (Twisting) h.twist[k] = 0.0;
      continue;
    }
    const double d = std::sqrt(d2);
    const double inv_d = 1.0 / d;
    const double n[3] = {ex * inv_d, ey * inv_d, ez * inv_d};
    const double overlap = s - d;
    max_fraction = std::max(max_fraction, overlap / std::min(ri, rj));
    const double li = ri - 0.5 * overlap, lj = rj - 0.5 * overlap;
    const double mi = p.mass[i], mj = p.mass[j];
    const double mu = mi * mj / (mi + mj);
    const double wi[3] = {p.wx[i], p.wy[i], p.wz[i]};
    const double wj[3] = {p.wx[j], p.wy[j], p.wz[j]};
    // Velocity of i's surface relative to j's at the contact point.
    const double wsum[3] = {li * wi[0] + lj * wj[0], li * wi[1] + lj * wj[1], li * wi[2] + lj * wj[2]};
    double wxn[3];
    cross(wsum, n, wxn);
    const double vc[3] = {p.vx[i] - p.vx[j] + wxn[0], p.vy[i] - p.vy[j] + wxn[1],
                          p.vz[i] - p.vz[j] + wxn[2]};
    const double approach = vc[0] * n[0] + vc[1] * n[1] + vc[2] * n[2];
    // Dashpots act on the velocities predicted to the end of the step (v + a_old dt/2):
    // the half-step velocities lag by dt/2 and would bias the restitution by ~2% at
    // 30 steps per contact. Spring histories integrate the half-step velocities.
    double vd[3] = {vc[0], vc[1], vc[2]};
    if (pr.h != 0.0) {
      const double wpi[3] = {pr.alx[i], pr.aly[i], pr.alz[i]}, wpj[3] = {pr.alx[j], pr.aly[j], pr.alz[j]};
      const double wps[3] = {li * wpi[0] + lj * wpj[0], li * wpi[1] + lj * wpj[1], li * wpi[2] + lj * wpj[2]};
      double wpn[3];
      cross(wps, n, wpn);
      vd[0] += pr.h * (pr.ax[i] - pr.ax[j] + wpn[0]);
      vd[1] += pr.h * (pr.ay[i] - pr.ay[j] + wpn[1]);
      vd[2] += pr.h * (pr.az[i] - pr.az[j] + wpn[2]);
    }
    const double approach_d = vd[0] * n[0] + vd[1] * n[1] + vd[2] * n[2];

    // Normal: linear spring and dashpot (SPEC.md section 3), pushing i away from j.
    const double sqrt_kmu = std::sqrt(c.k_N * mu);
    const double normal = c.k_N * overlap + c.damp_N * sqrt_kmu * approach_d;
    const double normal_magnitude = std::fabs(normal);
    double fn = -normal;  // along n, on i
    if (Cohesion) fn += c.c_p * (2.0 * c.beta * ri * rj / s) * (2.0 * c.beta * ri * rj / s);
    double f[3] = {fn * n[0], fn * n[1], fn * n[2]};
    double ti[3] = {0.0, 0.0, 0.0}, tj[3] = {0.0, 0.0, 0.0};

    if (Friction) {
      const double ut[3] = {vc[0] - approach * n[0], vc[1] - approach * n[1], vc[2] - approach * n[2]};
      const double ud[3] = {vd[0] - approach_d * n[0], vd[1] - approach_d * n[1], vd[2] - approach_d * n[2]};
      double sp[3] = {h.sx[k], h.sy[k], h.sz[k]};
      rotate_into_plane(sp, n);
      for (int a = 0; a < 3; ++a) sp[a] += ut[a] * dt;
      const double damp = c.damp_S * std::sqrt(c.k_S * mu);
      double ft[3] = {-c.k_S * sp[0] - damp * ud[0], -c.k_S * sp[1] - damp * ud[1],
                      -c.k_S * sp[2] - damp * ud[2]};
      const double ft2 = ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2];
      const double cap = c.mu_S * normal_magnitude;
      if (ft2 > cap * cap) {
        // Sliding: Coulomb cap, spring reset to the stretch that gives the capped force.
        const double scale = cap / std::sqrt(ft2);
        for (int a = 0; a < 3; ++a) {
          ft[a] *= scale;
          sp[a] = -(ft[a] + damp * ud[a]) / c.k_S;
        }
      }
      h.sx[k] = sp[0];
      h.sy[k] = sp[1];
      h.sz[k] = sp[2];
      for (int a = 0; a < 3; ++a) f[a] += ft[a];
      double nxf[3];
      cross(n, ft, nxf);
      for (int a = 0; a < 3; ++a) {
        ti[a] = li * nxf[a];
        tj[a] = lj * nxf[a];
      }
    }

    if (Rolling || Twisting) {
      const double rr = ri * rj / s;  // reduced radius R_r
      const double br = c.beta * rr;
      const double wrel[3] = {wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2]};
      const double wn = wrel[0] * n[0] + wrel[1] * n[1] + wrel[2] * n[2];
      double wd[3] = {wrel[0], wrel[1], wrel[2]};
      if (pr.h != 0.0) {
        wd[0] += pr.h * (pr.alx[i] - pr.alx[j]);
        wd[1] += pr.h * (pr.aly[i] - pr.aly[j]);
        wd[2] += pr.h * (pr.alz[i] - pr.alz[j]);
      }
      const double wdn = wd[0] * n[0] + wd[1] * n[1] + wd[2] * n[2];
      const double Ii = p.inertia[i], Ij = p.inertia[j];
      const double I_red = Ii * Ij / (Ii + Ij);
      if (Rolling) {
        // Rolling spring on the accumulated rolling angle, k_R = k_N (beta R_r)^2,
        // cap mu_R beta R_r |F_N| (Zhang et al. 2017).
        const double wr[3] = {wrel[0] - wn * n[0], wrel[1] - wn * n[1], wrel[2] - wn * n[2]};
        const double wrd[3] = {wd[0] - wdn * n[0], wd[1] - wdn * n[1], wd[2] - wdn * n[2]};
        double th[3] = {h.rx[k], h.ry[k], h.rz[k]};
        rotate_into_plane(th, n);
        for (int a = 0; a < 3; ++a) th[a] += wr[a] * dt;
        const double kr = c.k_R_factor * br * br;
        const double damp = c.damp_S * std::sqrt(kr * I_red);
        double m[3] = {-kr * th[0] - damp * wrd[0], -kr * th[1] - damp * wrd[1], -kr * th[2] - damp * wrd[2]};
        const double m2 = m[0] * m[0] + m[1] * m[1] + m[2] * m[2];
        const double cap = c.mu_R * br * normal_magnitude;
        if (m2 > cap * cap) {
          const double scale = cap / std::sqrt(m2);
          for (int a = 0; a < 3; ++a) {
            m[a] *= scale;
            th[a] = -(m[a] + damp * wrd[a]) / kr;
          }
        }
        h.rx[k] = th[0];
        h.ry[k] = th[1];
        h.rz[k] = th[2];
        for (int a = 0; a < 3; ++a) {
          ti[a] += m[a];
          tj[a] -= m[a];
        }
      }
      if (Twisting) {
        // Twisting spring about n, k_T = 2 k_S (beta R_r)^2, cap mu_T mu_S beta R_r |F_N|.
        double th = h.twist[k] + wn * dt;
        const double kt = c.k_T_factor * br * br;
        const double damp = c.damp_S * std::sqrt(kt * I_red);
        double m = -kt * th - damp * wdn;
        const double cap = c.mu_T * c.mu_S * br * normal_magnitude;
        if (std::fabs(m) > cap) {
          m = std::copysign(cap, m);
          th = -(m + damp * wdn) / kt;
        }
        h.twist[k] = th;
        for (int a = 0; a < 3; ++a) {
          ti[a] += m * n[a];
          tj[a] -= m * n[a];
        }
      }
    }
    out[0] = f[0]; out[1] = f[1]; out[2] = f[2];
    out[3] = ti[0]; out[4] = ti[1]; out[5] = ti[2];
    out[6] = tj[0]; out[7] = tj[1]; out[8] = tj[2];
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
  constants_.k_N = material.k_N;
  constants_.k_S = material.k_S;
  constants_.k_R_factor = material.k_N;
  constants_.k_T_factor = 2.0 * material.k_S;
  constants_.damp_N = damping_factor(in.eps_N);
  constants_.damp_S = damping_factor(in.eps_S);
  constants_.mu_S = in.mu_S;
  constants_.mu_R = in.mu_R;
  constants_.mu_T = in.mu_T;
  constants_.beta = in.beta;
  constants_.c_p = in.cohesion;
  kernel_ = components.friction
                ? pick_rolling<true>(components.rolling, components.twisting, components.cohesion)
                : pick_rolling<false>(components.rolling, components.twisting, components.cohesion);
}

void ContactEngine::set_cohesion(double c_p) {
  constants_.c_p = c_p;
  if (!components_.cohesion) {
    components_.cohesion = true;
    kernel_ = components_.friction
                  ? pick_rolling<true>(components_.rolling, components_.twisting, true)
                  : pick_rolling<false>(components_.rolling, components_.twisting, true);
  }
}

bool ContactEngine::update_neighbours(const ParticleArrays& p, bool force) {
  if (!force && !list_.needs_rebuild(p, threads_)) return false;
  const std::vector<std::uint32_t> old_first = std::move(list_.first);
  const std::vector<std::uint32_t> old_second = std::move(list_.second);
  ContactHistory old = std::move(history_);
  list_.build(p, skin_, threads_);
  const std::size_t np = list_.pair_count();
  history_.resize(np);
  buffer_.assign(9 * np, 0.0);
  restore_history(old_first, old_second, old);
  ++rebuilds_;
  return true;
}

void ContactEngine::restore_history(const std::vector<std::uint32_t>& old_first,
                                    const std::vector<std::uint32_t>& old_second,
                                    const ContactHistory& old) {
  // Merge of two lists sorted by (first, second): history follows its pair.
  const std::size_t np = list_.pair_count();
  std::size_t a = 0;
  auto old_key = [&](std::size_t q) { return (std::uint64_t{old_first[q]} << 32) | old_second[q]; };
  for (std::size_t b = 0; b < np && a < old_first.size(); ++b) {
    const auto key_b = (std::uint64_t{list_.first[b]} << 32) | list_.second[b];
    while (a < old_first.size() && old_key(a) < key_b) ++a;
    if (a < old_first.size() && old_key(a) == key_b) {
      history_.sx[b] = old.sx[a]; history_.sy[b] = old.sy[a]; history_.sz[b] = old.sz[a];
      history_.rx[b] = old.rx[a]; history_.ry[b] = old.ry[a]; history_.rz[b] = old.rz[a];
      history_.twist[b] = old.twist[a];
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
    max_fraction = kernel_(constants_, p, list_, history_, dt, pr, buf, begin, end);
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
  const Constants& c = constants_;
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
    const double br = c.beta * ri * rj / (ri + rj);
    double e = 0.5 * c.k_N * overlap * overlap;
    if (components_.friction)
      e += 0.5 * c.k_S * (history_.sx[k] * history_.sx[k] + history_.sy[k] * history_.sy[k] +
                          history_.sz[k] * history_.sz[k]);
    if (components_.rolling)
      e += 0.5 * c.k_R_factor * br * br *
           (history_.rx[k] * history_.rx[k] + history_.ry[k] * history_.ry[k] +
            history_.rz[k] * history_.rz[k]);
    if (components_.twisting) e += 0.5 * c.k_T_factor * br * br * history_.twist[k] * history_.twist[k];
    s.spring_energy += e;
    if (components_.cohesion) s.cohesion_energy -= c.c_p * 4.0 * br * br * overlap;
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
