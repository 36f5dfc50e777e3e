// Simulation checkpoints (HDF5 through core/artifact.hpp): everything needed to continue
// a run bit for bit - particles, clock, contact history and the cached fast forces.
#include <stdexcept>
#include <string>

#include "core/artifact.hpp"
#include "dem/engine/contact_engine.hpp"
#include "dem/engine/simulation.hpp"
#include "dem/engine/spatial_order.hpp"
#include "dem/schema/dem_artifact.hpp"

namespace tidalfrag::dem {
namespace {


Matrix columns(const std::vector<double>& a, const std::vector<double>& b,
               const std::vector<double>& c) {
  return stack_columns(a, b, c);
}

void split(const Matrix& m, std::vector<double>& a, std::vector<double>& b, std::vector<double>& c,
           const std::string& what) {
  unstack_columns(m, a, b, c, "checkpoint " + what);
}

// f(dataset, first column, width, spec) for each piece that keeps history: its columns
// are the dataset contacts/<name> its HistorySpec names, one column a vector, several a
// pairs x width matrix.
template <class F>
void for_each_history_dataset(F&& f) {
  contact::Registry::for_each([&](auto piece) {
    using Piece = contact::Registry::Piece<decltype(piece)::value>;
    if constexpr (Piece::history_width > 0)
      f(std::string("contacts/") + Piece::history.name, contact::Registry::history_offset(decltype(piece)::value),
        Piece::history_width, Piece::history);
  });
}

// Each piece names its history dataset once (its HistorySpec), written through it.
void write_history(ArtifactWriter& w, const ContactHistory& h) {
  for_each_history_dataset([&](const std::string& name, int offset, int width, const contact::HistorySpec& history) {
    const DatasetSpec spec{history.name, history.units, history.description};
    if (width == 1) {
      write_at(w, name, spec, h.column[offset]);
      return;
    }
    Matrix m;
    m.rows = h.size();
    m.cols = static_cast<std::size_t>(width);
    m.data.resize(m.rows * m.cols);
    for (std::size_t r = 0; r < m.rows; ++r)
      for (int c = 0; c < width; ++c) m.data[r * m.cols + c] = h.column[offset + c][r];
    write_at(w, name, spec, m);
  });
}

void read_history(const ArtifactReader& r, ContactHistory& h) {
  for_each_history_dataset([&](const std::string& name, int offset, int width, const contact::HistorySpec&) {
    if (width == 1) {
      h.column[offset] = r.read_doubles(name);
      return;
    }
    const Matrix m = r.read_matrix(name);
    if (m.cols != static_cast<std::size_t>(width))
      throw ArtifactError("dataset checkpoint " + name + " must be N x " + std::to_string(width) + ", found " +
                          std::to_string(m.rows) + " x " + std::to_string(m.cols));
    for (int c = 0; c < width; ++c) {
      h.column[offset + c].resize(m.rows);
      for (std::size_t row = 0; row < m.rows; ++row) h.column[offset + c][row] = m(row, c);
    }
  });
}

}  // namespace

ContactState Simulation::contact_state() const { return contacts_->state(ids_, true); }

void Simulation::restore_contact_state(const ContactState& state) {
  contacts_->restore_history(state, ids_);
}

void Simulation::write_checkpoint(const std::filesystem::path& path,
                                  const std::function<void(ArtifactWriter&)>& also) const {
  Provenance prov;
  prov.schema_name = dem_artifact::checkpoint_schema().name;
  ArtifactWriter w(path, prov);
  // Everything in the caller's order: a restart sorts its own slots, and no result
  // depends on that order.
  const ParticleArrays& p = particles();
  namespace d = dem_artifact;
  write(w, d::particle_position, columns(p.x, p.y, p.z));
  write(w, d::checkpoint_velocity, columns(p.vx, p.vy, p.vz));
  write(w, d::checkpoint_spin, columns(p.wx, p.wy, p.wz));
  write(w, d::particle_radius, p.radius);
  write(w, d::particle_mass, p.mass);
  write(w, d::particle_inertia, p.inertia);
  const ContactState c = contact_state();
  const ContactHistory& h = c.history;
  write(w, d::contact_first, std::vector<std::int64_t>(c.first.begin(), c.first.end()));
  write(w, d::contact_second, std::vector<std::int64_t>(c.second.begin(), c.second.end()));
  write_history(w, h);
  std::vector<double> f[6];
  const std::vector<double>* slotted[6] = {&fax_, &fay_, &faz_, &alx_, &aly_, &alz_};
  for (int a = 0; a < 6; ++a) to_caller_order(*slotted[a], ids_, f[a]);
  write(w, d::fast_acceleration, columns(f[0], f[1], f[2]));
  write(w, d::angular_acceleration, columns(f[3], f[4], f[5]));
  write_attribute(w, d::attr::state_time, time_);
  write_attribute(w, d::attr::steps, static_cast<std::int64_t>(steps_));
  // The clock's origin: time = clock_origin + (steps - step_origin) dt, the same
  // expression before and after a resume.
  write_attribute(w, d::attr::clock_origin, clock_origin_);
  write_attribute(w, d::attr::step_origin, static_cast<std::int64_t>(step_origin_));
  write_attribute(w, d::attr::time_step, dt_);
  write_attribute(w, d::attr::k_N, material_.k_N);
  write_attribute(w, d::attr::k_S, material_.k_S);
  // The Hertz law's modulus, when that law runs (a linear-law file keeps its old layout).
  if (material_.effective_modulus > 0.0) write_attribute(w, d::attr::effective_modulus, material_.effective_modulus);
  write_attribute(w, d::attr::cohesion, material_.input.cohesion);
  write_attribute(w, d::attr::fast_forces_valid, static_cast<std::int64_t>(fast_valid_ ? 1 : 0));
  if (also) also(w);
  w.commit();
}

Simulation Simulation::read_checkpoint(const std::filesystem::path& path, MaterialParameters material,
                                       SimulationOptions options) {
  return read_checkpoint(path, std::move(material), std::move(options), {});
}

Simulation Simulation::read_checkpoint(const std::filesystem::path& path, MaterialParameters material,
                                       SimulationOptions options,
                                       std::vector<std::shared_ptr<const ExternalField>> fields) {
  namespace d = dem_artifact;
  ArtifactReader r(path, d::checkpoint_schema().name, d::checkpoint_schema().version);
  ParticleArrays p;
  split(r.read_matrix(d::particle_position.name), p.x, p.y, p.z, d::particle_position.name);
  split(r.read_matrix(d::checkpoint_velocity.name), p.vx, p.vy, p.vz, d::checkpoint_velocity.name);
  split(r.read_matrix(d::checkpoint_spin.name), p.wx, p.wy, p.wz, d::checkpoint_spin.name);
  p.radius = r.read_doubles(d::particle_radius.name);
  p.mass = r.read_doubles(d::particle_mass.name);
  p.inertia = r.read_doubles(d::particle_inertia.name);
  // The stored stiffness and step win over re-derivation, so the restart is exact.
  material.k_N = r.attribute_double("/", d::attr::k_N.name);
  material.k_S = r.attribute_double("/", d::attr::k_S.name);
  if (r.has_attribute("/", d::attr::effective_modulus.name))
    material.effective_modulus = r.attribute_double("/", d::attr::effective_modulus.name);
  options.time_step = r.attribute_double("/", d::attr::time_step.name);
  const double time = r.attribute_double("/", d::attr::state_time.name);
  const auto steps = static_cast<std::uint64_t>(r.attribute_double("/", d::attr::steps.name));
  // Older checkpoints have no clock origin: the clock then restarts at the stored time.
  const bool has_origin =
      r.has_attribute("/", d::attr::clock_origin.name) && r.has_attribute("/", d::attr::step_origin.name);
  options.start_time = has_origin ? r.attribute_double("/", d::attr::clock_origin.name) : time;
  const double cohesion = r.attribute_double("/", d::attr::cohesion.name);
  Simulation sim(std::move(p), material, options);
  sim.steps_ = steps;
  sim.step_origin_ =
      has_origin ? static_cast<std::uint64_t>(r.attribute_double("/", d::attr::step_origin.name)) : steps;
  sim.time_ = time;
  for (auto& f : fields) sim.add_external_field(std::move(f));
  if (cohesion > 0.0 && cohesion != sim.material_.input.cohesion) sim.set_cohesion(cohesion);

  const auto first = r.read_ints(d::contact_first.name);
  const auto second = r.read_ints(d::contact_second.name);
  ContactHistory h;
  read_history(r, h);
  sim.restore_contact_state({std::vector<std::uint32_t>(first.begin(), first.end()),
                             std::vector<std::uint32_t>(second.begin(), second.end()), std::move(h)});
  if (r.attribute_double("/", d::attr::fast_forces_valid.name) != 0.0) {
    std::vector<double> f[6];
    split(r.read_matrix(d::fast_acceleration.name), f[0], f[1], f[2], d::fast_acceleration.name);
    split(r.read_matrix(d::angular_acceleration.name), f[3], f[4], f[5], d::angular_acceleration.name);
    std::vector<double>* slotted[6] = {&sim.fax_, &sim.fay_, &sim.faz_, &sim.alx_, &sim.aly_, &sim.alz_};
    for (int a = 0; a < 6; ++a) {
      if (f[a].size() != sim.ids_.size())
        throw std::runtime_error("checkpoint " + path.string() + ": cached forces for " + std::to_string(f[a].size()) +
                                 " particles, the checkpoint has " + std::to_string(sim.ids_.size()));
      to_slot_order(f[a], sim.ids_, *slotted[a]);
    }
    sim.fast_valid_ = true;
  }
  return sim;
}

}  // namespace tidalfrag::dem
