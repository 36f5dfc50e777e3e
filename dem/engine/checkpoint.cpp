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

void write_history(ArtifactWriter& w, const ContactHistory& h) {
  for_each_history_dataset([&](const std::string& name, int offset, int width, const contact::HistorySpec& spec) {
    if (width == 1) {
      w.write(name, h.column[offset], spec.units, spec.description);
      return;
    }
    Matrix m;
    m.rows = h.size();
    m.cols = static_cast<std::size_t>(width);
    m.data.resize(m.rows * m.cols);
    for (std::size_t r = 0; r < m.rows; ++r)
      for (int c = 0; c < width; ++c) m.data[r * m.cols + c] = h.column[offset + c][r];
    w.write_matrix(name, m, spec.units, spec.description);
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
  w.write_matrix("particles/position", columns(p.x, p.y, p.z), "m", "sphere centres (N x 3)");
  w.write_matrix("particles/velocity", columns(p.vx, p.vy, p.vz), "m/s", "sphere velocities (N x 3)");
  w.write_matrix("particles/spin", columns(p.wx, p.wy, p.wz), "rad/s", "sphere angular velocities (N x 3)");
  w.write("particles/radius", p.radius, "m", "sphere radius");
  w.write("particles/mass", p.mass, "kg", "sphere mass");
  w.write("particles/inertia", p.inertia, "kg m^2", "sphere moment of inertia");
  const ContactState c = contact_state();
  const ContactHistory& h = c.history;
  w.write("contacts/first", std::vector<std::int64_t>(c.first.begin(), c.first.end()), "1",
      "first sphere of each contact with a history (caller index)");
  w.write("contacts/second", std::vector<std::int64_t>(c.second.begin(), c.second.end()), "1",
      "second sphere of each contact with a history (caller index)");
  write_history(w, h);
  std::vector<double> f[6];
  const std::vector<double>* slotted[6] = {&fax_, &fay_, &faz_, &alx_, &aly_, &alz_};
  for (int a = 0; a < 6; ++a) to_caller_order(*slotted[a], ids_, f[a]);
  w.write_matrix("forces/fast_acceleration", columns(f[0], f[1], f[2]), "m/s^2",
      "contact and field acceleration of the last step (N x 3)");
  w.write_matrix("forces/angular_acceleration", columns(f[3], f[4], f[5]), "rad/s^2",
      "angular acceleration of the last step (N x 3)");
  w.set_attribute("/", "time", time_, "s");
  w.set_attribute("/", "steps", static_cast<std::int64_t>(steps_), "1");
  // The clock's origin: time = clock_origin + (steps - step_origin) dt, the same
  // expression before and after a resume.
  w.set_attribute("/", "clock_origin", clock_origin_, "s");
  w.set_attribute("/", "step_origin", static_cast<std::int64_t>(step_origin_), "1");
  w.set_attribute("/", "time_step", dt_, "s");
  w.set_attribute("/", "k_N", material_.k_N, "N/m");
  w.set_attribute("/", "k_S", material_.k_S, "N/m");
  // The Hertz law's modulus, when that law runs (a linear-law file keeps its old layout).
  if (material_.effective_modulus > 0.0) w.set_attribute("/", "effective_modulus", material_.effective_modulus, "Pa");
  w.set_attribute("/", "cohesion", material_.input.cohesion, "Pa");
  w.set_attribute("/", "fast_forces_valid", static_cast<std::int64_t>(fast_valid_ ? 1 : 0), "1");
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
  ArtifactReader r(path, dem_artifact::checkpoint_schema().name, dem_artifact::checkpoint_schema().version);
  ParticleArrays p;
  split(r.read_matrix("particles/position"), p.x, p.y, p.z, "particles/position");
  split(r.read_matrix("particles/velocity"), p.vx, p.vy, p.vz, "particles/velocity");
  split(r.read_matrix("particles/spin"), p.wx, p.wy, p.wz, "particles/spin");
  p.radius = r.read_doubles("particles/radius");
  p.mass = r.read_doubles("particles/mass");
  p.inertia = r.read_doubles("particles/inertia");
  // The stored stiffness and step win over re-derivation, so the restart is exact.
  material.k_N = r.attribute_double("/", "k_N");
  material.k_S = r.attribute_double("/", "k_S");
  if (r.has_attribute("/", "effective_modulus")) material.effective_modulus = r.attribute_double("/", "effective_modulus");
  options.time_step = r.attribute_double("/", "time_step");
  const double time = r.attribute_double("/", "time");
  const auto steps = static_cast<std::uint64_t>(r.attribute_double("/", "steps"));
  // Older checkpoints have no clock origin: the clock then restarts at the stored time.
  const bool has_origin = r.has_attribute("/", "clock_origin") && r.has_attribute("/", "step_origin");
  options.start_time = has_origin ? r.attribute_double("/", "clock_origin") : time;
  const double cohesion = r.attribute_double("/", "cohesion");
  Simulation sim(std::move(p), material, options);
  sim.steps_ = steps;
  sim.step_origin_ = has_origin ? static_cast<std::uint64_t>(r.attribute_double("/", "step_origin")) : steps;
  sim.time_ = time;
  for (auto& f : fields) sim.add_external_field(std::move(f));
  if (cohesion > 0.0 && cohesion != sim.material_.input.cohesion) sim.set_cohesion(cohesion);

  const auto first = r.read_ints("contacts/first");
  const auto second = r.read_ints("contacts/second");
  ContactHistory h;
  read_history(r, h);
  sim.restore_contact_state({std::vector<std::uint32_t>(first.begin(), first.end()),
                             std::vector<std::uint32_t>(second.begin(), second.end()), std::move(h)});
  if (r.attribute_double("/", "fast_forces_valid") != 0.0) {
    std::vector<double> f[6];
    split(r.read_matrix("forces/fast_acceleration"), f[0], f[1], f[2], "forces/fast_acceleration");
    split(r.read_matrix("forces/angular_acceleration"), f[3], f[4], f[5], "forces/angular_acceleration");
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
