#include "dem/engine/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/log.hpp"
#include "core/number_format.hpp"
#include "dem/engine/contact_engine.hpp"
#include "dem/engine/gravity/gravity.hpp"
#include "dem/engine/spatial_order.hpp"

namespace tidalfrag::dem {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

GravitySources sources_of(const ParticleArrays& p, const std::vector<std::uint32_t>& ids) {
  GravitySources s;
  s.id = ids.data();
  s.n = p.size();
  s.x = p.x.data();
  s.y = p.y.data();
  s.z = p.z.data();
  s.mass = p.mass.data();
  s.radius = p.radius.data();
  return s;
}

}  // namespace

double resolve_time_step(double time_step, double steps_per_contact, const ResolvedMaterial& m) {
  if (time_step > 0.0) {
    if (time_step > 0.5 * m.contact_time)
      throw SettingError("time_step",
                         "integration.time_step " + readable_number(time_step) + " s is more than half the contact time " +
                             readable_number(m.contact_time) + " s of the lightest pair (k_N " + readable_number(m.k_N) +
                             " N/m): leapfrog is unstable above (2/pi) t_contact; give at most " +
                             readable_number(0.5 * m.contact_time) +
                             " s, or leave time_step at 0 (contact_time / steps_per_contact)");
    return time_step;
  }
  if (!(steps_per_contact > 0.0)) throw SettingError("steps_per_contact", "Simulation: steps_per_contact must be > 0");
  return m.contact_time / steps_per_contact;
}

Simulation::Simulation(ParticleArrays particles, MaterialParameters material,
                       SimulationOptions options)
    : particles_(std::move(particles)), options_(std::move(options)) {
  particles_.validate();
  for (const DemEffect e : options_.effects)
    if (!engine_effects().has(e))
      throw std::invalid_argument("Simulation: unknown effect '" + choice_name(e) +
                                  "'; the DEM engine knows " + engine_effects().joined(", "));
  if (options_.gravity_interval < 1)
    throw std::invalid_argument("Simulation: gravity_interval must be >= 1");
  if (options_.gravity != "tree" && options_.gravity != "direct" && options_.gravity != "none")
    throw std::invalid_argument("Simulation: gravity must be tree, direct or none, not '" +
                                options_.gravity + "'");
  if (!(options_.skin_fraction > 0.0))
    throw std::invalid_argument("Simulation: skin_fraction must be > 0");
  threads_ = options_.threads > 0 ? options_.threads : omp_get_max_threads();
  material_ = resolve_material(material, particles_);
  dt_ = resolve_time_step(options_.time_step, options_.steps_per_contact, material_);
  time_ = clock_origin_ = options_.start_time;

  if (!has_effect(DemEffect::cohesion) && material_.input.cohesion > 0.0)
    log::warn("DEM: material cohesion " + readable_number(material_.input.cohesion) +
              " Pa is ignored because the effect 'cohesion' is not listed");
  if (!has_effect(DemEffect::friction) && (has_effect(DemEffect::rolling) || has_effect(DemEffect::twisting)))
    log::info("DEM: rolling/twisting without friction; their caps still scale with |F_N|");
  contacts_ = std::make_unique<ContactEngine>(material_, options_.effects,
                                              options_.skin_fraction * material_.smallest_radius, threads_);
  if (has_effect(DemEffect::self_gravity) && options_.gravity != "none") {
    GravityOptions g;
    g.opening_angle = options_.opening_angle;
    g.leaf_size = static_cast<std::size_t>(options_.tree_leaf_size);
    g.quadrupole = options_.quadrupole;
    g.threads = threads_;
    gravity_ = make_gravity(options_.gravity, g);
  }
  const std::size_t n = particles_.size();
  for (auto* v : {&fax_, &fay_, &faz_, &alx_, &aly_, &alz_, &gax_, &gay_, &gaz_}) v->assign(n, 0.0);
  ids_.resize(n);
  for (std::size_t k = 0; k < n; ++k) ids_[k] = static_cast<std::uint32_t>(k);
  const auto t0 = Clock::now();
  rebuild_neighbours();
  timings_.neighbours += seconds_since(t0);
}

