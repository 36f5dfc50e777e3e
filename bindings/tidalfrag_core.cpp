// tidalfrag._core: the DEM engine and the thermal column in-process, for Python
// (python/tidalfrag/engine.py wraps it; docs/python.md "In-process"). Built with
// pybind11 when it is found (CMake option TIDALFRAG_PYTHON_BINDINGS).
//
// A Flyby is set up from a scene (a file, or YAML text that engine.py assembles from
// keyword arguments), read with the same readers the flyby stage uses, and stepped
// with the same loop condition and sintering event: the same scene, pile and number
// of steps give the command line's particle state bit for bit (tested by
// python.bindings). Checkpoints, snapshots, the exposure record and `end_time:
// converged` belong to the stage and are not done here.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

// The public headers bound here (one block, so that moved headers are one edit).
#include "core/version.hpp"
#include "dem/aggregate/aggregate_io.hpp"
#include "dem/flyby/flyby_config.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/registry.hpp"
#include "thermal/flux_history.hpp"
#include "thermal/thermal_run.hpp"
#include "thermal/thermal_settings.hpp"

namespace py = pybind11;
using namespace tidalfrag;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

namespace {

Array vector_array(const std::vector<double>& v) {
  Array a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

Array rows_array(const std::vector<double>& v, std::size_t columns) {
  const std::size_t rows = columns ? v.size() / columns : 0;
  Array a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(columns)});
  std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(rows * columns), a.mutable_data());
  return a;
}

Array xyz_array(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z) {
  const auto n = static_cast<py::ssize_t>(x.size());
  Array a({n, py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    m(i, 0) = x[static_cast<std::size_t>(i)];
    m(i, 1) = y[static_cast<std::size_t>(i)];
    m(i, 2) = z[static_cast<std::size_t>(i)];
  }
  return a;
}

py::dict particles_dict(const dem::ParticleArrays& p) {
  py::dict d;
  d["position"] = xyz_array(p.x, p.y, p.z);
  d["velocity"] = xyz_array(p.vx, p.vy, p.vz);
  d["spin"] = xyz_array(p.wx, p.wy, p.wz);
  d["radius"] = vector_array(p.radius);
  d["mass"] = vector_array(p.mass);
  return d;
}

// position, velocity, spin (N x 3), radius, mass (N) -> arrays, checked as the engine checks.
dem::ParticleArrays particles_from(const py::dict& d) {
  auto column = [&](const char* key, bool required) -> std::optional<Array> {
    if (!d.contains(key)) {
      if (required) throw py::value_error(std::string("particles: no '") + key + "' array");
      return std::nullopt;
    }
    return Array::ensure(d[key]);
  };
  const Array r = *column("radius", true), m = *column("mass", true), x = *column("position", true);
  const auto n = static_cast<std::size_t>(r.size());
  auto xyz = [&](const std::optional<Array>& a, const char* key, std::vector<double>& ox, std::vector<double>& oy,
                 std::vector<double>& oz) {
    if (!a) return;
    if (a->ndim() != 2 || a->shape(1) != 3 || static_cast<std::size_t>(a->shape(0)) != n)
      throw py::value_error(std::string("particles: '") + key + "' must be N x 3 with N = " + std::to_string(n) +
                            " (the length of 'radius')");
    auto v = a->unchecked<2>();
    for (std::size_t i = 0; i < n; ++i) {
      ox[i] = v(static_cast<py::ssize_t>(i), 0);
      oy[i] = v(static_cast<py::ssize_t>(i), 1);
      oz[i] = v(static_cast<py::ssize_t>(i), 2);
    }
  };
  if (r.ndim() != 1 || m.ndim() != 1 || static_cast<std::size_t>(m.size()) != n)
    throw py::value_error("particles: 'radius' and 'mass' must be 1-D arrays of the same length");
  dem::ParticleArrays p;
  p.resize(n);
  std::copy(r.data(), r.data() + n, p.radius.begin());
  std::copy(m.data(), m.data() + n, p.mass.begin());
  xyz(x, "position", p.x, p.y, p.z);
  xyz(column("velocity", false), "velocity", p.vx, p.vy, p.vz);
  xyz(column("spin", false), "spin", p.wx, p.wy, p.wz);
  p.set_uniform_sphere_inertia();
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("particles: ") + e.what());
  }
  return p;
}

