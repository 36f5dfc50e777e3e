#pragma once
// The sequence of ISM phases an ISO passes through over its age. The paper
// (Methods "Motion relative to the LSR") weighs warm gas, cold neutral gas and
// molecular clouds by the fraction of time spent in each; a history turns those
// residence fractions into piecewise-constant segments for the drift ODE.
#include <gsl/gsl_rng.h>

#include <string>
#include <vector>

#include "dynamics/drift_physics.hpp"
#include "core/choice.hpp"

namespace tidalfrag::dynamics {

enum class HistoryKind {
  averaged,  // one segment with residence-weighted mean coefficients
  cyclic,    // phases in the listed order, each for fraction * cycle_time, repeated
  random     // visits drawn with probability = residence fraction, exponential durations
};


struct PhaseSegment {
  double start = 0.0;  // s since ejection
  double end = 0.0;    // s
  int phase = -1;      // index into the phase list; -1 for the averaged medium
};

// Checks names, non-negative fractions summing to 1 (within 1e-6), positive n, B, v_A.
void validate_phases(const std::vector<IsmPhase>& phases, const std::string& where);

// Segments covering [0, age] without gaps. `cycle_time` is the period of the cyclic
// history and the mean visit duration of the random one. `rng` is used (and
// required) only for the random history.
std::vector<PhaseSegment> build_history(HistoryKind kind, const std::vector<IsmPhase>& phases,
                                        double age, double cycle_time, gsl_rng* rng = nullptr);

// Fraction of [0, age] spent in each phase by a history (for checks and output).
std::vector<double> realised_fractions(const std::vector<PhaseSegment>& segments,
                                       std::size_t phase_count);

}  // namespace tidalfrag::dynamics

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dynamics::HistoryKind> {
  using H = dynamics::HistoryKind;
  static constexpr std::pair<H, const char*> entries[] = {{H::averaged, "averaged"}, {H::cyclic, "cyclic"},
                                                          {H::random, "random"}};
};