void Simulation::sort_slots() {
  // Cells of one large sphere's diameter: about one sphere per cell, so the curve
  // visits neighbours in turn.
  const std::vector<std::uint32_t> order = morton_order(particles_, 2.0 * material_.largest_radius);
  if (is_identity(order)) return;
  apply_order(particles_, order);
  for (auto* v : {&fax_, &fay_, &faz_, &alx_, &aly_, &alz_, &gax_, &gay_, &gaz_}) apply_order(*v, order);
  apply_order(ids_, order);
  slots_in_caller_order_ = is_identity(ids_);
  caller_view_valid_ = false;
}

void Simulation::rebuild_neighbours() {
  // The histories travel by caller ids, so they survive the re-sort of the slots.
  const ContactState carried = contacts_->state(ids_, false);
  if (options_.spatial_order) sort_slots();
  contacts_->rebuild(particles_, ids_);
  contacts_->restore_history(carried, ids_);
}

const ParticleArrays& Simulation::particles() const {
  if (slots_in_caller_order_) return particles_;
  if (!caller_view_valid_) {
    to_caller_order(particles_, ids_, caller_view_);
    caller_view_valid_ = true;
  }
  return caller_view_;
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

bool Simulation::has_effect(DemEffect effect) const { return options_.effects.has(effect); }

void Simulation::add_external_field(std::shared_ptr<const ExternalField> field) {
  if (!field) throw std::invalid_argument("Simulation::add_external_field: null field");
  fields_.push_back(std::move(field));
  fast_valid_ = false;
}

void Simulation::set_cohesion(double c_p) {
  if (!(c_p >= 0.0)) throw std::invalid_argument("Simulation::set_cohesion: c_p must be >= 0 Pa");
  material_.input.cohesion = c_p;
  contacts_->set_cohesion(c_p);
  options_.effects.add(DemEffect::cohesion);
  fast_valid_ = false;
}

void Simulation::set_threads(int threads) {
  if (threads < 1) throw std::invalid_argument("Simulation::set_threads: threads must be >= 1, got " + std::to_string(threads));
  if (threads == threads_) return;
  threads_ = threads;
  options_.threads = threads;
  contacts_->set_threads(threads);
  if (gravity_) gravity_->set_threads(threads);
  for (const auto& f : fields_) f->set_threads(threads);
}

void Simulation::damp_velocities(double factor) {
  caller_view_valid_ = false;
  ParticleArrays& p = particles_;
  const std::size_t n = p.size();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    p.vx[i] *= factor;
    p.vy[i] *= factor;
    p.vz[i] *= factor;
    p.wx[i] *= factor;
    p.wy[i] *= factor;
    p.wz[i] *= factor;
  }
}

void Simulation::edit_particles(const std::function<void(ParticleArrays&)>& edit) {
  ParticleArrays p = particles();
  const std::size_t n = p.size();
  edit(p);
  if (p.size() != n) throw std::invalid_argument("Simulation::edit_particles: the particle count must stay " + std::to_string(n));
  p.validate();
  if (slots_in_caller_order_) particles_ = std::move(p);
  else to_slot_order(p, ids_, particles_);
  caller_view_valid_ = false;
  fast_valid_ = false;
  gravity_valid_ = false;
  rebuild_pending_ = true;  // positions may jump: rebuild at the next force evaluation
}