py::dict aggregate_dict(const dem::StoredAggregate& agg) {
  py::dict d = particles_dict(agg.particles);
  d["body_radius"] = agg.body_radius;
  d["bulk_density"] = agg.bulk_density;
  return d;
}

// A scene file (or YAML text) with --unset and --set applied, as load_plan reads it.
ConfigNode scene_root(const std::string& scene, bool is_text, const std::vector<std::string>& removals,
                      const std::vector<std::string>& overrides) {
  ConfigNode root = is_text ? ConfigNode::load_string(scene, "<python scene>") : ConfigNode::load_file(scene);
  for (const auto& key : removals) root.remove_key(key);
  for (const auto& entry : overrides) {
    const auto eq = entry.find('=');
    if (eq == std::string::npos || eq == 0) throw py::value_error("sets: '" + entry + "' is not KEY=VALUE");
    root.apply_override(entry.substr(0, eq), entry.substr(eq + 1));
  }
  return root;
}

// The flyby of a scene, stepped from Python.
class Flyby {
 public:
  Flyby(const std::string& scene, bool is_text, const std::vector<std::string>& removals,
        const std::vector<std::string>& overrides, const py::dict& pile, int threads) {
    ConfigNode root = scene_root(scene, is_text, removals, overrides);
    const SceneHeader header = read_scene_header(root, pipeline::all_stage_names());
    cfg_ = dem::read_flyby_config(root.child("flyby"), header);
    dem::ParticleArrays particles = particles_from(pile);
    body_mass_ = particles.total_mass();
    const double body_radius = pile.contains("body_radius") ? pile["body_radius"].cast<double>() : 0.0;
    orbit_.emplace(dem::make_reference_orbit(cfg_.star.mass, body_mass_, cfg_.orbit.periastron_distance,
                                             cfg_.orbit.eccentricity));
    if (cfg_.start_time) {
      start_ = *cfg_.start_time;
    } else {
      // The stage's default start, where the tide reaches start_tidal_fraction of the
      // surface gravity; the cases it adjusts (never reached, beyond apoastron) are left
      // to the scene here.
      const double d = dem::tidal_onset_distance(cfg_.star.mass, body_mass_, body_radius, cfg_.start_tidal_fraction);
      if (!(body_radius > 0.0) || d <= orbit_->periastron_distance() ||
          (orbit_->eccentricity() < 1.0 && d > orbit_->semi_major_axis() * (1.0 + orbit_->eccentricity())))
        throw py::value_error("flyby: give flyby.start_time (the tidal onset is not on this orbit, or the pile "
                              "has no body_radius)");
      start_ = -orbit_->time_at_distance(d);
    }
    dem::SimulationOptions options = cfg_.integration;
    options.threads = threads;
    options.start_time = start_;
    std::vector<std::shared_ptr<const dem::ExternalField>> fields;
    if (cfg_.effects.has(dem::DemEffect::stellar_tide))
      fields.push_back(std::make_shared<dem::StellarTide>(cfg_.star.mass, *orbit_, options.threads));
    py::gil_scoped_release release;
    if (cfg_.relax) {
      const dem::SettledStart settled =
          dem::settle_for_flyby(std::move(particles), cfg_.material, options, cfg_.relax_criterion);
      sim_.emplace(dem::simulation_from_start(settled, cfg_.material, options, fields));
    } else {
      sim_.emplace(std::move(particles), cfg_.material, options);
      for (const auto& f : fields) sim_->add_external_field(f);
    }
    if (cfg_.initial_spin)
      sim_->edit_particles([&](dem::ParticleArrays& p) { dem::set_rigid_rotation(p, *cfg_.initial_spin); });
    sinter_if_due();
  }

