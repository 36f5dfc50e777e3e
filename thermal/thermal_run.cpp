#include "thermal/thermal_run.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tidalfrag::thermal {
namespace {

// Root layout, probe-major: (probe p, species s) -> p * S + s.
class ThermalSystem final : public OdeSystem {
 public:
  ThermalSystem(const HeatColumn& column, const std::vector<DepthProbe>& probes,
                const std::vector<Species>& species, bool crossings)
      : column_(column), probes_(probes), species_(species), crossings_(crossings) {}

  std::size_t size() const override { return column_.state_size(); }
  std::size_t lower_bandwidth() const override { return 1; }
  std::size_t upper_bandwidth() const override { return 1; }
  void rhs(double t, const double* y, double* ydot) override { column_.rhs(t, y, ydot); }
  void jacobian(double t, const double* y, JacobianSink& J) override { column_.jacobian(t, y, J); }
  std::size_t root_count() const override {
    return crossings_ ? probes_.size() * species_.size() : 0;
  }
  void roots(double t, const double* y, double* g) override {
    std::size_t k = 0;
    const double* T = y + HeatColumn::kFirstCell;
    const double Ts = column_.surface(t, T[0]).temperature;
    for (const auto& p : probes_) {
      const double Tp = p.temperature(Ts, T);
      // An exact zero would make CVODE stop with "root found at and very near t"
      // (CV_ILL_INPUT) once T changes by less than a rounding step over its probe
      // interval, as at 0.5 m during a passage; "at T_sub" counts as reached.
      for (const auto& s : species_) {
        const double d = Tp - s.temperature;
        g[k++] = d != 0.0 ? d : 1e-300;
      }
    }
  }
  std::string component_name(std::size_t i) const override { return column_.component_name(i); }

