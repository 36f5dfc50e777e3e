#include "thermal/thermal_output.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/constants.hpp"
#include "thermal/schema/thermal_artifact.hpp"

namespace tidalfrag::thermal {

namespace t = thermal_artifact;

namespace {

// One-element statistics of CVODE, as the one-element integer datasets solver/.
std::vector<std::int64_t> one(long long value) { return {static_cast<std::int64_t>(value)}; }

// Effect ice_retreat: z_i(t), T(z_i), J(t), ice lost and left, per species.
void write_ice_tables(ArtifactWriter& out, const RunDescription& d, const RunResult& r) {
  const auto in_run = [&](const DatasetSpec& spec) { return t::in_run(d.group, spec); };
  const std::size_t n = r.time.size(), K = d.ice->species.size();
  static const std::vector<Column<IceSpecies>> species_columns = {
      {t::ice_species_names, &IceSpecies::name},
      {t::ice_density, &IceSpecies::ice_density},
  };
  write_rows(out, d.ice->species, species_columns, d.group);
  std::vector<double> remaining(r.table_depth.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < K; ++k)
      remaining[i * K + k] = d.ice->species[k].ice_density * std::max(0.0, d.grid->depth() - r.table_depth[i * K + k]);
  write_at(out, in_run(t::ice_initial_table_depth), t::ice_initial_table_depth, d.initial_table_depths);
  for (const auto& [spec, values] : {std::pair<const DatasetSpec*, const std::vector<double>*>{&t::ice_table_depth, &r.table_depth},
                                     {&t::ice_table_temperature, &r.table_temperature},
                                     {&t::ice_flux, &r.table_flux},
                                     {&t::ice_lost, &r.ice_lost},
                                     {&t::ice_remaining, &remaining}})
    write_at(out, in_run(*spec), *spec, Matrix{*values, n, K});
}

// The root-located times at which T at a probe depth crosses a species temperature.
void write_crossings(ArtifactWriter& out, const RunDescription& d, const RunResult& r) {
  static const std::vector<Column<Crossing>> columns = {
      {t::crossing_time, &Crossing::time},
      {t::crossing_depth_index, &Crossing::probe},
      {t::crossing_species_index, &Crossing::species},
      {t::crossing_direction, &Crossing::direction},
  };
  write_rows(out, r.crossings, columns, d.group);
}

void write_solver_statistics(ArtifactWriter& out, const RunDescription& d, const RunResult& r) {
  const auto in_run = [&](const DatasetSpec& spec) { return t::in_run(d.group, spec); };
  const auto& st = r.statistics;
  write_at(out, in_run(t::solver_steps), t::solver_steps, one(st.steps));
  write_at(out, in_run(t::solver_rhs_evaluations), t::solver_rhs_evaluations, one(st.rhs_evaluations));
  write_at(out, in_run(t::solver_jacobian_evaluations), t::solver_jacobian_evaluations, one(st.jacobian_evaluations));
  write_at(out, in_run(t::solver_root_evaluations), t::solver_root_evaluations, one(st.root_evaluations));
  write_at(out, in_run(t::solver_error_test_failures), t::solver_error_test_failures, one(st.error_test_failures));
  write_scalar_at(out, in_run(t::solver_wall_time), t::solver_wall_time, st.wall_time);
  write_at(out, in_run(t::solver_cells), t::solver_cells, one(static_cast<long long>(d.grid->size())));
}

}  // namespace

void write_run(ArtifactWriter& out, const RunDescription& d, const RunResult& r) {
  const auto in_run = [&](const DatasetSpec& spec) { return t::in_run(d.group, spec); };
  write_at(out, in_run(t::time), t::time, r.time);
  write_attribute(out, t::attr::fragment_index, static_cast<std::int64_t>(d.fragment_index), d.group);
  write_attribute(out, t::attr::run_start_time, d.start_time, d.group);
  write_attribute(out, t::attr::run_end_time, d.end_time, d.group);
  write_attribute(out, t::attr::initial_temperature, d.initial_temperature, d.group);
  static const std::vector<Column<Species>> species_columns = {
      {t::species_names, &Species::name},
      {t::species_temperature, &Species::temperature},
  };
  write_rows(out, d.species, species_columns, d.group);
  write_at(out, in_run(t::deepest_front_depth), t::deepest_front_depth, r.deepest_front_depth);
  write_scalar_at(out, in_run(t::peak_surface_temperature), t::peak_surface_temperature, r.peak_surface_temperature);
  write_scalar_at(out, in_run(t::peak_surface_time), t::peak_surface_time, r.peak_surface_time);
  write_at(out, in_run(t::surface_temperature), t::surface_temperature, r.surface_temperature);
  write_at(out, in_run(t::depths), t::depths, d.depths);
  write_at(out, in_run(t::temperature), t::temperature, Matrix{r.probe_temperature, r.time.size(), d.depths.size()});
  write_at(out, in_run(t::front_depth), t::front_depth, Matrix{r.front_depth, r.time.size(), d.species.size()});
  if (d.passage) {
    write_at(out, in_run(t::observation_span), t::observation_span,
             std::vector<double>{d.observation_span.first, d.observation_span.second});
    write_at(out, in_run(t::observation_front_depth), t::observation_front_depth, r.observation_front_depth);
    write_at(out, in_run(t::observation_start_front_depth), t::observation_start_front_depth,
             r.observation_start_front_depth);
  }
  write_at(out, in_run(t::grid_centre), t::grid_centre, d.grid->centre);
  write_at(out, in_run(t::grid_width), t::grid_width, d.grid->width);
  write_at(out, in_run(t::max_temperature), t::max_temperature, r.max_cell_temperature);
  write_at(out, in_run(t::final_temperature), t::final_temperature, r.final_profile);
  write_at(out, in_run(t::profile_time), t::profile_time, r.profile_time);
  write_at(out, in_run(t::profile_temperature), t::profile_temperature,
           Matrix{r.profile_temperature, r.profile_time.size(), d.grid->size()});
  write_crossings(out, d, r);
  write_scalar_at(out, in_run(t::net_surface_energy), t::net_surface_energy, r.net_surface_energy);
  write_scalar_at(out, in_run(t::stored_heat_change), t::stored_heat_change, r.stored_heat_change);
  write_scalar_at(out, in_run(t::latent_energy), t::latent_energy, r.latent_energy);
  if (d.ice) write_ice_tables(out, d, r);
  write_solver_statistics(out, d, r);
}

std::string summarize_thermal_artifact(const ArtifactReader& in) {
  std::ostringstream s;
  char buf[256];
  for (const std::string top : {t::kFormation, t::kPassage}) {
    if (!in.has(top)) continue;
    for (const auto& run : in.list(top)) {
      const std::string g = top + "/" + run + "/";
      const auto names = in.read_strings(g + "species_names");
      const auto deepest = in.read_doubles(g + "deepest_front_depth");
      std::snprintf(buf, sizeof buf, "%s/%s: fragment %g, t = %.6g .. %.6g d, T0 = %g K\n",
                    top.c_str(), run.c_str(), in.attribute_double(top + "/" + run, t::attr::fragment_index.name),
                    in.attribute_double(top + "/" + run, t::attr::run_start_time.name) / constants::day,
                    in.attribute_double(top + "/" + run, t::attr::run_end_time.name) / constants::day,
                    in.attribute_double(top + "/" + run, t::attr::initial_temperature.name));
      s << buf;
      std::snprintf(buf, sizeof buf, "  peak surface %.1f K at %.4g d\n",
                    in.read_scalar(g + "peak_surface_temperature"),
                    in.read_scalar(g + "peak_surface_time") / constants::day);
      s << buf;
      std::vector<double> obs;
      if (in.has(g + "observation_front_depth")) obs = in.read_doubles(g + "observation_front_depth");
      for (std::size_t i = 0; i < names.size(); ++i) {
        std::snprintf(buf, sizeof buf, "  %-14s deepest front %.4f m", names[i].c_str(), deepest[i]);
        s << buf;
        if (i < obs.size()) {
          std::snprintf(buf, sizeof buf, ", by end of observation span %.4f m", obs[i]);
          s << buf;
        }
        s << "\n";
      }
      std::snprintf(buf, sizeof buf, "  solver: %lld cells, %lld steps, %lld rhs, %lld jac, %.3f s\n",
                    static_cast<long long>(in.read_ints(g + "solver/cells").at(0)),
                    static_cast<long long>(in.read_ints(g + "solver/steps").at(0)),
                    static_cast<long long>(in.read_ints(g + "solver/rhs_evaluations").at(0)),
                    static_cast<long long>(in.read_ints(g + "solver/jacobian_evaluations").at(0)),
                    in.read_scalar(g + "solver/wall_time"));
      s << buf;
    }
  }
  return s.str();
}

}  // namespace tidalfrag::thermal
