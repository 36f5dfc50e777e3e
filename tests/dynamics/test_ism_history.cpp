// ISM phase histories: coverage, residence fractions, reproducibility.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/constants.hpp"
#include "dynamics/drift_integrator.hpp"
#include "dynamics/gsl_handles.hpp"
#include "dynamics/ism_history.hpp"

using namespace tidalfrag::dynamics;
namespace c = tidalfrag::constants;

namespace {
const std::vector<IsmPhase> kPhases{{"warm", 1e6, 1e-9, 1e3, 0.6},
                                    {"cold_neutral", 1e8, 1e-9, 1e3, 0.39},
                                    {"molecular_cloud", 1e10, 3e-9, 1e3, 0.01}};

void expect_contiguous(const std::vector<PhaseSegment>& s, double age) {
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.front().start, 0.0);
  EXPECT_EQ(s.back().end, age);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_EQ(s[i].start, s[i - 1].end);
}
}  // namespace

TEST(IsmHistory, CyclicHistoryHasExactFractions) {
  const auto s = build_history(HistoryKind::cyclic, kPhases, 10 * c::Gyr, 100e6 * c::yr);
  expect_contiguous(s, 10 * c::Gyr);
  const auto f = realised_fractions(s, 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[i], kPhases[i].residence_fraction, 1e-9);
}

TEST(IsmHistory, RandomHistoryIsSeededAndMatchesFractionsOnAverage) {
  auto r1 = make_rng(7, 3), r2 = make_rng(7, 3), r3 = make_rng(7, 4);
  const double age = 1000 * c::Gyr;  // ~1e5 visits of 10 Myr
  const auto a = build_history(HistoryKind::random, kPhases, age, 1e7 * c::yr, r1.get());
  const auto b = build_history(HistoryKind::random, kPhases, age, 1e7 * c::yr, r2.get());
  const auto d = build_history(HistoryKind::random, kPhases, age, 1e7 * c::yr, r3.get());
  expect_contiguous(a, age);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].end, b[i].end);
  EXPECT_FALSE(a.size() == d.size() && a[1].end == d[1].end);  // another stream differs
  const auto f = realised_fractions(a, 3);
  EXPECT_NEAR(f[0], 0.6, 0.02);
  EXPECT_NEAR(f[1], 0.39, 0.02);
  EXPECT_NEAR(f[2], 0.01, 0.003);
  EXPECT_THROW(build_history(HistoryKind::random, kPhases, age, 1e7 * c::yr, nullptr),
               std::invalid_argument);
}

TEST(IsmHistory, PhaseValidation) {
  auto bad = kPhases;
  bad[0].residence_fraction = 0.5;  // sums to 0.9
  EXPECT_THROW(validate_phases(bad, "drift.ism"), std::invalid_argument);
  EXPECT_THROW(validate_phases({}, "drift.ism"), std::invalid_argument);
  EXPECT_NO_THROW(validate_phases(kPhases, "drift.ism"));
  EXPECT_THROW(tidalfrag::choice_from_name<HistoryKind>("periodic"), std::invalid_argument);
}

TEST(IsmHistory, FastCyclingApproachesTheAveragedMedium) {
  // With a cycle much shorter than the relaxation time the piecewise history acts
  // like the residence-averaged coefficients.
  DriftProblem p;
  p.body = {100.0, 10.0, 1000.0};
  p.heating = {1e4, c::Gyr};
  p.phases = kPhases;
  p.age = 20 * c::Gyr;
  p.history = {{0.0, p.age, -1}};
  const auto averaged = integrate_drift(p, IntegratorSettings{}, {p.age});
  p.history = build_history(HistoryKind::cyclic, kPhases, p.age, 1e6 * c::yr);
  const auto cycled = integrate_drift(p, IntegratorSettings{}, {p.age});
  EXPECT_GT(cycled.restarts, 1000);
  EXPECT_NEAR(cycled.final_speed / averaged.final_speed, 1.0, 2e-3);
}
