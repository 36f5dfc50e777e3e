#include "dynamics/ism_history.hpp"

#include <gsl/gsl_randist.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "dynamics/gsl_handles.hpp"

namespace tidalfrag::dynamics {

void validate_phases(const std::vector<IsmPhase>& phases, const std::string& where) {
  if (phases.empty()) throw std::invalid_argument(where + ": no ISM phases; give at least one");
  double total = 0.0;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const auto& p = phases[i];
    std::ostringstream at;
    at << where << ".phases[" << i << "] (" << p.name << ")";
    if (!(p.number_density >= 0.0))
      throw std::invalid_argument(at.str() + ": number_density must be >= 0");
    if (!(p.magnetic_field >= 0.0))
      throw std::invalid_argument(at.str() + ": magnetic_field must be >= 0");
    if (!(p.alfven_speed > 0.0))
      throw std::invalid_argument(at.str() + ": alfven_speed must be > 0");
    if (!(p.residence_fraction >= 0.0 && p.residence_fraction <= 1.0))
      throw std::invalid_argument(at.str() + ": residence_fraction must lie in [0, 1]");
    total += p.residence_fraction;
  }
  if (std::abs(total - 1.0) > 1e-6) {
    std::ostringstream s;
    s << where << ": residence fractions sum to " << total << "; they must sum to 1";
    throw std::invalid_argument(s.str());
  }
}

std::vector<PhaseSegment> build_history(HistoryKind kind, const std::vector<IsmPhase>& phases,
                                        double age, double cycle_time, gsl_rng* rng) {
  if (!(age > 0.0)) throw std::invalid_argument("build_history: age must be > 0");
  std::vector<PhaseSegment> out;
  if (kind == HistoryKind::averaged || phases.size() == 1) {
    out.push_back({0.0, age, kind == HistoryKind::averaged ? -1 : 0});
    return out;
  }
  if (!(cycle_time > 0.0)) throw std::invalid_argument("build_history: cycle_time must be > 0");
  if (kind == HistoryKind::cyclic) {
    double t = 0.0;
    while (t < age) {
      for (std::size_t i = 0; i < phases.size() && t < age; ++i) {
        const double length = phases[i].residence_fraction * cycle_time;
        if (length <= 0.0) continue;
        const double end = std::min(age, t + length);
        out.push_back({t, end, static_cast<int>(i)});
        t = end;
      }
    }
    return out;
  }
  if (!rng) throw std::invalid_argument("build_history: the random history needs an RNG");
  // Phase chosen with probability = residence fraction, each visit exponential with
  // mean cycle_time: the expected share of time in a phase is its fraction.
  std::vector<double> weights;
  for (const auto& p : phases) weights.push_back(p.residence_fraction);
  GslDiscreteTable table(
      gsl_ran_discrete_preproc(weights.size(), weights.data()));
  if (!table) throw std::runtime_error("build_history: gsl_ran_discrete_preproc failed");
  double t = 0.0;
  while (t < age) {
    const int phase = static_cast<int>(gsl_ran_discrete(rng, table.get()));
    const double end = std::min(age, t + gsl_ran_exponential(rng, cycle_time));
    if (!out.empty() && out.back().phase == phase) {
      out.back().end = end;  // merge repeated visits: fewer integrator restarts
    } else {
      out.push_back({t, end, phase});
    }
    t = end;
  }
  return out;
}

std::vector<double> realised_fractions(const std::vector<PhaseSegment>& segments,
                                       std::size_t phase_count) {
  std::vector<double> f(phase_count, 0.0);
  if (segments.empty()) return f;
  const double age = segments.back().end - segments.front().start;
  for (const auto& s : segments)
    if (s.phase >= 0 && static_cast<std::size_t>(s.phase) < phase_count)
      f[s.phase] += (s.end - s.start) / age;
  return f;
}

}  // namespace tidalfrag::dynamics