  // Steps while time + dt/2 < t (the stage's loop condition); returns the steps taken.
  std::uint64_t advance_to(double t) {
    const std::uint64_t first = sim_->step_count();
    while (sim_->time() + 0.5 * sim_->time_step() < t) {
      step_some(1000, t);
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    return sim_->step_count() - first;
  }

  void step(std::uint64_t n) {
    for (std::uint64_t done = 0; done < n;) {
      const std::uint64_t k = std::min<std::uint64_t>(1000, n - done);
      step_some(k, INFINITY);
      done += k;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }

  py::dict particles() const { return particles_dict(sim_->particles()); }

  // The fragment analysis the stage makes at the end, at the current time: every
  // touching group (the rule min_spheres is applied in engine.py), sorted by mass.
  py::dict fragments() const {
    const double t = sim_->time();
    dem::OrbitalFrame frame;
    frame.reference = orbit_->state_at(t);
    frame.gravitational_parameter = orbit_->gravitational_parameter();
    frame.reference_energy = orbit_->specific_energy();
    frame.planet = cfg_.planet;
    const dem::FragmentCatalogue cat =
        dem::find_fragments(sim_->particles(), cfg_.fragments, frame, constants::G * cfg_.star.mass);
    const std::size_t n = cat.fragments.size();
    std::vector<double> mass(n), a(n), b(n), c(n), density(n), period(n), lambda(n), energy(n), f_e(n), v_inf(n),
        q(n), e(n), x(n), y(n), z(n), vx(n), vy(n), vz(n);
    py::array_t<std::int64_t> count(static_cast<py::ssize_t>(n)), escaping(static_cast<py::ssize_t>(n));
    for (std::size_t k = 0; k < n; ++k) {
      const dem::Fragment& f = cat.fragments[k];
      mass[k] = f.body.mass;
      count.mutable_at(static_cast<py::ssize_t>(k)) = static_cast<std::int64_t>(f.body.count);
      escaping.mutable_at(static_cast<py::ssize_t>(k)) = f.escaping ? 1 : 0;
      a[k] = f.body.a, b[k] = f.body.b, c[k] = f.body.c, density[k] = f.body.bulk_density;
      period[k] = f.body.effective_spin_period, lambda[k] = f.body.rotation_index;
      energy[k] = f.orbital_energy, f_e[k] = f.energy_change_fraction, v_inf[k] = f.v_infinity;
      q[k] = f.periastron_distance, e[k] = f.eccentricity;
      x[k] = f.body.centre_of_mass.x(), y[k] = f.body.centre_of_mass.y(), z[k] = f.body.centre_of_mass.z();
      vx[k] = f.body.velocity.x(), vy[k] = f.body.velocity.y(), vz[k] = f.body.velocity.z();
    }
    py::dict d;
    d["mass"] = vector_array(mass);
    d["count"] = count;
    d["a"] = vector_array(a), d["b"] = vector_array(b), d["c"] = vector_array(c);
    d["bulk_density"] = vector_array(density);
    d["effective_spin_period"] = vector_array(period);
    d["rotation_index"] = vector_array(lambda);
    d["orbital_energy"] = vector_array(energy);
    d["energy_change_fraction"] = vector_array(f_e);
    d["escaping"] = escaping;
    d["v_infinity"] = vector_array(v_inf);
    d["periastron_distance"] = vector_array(q);
    d["eccentricity"] = vector_array(e);
    d["centre_of_mass"] = xyz_array(x, y, z);
    d["velocity"] = xyz_array(vx, vy, vz);
    py::array_t<std::int64_t> labels(static_cast<py::ssize_t>(cat.particle_fragment.size()));
    std::copy(cat.particle_fragment.begin(), cat.particle_fragment.end(), labels.mutable_data());
    d["particle_fragment"] = labels;
    return d;
  }

  py::dict diagnostics() {  // not const: the potential rebuilds the gravity tree (Simulation::diagnostics)
    const dem::Diagnostics g = sim_->diagnostics();
    py::dict d;
    d["time"] = g.time;
    d["steps"] = g.steps;
    d["kinetic_energy"] = g.kinetic_energy;
    d["rotational_energy"] = g.rotational_energy;
    d["gravitational_energy"] = g.gravitational_energy;
    d["spring_energy"] = g.spring_energy;
    d["cohesion_energy"] = g.cohesion_energy;
    d["external_energy"] = g.external_energy;
    d["total_energy"] = g.total_energy();
    d["contact_count"] = g.contact_count;
    d["max_overlap_fraction"] = g.max_overlap_fraction;
    return d;
  }

  double time() const { return sim_->time(); }
  double time_step() const { return sim_->time_step(); }
  std::uint64_t steps() const { return sim_->step_count(); }
  double start_time() const { return start_; }
  double end_time() const { return cfg_.end_time; }
  bool end_converged() const { return cfg_.end_converged; }
  std::int64_t fragment_min_spheres() const { return cfg_.fragment_min_spheres; }
  double body_mass() const { return body_mass_; }
  double star_mass() const { return cfg_.star.mass; }
  Array reference_position() const {
    const auto s = orbit_->state_at(sim_->time());
    return vector_array({s.position.x(), s.position.y(), s.position.z()});
  }

 private:
  void step_some(std::uint64_t n, double until) {
    py::gil_scoped_release release;
    for (std::uint64_t i = 0; i < n && sim_->time() + 0.5 * sim_->time_step() < until; ++i) {
      sim_->step();
      sinter_if_due();
    }
  }
  void sinter_if_due() {
    if (cfg_.sintering && !sintered_ && sim_->time() >= cfg_.sintering_time) {
      sim_->set_cohesion(cfg_.sintering_cohesion);
      sintered_ = true;
    }
  }

  dem::FlybyConfig cfg_;
  std::optional<KeplerOrbit> orbit_;
  std::optional<dem::Simulation> sim_;
  double start_ = 0.0;
  double body_mass_ = 0.0;
  bool sintered_ = false;
};

// The thermal column of a scene's `thermal` section on a given orbit (the star of the
// scene unless star_mass / flux_1AU are given), integrated from start_time to end_time.
py::dict thermal_column(const std::string& scene, bool is_text, const std::vector<std::string>& removals,
                        const std::vector<std::string>& overrides, double periastron_distance, double eccentricity,
                        double start_time, double end_time, std::optional<double> star_mass,
                        std::optional<double> flux_1AU, double initial_temperature) {
  ConfigNode root = scene_root(scene, is_text, removals, overrides);
  const SceneHeader header = read_scene_header(root, pipeline::all_stage_names());
  const thermal::ThermalSettings s = thermal::read_thermal_settings(root.child("thermal"), header);
  if (!(end_time > start_time)) throw py::value_error("thermal_column: end_time must be after start_time");
  const double mass = star_mass.value_or(header.star.mass);
  const KeplerOrbit orbit(constants::G * mass, periastron_distance, eccentricity);
  const thermal::StellarOrbitFlux flux(orbit, flux_1AU.value_or(header.star.flux_1AU));
  thermal::RunResult r;
  std::vector<double> depths;
  {
    py::gil_scoped_release release;
    const thermal::HeatColumn column(s.grid, s.material, flux, s.column);
    thermal::RunSpec spec;
    spec.start_time = start_time;
    spec.end_time = end_time;
    spec.initial_temperature = initial_temperature;
    spec.output_times = thermal::sample_times(start_time, end_time, s.output.samples, s.output.spacing,
                                              s.output.time_scale);
    spec.probe_depths = s.output.depths;
    spec.species = s.species;
    spec.breakpoints = {0.0};
    spec.rtol = s.rtol, spec.atol = s.atol, spec.max_steps = s.max_steps;
    r = thermal::run_thermal(column, spec);
    depths = spec.probe_depths;
  }
  py::dict d;
  d["time"] = vector_array(r.time);
  d["surface_temperature"] = vector_array(r.surface_temperature);
  d["depths"] = vector_array(depths);
  d["temperature"] = rows_array(r.probe_temperature, depths.size());
  d["front_depth"] = rows_array(r.front_depth, s.species.size());
  std::vector<std::string> names;
  std::vector<double> temperatures;
  for (const auto& sp : s.species) names.push_back(sp.name), temperatures.push_back(sp.temperature);
  d["species_names"] = names;
  d["species_temperature"] = vector_array(temperatures);
  d["deepest_front_depth"] = vector_array(r.deepest_front_depth);
  d["peak_surface_temperature"] = r.peak_surface_temperature;
  d["peak_surface_time"] = r.peak_surface_time;
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "tidalfrag's DEM engine and thermal column in-process (use tidalfrag.engine)";
  m.attr("__version__") = kSoftwareVersion;
  m.attr("git_commit") = kGitCommit;
  // ConfigError, UnitError, ArtifactError and the engine's errors: ValueError / RuntimeError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {  // ArtifactError among them
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  m.def("read_aggregate", [](const std::string& path) { return aggregate_dict(dem::read_aggregate(path)); },
        py::arg("path"), "aggregate.h5 as a dict of arrays (position, velocity, spin N x 3; radius, mass) and "
                         "body_radius, bulk_density");
  m.def("plan_artifact_path",
        [](const std::string& scene, const std::string& out, const std::vector<std::string>& overrides,
           const std::vector<std::string>& removals, const std::string& artifact) {
          return pipeline::load_plan(scene, out, overrides, removals).artifact_path(artifact).string();
        },
        py::arg("scene"), py::arg("out"), py::arg("overrides"), py::arg("removals"), py::arg("artifact"),
        "Where `tidalfrag run` keeps an artifact of the scene (inputs: and --set folders included)");

  py::class_<Flyby>(m, "Flyby")
      .def(py::init<const std::string&, bool, const std::vector<std::string>&, const std::vector<std::string>&,
                    const py::dict&, int>(),
           py::arg("scene"), py::arg("is_text"), py::arg("removals"), py::arg("overrides"), py::arg("pile"),
           py::arg("threads"))
      .def("advance_to", &Flyby::advance_to, py::arg("time"))
      .def("step", &Flyby::step, py::arg("n") = 1)
      .def("particles", &Flyby::particles)
      .def("fragments", &Flyby::fragments)
      .def("diagnostics", &Flyby::diagnostics)
      .def("reference_position", &Flyby::reference_position)
      .def_property_readonly("time", &Flyby::time)
      .def_property_readonly("time_step", &Flyby::time_step)
      .def_property_readonly("steps", &Flyby::steps)
      .def_property_readonly("start_time", &Flyby::start_time)
      .def_property_readonly("end_time", &Flyby::end_time)
      .def_property_readonly("end_converged", &Flyby::end_converged)
      .def_property_readonly("fragment_min_spheres", &Flyby::fragment_min_spheres)
      .def_property_readonly("body_mass", &Flyby::body_mass)
      .def_property_readonly("star_mass", &Flyby::star_mass);

  m.def("thermal_column", &thermal_column, py::arg("scene"), py::arg("is_text"), py::arg("removals"),
        py::arg("overrides"), py::arg("periastron_distance"), py::arg("eccentricity"), py::arg("start_time"),
        py::arg("end_time"), py::arg("star_mass") = py::none(), py::arg("flux_1AU") = py::none(),
        py::arg("initial_temperature") = 10.0);
}