 private:
  const HeatColumn& column_;
  const std::vector<DepthProbe>& probes_;
  const std::vector<Species>& species_;
  bool crossings_;
};

void require_inside(const std::vector<double>& times, double a, double b, const char* what) {
  for (double t : times)
    if (!(t >= a && t <= b)) {
      std::ostringstream m;
      m << "thermal run: " << what << " time " << t << " s lies outside the run [" << a << ", " << b
        << "] s";
      throw std::invalid_argument(m.str());
    }
}


void validate(const RunSpec& spec) {
  if (!(spec.end_time > spec.start_time)) {
    std::ostringstream m;
    m << "thermal run: end_time " << spec.end_time << " s must be after start_time "
      << spec.start_time << " s";
    throw std::invalid_argument(m.str());
  }
  if (!(spec.initial_temperature > 0.0))
    throw std::invalid_argument("thermal run: initial_temperature must be positive (K)");
  if (!std::is_sorted(spec.output_times.begin(), spec.output_times.end()) ||
      !std::is_sorted(spec.profile_times.begin(), spec.profile_times.end()))
    throw std::invalid_argument("thermal run: output and profile times must be sorted");
  require_inside(spec.output_times, spec.start_time, spec.end_time, "output");
  require_inside(spec.profile_times, spec.start_time, spec.end_time, "profile");
}

// The initial column: uniform at initial_temperature, or initial_profile; the energy
// ledger starts at zero.
std::vector<double> initial_state(const HeatColumn& column, const RunSpec& spec) {
  const std::size_t n = column.grid().size();
  std::vector<double> y0(column.state_size(), spec.initial_temperature);
  y0[HeatColumn::kLedger] = 0.0;
  if (!spec.initial_profile.empty()) {
    if (spec.initial_profile.size() != n)
      throw std::invalid_argument("thermal run: initial_profile needs one temperature per cell");
    std::copy(spec.initial_profile.begin(), spec.initial_profile.end(),
              y0.begin() + HeatColumn::kFirstCell);
  }
  return y0;
}

SolverSettings solver_settings(const HeatColumn& column, const RunSpec& spec) {
  const DepthGrid& grid = column.grid();
  SolverSettings solver;
  solver.rtol = spec.rtol;
  solver.max_steps = spec.max_steps;
  solver.atol.assign(column.state_size(), spec.atol);
  // The ledger is an energy: an atol-sized temperature error spread over the column.
  solver.atol[HeatColumn::kLedger] =
      spec.atol * column.material().volumetric_heat_capacity() * grid.depth();
  return solver;
}

// Where the integrator must stop exactly: the breakpoints inside the run, then its end.
std::vector<double> stop_times(const RunSpec& spec) {
  std::vector<double> stops;
  for (double b : spec.breakpoints)
    if (b > spec.start_time && b < spec.end_time) stops.push_back(b);
  std::sort(stops.begin(), stops.end());
  stops.push_back(spec.end_time);
  return stops;
}

// The maximum of a unimodal f on [a, b] by golden-section search (60 steps at most, to
// a relative 1e-9): where the surface temperature peaks inside one solver step.
template <class F>
double golden_section_maximum(const F& f, double a, double b) {
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - phi * (b - a), d = a + phi * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < 60 && (b - a) > 1e-9 * (std::abs(a) + std::abs(b) + 1.0); ++it) {
    if (fc > fd) {
      b = d, d = c, fd = fc, c = b - phi * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + phi * (b - a), fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

RunResult run_thermal(const HeatColumn& column, const RunSpec& spec) {
  validate(spec);

  const DepthGrid& grid = column.grid();
  const std::size_t n = grid.size();
  std::vector<DepthProbe> probes;
  for (double z : spec.probe_depths) probes.push_back(make_probe(grid, z));
  const std::size_t P = probes.size(), S = spec.species.size();

  const std::vector<double> y0 = initial_state(column, spec);
  const double initial_heat = column.stored_heat(y0.data() + HeatColumn::kFirstCell);

  const SolverSettings solver = solver_settings(column, spec);

  ThermalSystem thermal_system(column, probes, spec.species, spec.locate_crossings && P * S > 0);
  CvodeIntegrator integrator(thermal_system, spec.start_time, y0, solver);

  RunResult r;
  r.time.reserve(spec.output_times.size());
  TemperatureEnvelope envelope(n);
  std::vector<double> work(column.state_size());

  auto surface_T = [&](double t, const double* y) {
    return column.surface(t, y[HeatColumn::kFirstCell]).temperature;
  };
  auto record_sample = [&](double t, const double* y) {
    const double* T = y + HeatColumn::kFirstCell;
    const double Ts = surface_T(t, y);
    r.time.push_back(t);
    r.surface_temperature.push_back(Ts);
    for (const auto& p : probes) r.probe_temperature.push_back(p.temperature(Ts, T));
    for (const auto& s : spec.species) r.front_depth.push_back(front_depth(grid, Ts, T, s.temperature));
    envelope.update(Ts, T);
  };
  auto record_profile = [&](double t, const double* y) {
    r.profile_time.push_back(t);
    r.profile_temperature.insert(r.profile_temperature.end(), y + HeatColumn::kFirstCell,
                                 y + HeatColumn::kFirstCell + n);
  };
  // The deepest front reached by a span boundary: the envelope so far plus the state then.
  auto deepest_by = [&](double t, const double* y, std::vector<double>& into) {
    TemperatureEnvelope e = envelope;
    e.update(surface_T(t, y), y + HeatColumn::kFirstCell);
    for (const auto& s : spec.species) into.push_back(e.deepest_front(grid, s.temperature));
  };
  // Span boundaries still to record: the start (observation_start_front_depth; a start
  // before the run is recorded from the initial state) and the end.
  struct SpanMark {
    double time;
    std::vector<double>* into;
  };
  std::vector<SpanMark> span_marks;
  if (spec.observation_span) {
    const double span_end = spec.observation_span->second;
    if (!(span_end >= spec.start_time && span_end <= spec.end_time)) {
      std::ostringstream m;
      m << "thermal run: observation span end " << span_end << " s lies outside the run";
      throw std::invalid_argument(m.str());
    }
    span_marks.push_back({std::max(spec.start_time, spec.observation_span->first),
                          &r.observation_start_front_depth});
    span_marks.push_back({span_end, &r.observation_front_depth});
  }
  std::size_t next_out = 0, next_profile = 0, next_mark = 0;
  // Events at the start time come from the initial state.
  envelope.update(surface_T(spec.start_time, y0.data()), y0.data() + HeatColumn::kFirstCell);
  r.peak_surface_temperature = surface_T(spec.start_time, y0.data());
  r.peak_surface_time = spec.start_time;
  while (next_out < spec.output_times.size() && spec.output_times[next_out] <= spec.start_time)
    record_sample(spec.start_time, y0.data()), ++next_out;
  while (next_profile < spec.profile_times.size() && spec.profile_times[next_profile] <= spec.start_time)
    record_profile(spec.start_time, y0.data()), ++next_profile;
  while (next_mark < span_marks.size() && span_marks[next_mark].time <= spec.start_time)
    deepest_by(spec.start_time, y0.data(), *span_marks[next_mark++].into);

  const std::vector<double> stops = stop_times(spec);
  std::size_t stop_index = 0;

  std::vector<double> rate(column.state_size());
  auto surface_rate = [&](double tt) {
    integrator.interpolate(tt, work.data());
    integrator.interpolate_derivative(tt, rate.data());
    return column.surface_temperature_rate(tt, work.data(), rate.data());
  };
  auto interpolated_surface = [&](double tt) {
    integrator.interpolate(tt, work.data());
    return surface_T(tt, work.data());
  };
  double t = spec.start_time;
  while (t < spec.end_time) {
    const double t_stop = stops[stop_index];
    const auto event = integrator.advance(t_stop);
    const double t_prev = t;
    t = integrator.time();
    const double* y = integrator.state().data();
    // Output samples (which feed the envelope) and span marks inside this step, in time
    // order, so a mark sees no sample taken after it.
    const auto state_at = [&](double when) -> const double* {
      if (when == t) return y;
      integrator.interpolate(when, work.data());
      return work.data();
    };
    for (;;) {
      constexpr double never = std::numeric_limits<double>::infinity();
      const double t_out =
          next_out < spec.output_times.size() && spec.output_times[next_out] <= t ? spec.output_times[next_out] : never;
      const double t_mark =
          next_mark < span_marks.size() && span_marks[next_mark].time <= t ? span_marks[next_mark].time : never;
      if (t_out == never && t_mark == never) break;
      if (t_mark <= t_out) {
        deepest_by(t_mark, state_at(t_mark), *span_marks[next_mark++].into);
      } else {
        record_sample(t_out, state_at(t_out));
        ++next_out;
      }
    }
    while (next_profile < spec.profile_times.size() && spec.profile_times[next_profile] <= t) {
      const double tp = spec.profile_times[next_profile++];
      if (tp == t) {
        record_profile(t, y);
      } else {
        integrator.interpolate(tp, work.data());
        record_profile(tp, work.data());
      }
    }
    const double Ts = surface_T(t, y);
    envelope.update(Ts, y + HeatColumn::kFirstCell);
    if (Ts > r.peak_surface_temperature) {
      r.peak_surface_temperature = Ts;
      r.peak_surface_time = t;
    }
    // [t_prev, t] lies inside the last step, where the polynomial is valid.
    if (spec.locate_peak && t > t_prev && surface_rate(t_prev) > 0.0 && surface_rate(t) <= 0.0) {
      const double tm = golden_section_maximum(interpolated_surface, t_prev, t);
      const double Tm = interpolated_surface(tm);
      if (Tm > r.peak_surface_temperature) {
        r.peak_surface_temperature = Tm;
        r.peak_surface_time = tm;
      }
      envelope.update(Tm, work.data() + HeatColumn::kFirstCell);
    }
    if (event == CvodeIntegrator::Event::root) {
      const auto& found = integrator.roots_found();
      for (std::size_t j = 0; j < found.size(); ++j) {
        if (found[j] == 0) continue;
        r.crossings.push_back({t, static_cast<int>(j / S), static_cast<int>(j % S), found[j]});
      }
    }
    if (event == CvodeIntegrator::Event::stop && stop_index + 1 < stops.size()) ++stop_index;
  }

  const double* y = integrator.state().data();
  r.max_cell_temperature = envelope.cell_max();
  for (const auto& s : spec.species) r.deepest_front_depth.push_back(envelope.deepest_front(grid, s.temperature));
  r.net_surface_energy = y[HeatColumn::kLedger];
  r.stored_heat_change = column.stored_heat(y + HeatColumn::kFirstCell) - initial_heat;
  r.final_profile.assign(y + HeatColumn::kFirstCell, y + HeatColumn::kFirstCell + n);
  r.statistics = integrator.statistics();
  return r;
}

}  // namespace tidalfrag::thermal
