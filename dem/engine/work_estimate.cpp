#include "dem/engine/work_estimate.hpp"

#include "core/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tidalfrag::dem {
namespace {
// The measured figures of work_estimate.hpp.
constexpr double kContactCost = 2.6e-7;    // core-s per particle-step
constexpr double kTreeEvaluation = 2.3e-6;  // core-s per particle per evaluation at theta 0.5
constexpr double kDirectPair = 4.0e-9;      // core-s per pair per evaluation

}  // namespace

StepCost engine_step_cost(const SimulationOptions& options, std::size_t n) {
  StepCost c;
  c.contacts = kContactCost;
  const double interval = std::max(1, options.gravity_interval);
  double evaluation = 0.0;
  std::string gravity = "no self-gravity";
  if (options.gravity == "tree") {
    const double theta = std::max(0.1, options.opening_angle);
    evaluation = kTreeEvaluation * std::pow(0.5 / theta, 1.5);
    gravity = "a tree evaluation (theta " + readable_number(theta, 2) + ") ~" + readable_number(evaluation, 2) + " per particle";
  } else if (options.gravity == "direct") {
    evaluation = kDirectPair * static_cast<double>(n);
    gravity = "a direct-sum evaluation ~" + readable_number(evaluation, 2) + " per particle";
  }
  c.gravity_per_step = evaluation / interval;
  if (evaluation > 0.0) gravity += " every " + std::to_string(static_cast<int>(interval)) + " steps";
  c.detail = "~" + readable_number(c.contacts, 2) + " core-s per particle-step for contacts, " + gravity +
             " (portable build, docs/performance.md)";
  return c;
}

}  // namespace tidalfrag::dem