void Simulation::compute_fast_forces(double history_dt) {
  auto t0 = Clock::now();
  if (rebuild_pending_ || contacts_->needs_rebuild(particles_)) rebuild_neighbours();
  rebuild_pending_ = false;
  timings_.neighbours += seconds_since(t0);
  t0 = Clock::now();
  const double worst = contacts_->compute(particles_, history_dt, fax_.data(), fay_.data(),
                                          faz_.data(), alx_.data(), aly_.data(), alz_.data());
  timings_.contacts += seconds_since(t0);
  if (!(worst <= options_.overlap_abort) || (worst > options_.overlap_warning && !overlap_warned_)) {
    const ContactSummary s = contacts_->summary(particles_, ids_.data());
    std::ostringstream msg;
    msg << "DEM: overlap " << 100.0 * s.max_overlap_fraction << "% of the smaller radius between particles "
        << id_of(s.max_i) << " and " << id_of(s.max_j) << " at t = " << time_ << " s (step " << steps_ << ")";
    if (!(worst <= options_.overlap_abort))
      throw SimulationError(msg.str() + ", above the abort limit " +
                            readable_number(100.0 * options_.overlap_abort) +
                            "%: raise k_N (or expected_max_speed) or lower the time step");
    log::warn(msg.str() + ", above the warning level " +
              readable_number(100.0 * options_.overlap_warning) + "% (warned once)");
    overlap_warned_ = true;
  }
  if (!fields_.empty()) {
    t0 = Clock::now();
    for (const auto& f : fields_) f->add_accelerations(time_, particles_, ids_.data(), fax_.data(), fay_.data(), faz_.data());
    timings_.external += seconds_since(t0);
  }
  fast_valid_ = true;
}

void Simulation::compute_gravity() {
  const auto t0 = Clock::now();
  gravity_->accelerations(sources_of(particles_, ids_), gax_.data(), gay_.data(), gaz_.data());
  ++gravity_evaluations_;
  gravity_valid_ = true;
  timings_.gravity += seconds_since(t0);
}

namespace {

// The kick of particle i over h: v += a h, and w += alpha h when Spin (the fast forces
// carry torques, gravity does not).
template <bool Spin>
inline void kick_particle(ParticleArrays& p, std::size_t i, const double* ax, const double* ay, const double* az,
                          const double* alx, const double* aly, const double* alz, double h) {
  p.vx[i] += ax[i] * h;
  p.vy[i] += ay[i] * h;
  p.vz[i] += az[i] * h;
  if constexpr (Spin) {
    p.wx[i] += alx[i] * h;
    p.wy[i] += aly[i] * h;
    p.wz[i] += alz[i] * h;
  }
}

}  // namespace

void Simulation::kick(double h) {
  const std::size_t n = particles_.size();
  ParticleArrays& p = particles_;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    kick_particle<true>(p, i, fax_.data(), fay_.data(), faz_.data(), alx_.data(), aly_.data(), alz_.data(), h);
}

void Simulation::kick_gravity(double h) {
  const std::size_t n = particles_.size();
  ParticleArrays& p = particles_;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    kick_particle<false>(p, i, gax_.data(), gay_.data(), gaz_.data(), nullptr, nullptr, nullptr, h);
}

// Kick-drift-kick leapfrog inside an impulse (r-RESPA) split: gravity, which changes
// on the orbital/hours time scale, kicks by k dt/2 at the start and end of every
// cycle of k contact steps (Tuckerman et al. 1992), so it is evaluated once per cycle.
void Simulation::step() {
  if (!fast_valid_) compute_fast_forces(0.0);
  const std::uint64_t k = static_cast<std::uint64_t>(options_.gravity_interval);
  if (gravity_ && steps_ % k == 0) {
    if (!gravity_valid_) compute_gravity();
    auto t0 = Clock::now();
    kick_gravity(0.5 * static_cast<double>(k) * dt_);
    timings_.integration += seconds_since(t0);
  }
  auto t0 = Clock::now();
  const std::size_t n = particles_.size();
  ParticleArrays& p = particles_;
  int bad = 0;
  const double h = 0.5 * dt_;
  // Half kick with the fast forces and drift, fused (one pass over the particles).
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(| : bad)
  for (std::size_t i = 0; i < n; ++i) {
    kick_particle<true>(p, i, fax_.data(), fay_.data(), faz_.data(), alx_.data(), aly_.data(), alz_.data(), h);
    p.x[i] += p.vx[i] * dt_;
    p.y[i] += p.vy[i] * dt_;
    p.z[i] += p.vz[i] * dt_;
    if (!std::isfinite(p.x[i] + p.y[i] + p.z[i] + p.wx[i] + p.wy[i] + p.wz[i])) bad = 1;
  }
  ++steps_;
  caller_view_valid_ = false;
  time_ = clock_origin_ + static_cast<double>(steps_ - step_origin_) * dt_;
  gravity_valid_ = false;
  timings_.integration += seconds_since(t0);
  if (bad) {
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(p.x[i] + p.y[i] + p.z[i] + p.wx[i] + p.wy[i] + p.wz[i]))
        throw SimulationError("DEM: particle " + std::to_string(id_of(static_cast<std::uint32_t>(i))) +
                              " has a non-finite position or spin at t = " + readable_number(time_) +
                              " s (step " + std::to_string(steps_) +
                              "); the time step is probably too large for k_N");
  }
  compute_fast_forces(dt_);
  t0 = Clock::now();
  kick(0.5 * dt_);
  timings_.integration += seconds_since(t0);
  if (gravity_ && steps_ % k == 0) {
    compute_gravity();
    t0 = Clock::now();
    kick_gravity(0.5 * static_cast<double>(k) * dt_);
    timings_.integration += seconds_since(t0);
  }
}

void Simulation::advance_to(double t, const std::function<void(const Simulation&)>& progress,
                            std::uint64_t progress_every) {
  const std::uint64_t every = std::max<std::uint64_t>(1, progress_every);
  while (time_ < t) {
    step();
    if (progress && steps_ % every == 0) progress(*this);
  }
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Simulation::contacts() const {
  auto pairs = contacts_->touching_pairs(particles_);
  for (auto& [a, b] : pairs) {
    a = id_of(a);
    b = id_of(b);
    if (a > b) std::swap(a, b);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

Diagnostics Simulation::quick_diagnostics() const {
  Diagnostics d;
  d.time = time_;
  d.steps = steps_;
  const ContactSummary s = contacts_->summary(particles_, ids_.data());
  d.contact_count = s.contacts;
  d.max_overlap_fraction = s.max_overlap_fraction;
  d.mean_overlap_fraction = s.contacts ? s.sum_overlap_fraction / static_cast<double>(s.contacts) : 0.0;
  d.max_overlap_i = std::min(id_of(s.max_i), id_of(s.max_j));
  d.max_overlap_j = std::max(id_of(s.max_i), id_of(s.max_j));
  d.spring_energy = s.spring_energy;
  d.cohesion_energy = s.cohesion_energy;
  d.neighbour_pairs = contacts_->neighbours().pair_count();
  d.neighbour_rebuilds = contacts_->rebuilds();
  d.gravity_evaluations = gravity_evaluations_;
  d.timings = timings_;
  return d;
}

Diagnostics Simulation::diagnostics() {
  Diagnostics d = quick_diagnostics();
  const ParticleArrays& p = particles();  // sums in the caller's order
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = p.mass[i];
    d.kinetic_energy += 0.5 * m * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    d.rotational_energy += 0.5 * p.inertia[i] * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
    d.linear_momentum[0] += m * p.vx[i];
    d.linear_momentum[1] += m * p.vy[i];
    d.linear_momentum[2] += m * p.vz[i];
    d.angular_momentum[0] += m * (p.y[i] * p.vz[i] - p.z[i] * p.vy[i]) + p.inertia[i] * p.wx[i];
    d.angular_momentum[1] += m * (p.z[i] * p.vx[i] - p.x[i] * p.vz[i]) + p.inertia[i] * p.wy[i];
    d.angular_momentum[2] += m * (p.x[i] * p.vy[i] - p.y[i] * p.vx[i]) + p.inertia[i] * p.wz[i];
  }
  if (gravity_) {
    const auto t0 = Clock::now();
    d.gravitational_energy = gravity_->potential_energy(sources_of(particles_, ids_));
    timings_.gravity += seconds_since(t0);
  }
  // In the caller's order too: the slots' order depends on when they were last sorted.
  for (const auto& f : fields_) d.external_energy += f->potential_energy(time_, p);
  return d;
}

}  // namespace tidalfrag::dem
