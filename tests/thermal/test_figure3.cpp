// Figure 3 of the paper in CI (issue 3, deliverable 6): the three scenes in configs/
// run through the thermal stage and are checked against the paper's statements
// (Methods "Thermal modelling"; SPEC.md section 4) with the one-significant-figure
// tolerance of figure3_runs.hpp. One test per panel, so each scene runs once per
// CTest process. Statements the model misses are in test_figure3_known_failures.cpp,
// asserted at the paper's value.
#include <gtest/gtest.h>

#include "figure3_runs.hpp"

using namespace tidalfrag::thermal::test_support;

namespace {
constexpr double hour = 3600.0;
#define EXPECT_PAPER(measured, paper, statement) \
  EXPECT_NEAR(measured, paper, one_figure_tolerance(paper)) << statement << " (paper: ~" << (paper) << ")"
}  // namespace

TEST(Figure3, PanelA_ParentBody) {
  const auto& f = fig3a();
  EXPECT_PAPER(f.deepest_of("H2O"), 0.2, "H2O ice buried below ~0.2 m is preserved");
  EXPECT_PAPER(f.deepest_of("CO2"), 0.5, "CO2 ice buried below ~0.5 m is preserved");
  EXPECT_GT(f.peak, 1600.0) << "surface above the silicate melting temperature near periastron";
  EXPECT_NEAR(f.peak_time, 0.0, hour) << "peak at periastron";
  // Main text: silicates melt and re-condense ~3 h after periastron.
  double last_molten = -1e300;
  for (std::size_t i = 0; i < f.time.size(); ++i)
    if (f.surface[i] > 1600.0) last_molten = f.time[i];
  EXPECT_PAPER(last_molten / hour, 3.0, "surface re-solidifies ~3 h after periastron");
  // "the subsurface region is almost impervious to the heat of the star"
  const std::size_t P = f.depths.size();
  for (std::size_t i = 0; i < f.time.size(); ++i)
    for (std::size_t p = 0; p < P; ++p)
      if (std::abs(f.time[i]) < 60.0 && f.depths[p] == 0.1) {
        EXPECT_LT(f.temperature[i * P + p], 200.0) << "T(0.1 m) at periastron";
      }
  // SPEC.md: CO driven out to ~3 m over the following 1e5 days (the 28 K at 3 m
  // statement is a known failure).
  EXPECT_PAPER(f.deepest_of("CO"), 3.0, "CO front reaches ~3 m");
}

TEST(Figure3, PanelB_FreshFragment) {
  const auto& f = fig3b();
  EXPECT_PAPER(f.deepest_of("H2O"), 0.1, "fresh fragment: H2O preserved below ~0.1 m");
  EXPECT_PAPER(f.deepest_of("CO2"), 0.2, "fresh fragment: CO2 preserved below ~0.2 m");
  EXPECT_GT(f.peak, 1600.0) << "exposed at periastron, the fresh surface melts too";
}

TEST(Figure3, PanelC_Oumuamua) {
  const auto& f = fig3c();
  EXPECT_PAPER(f.observation_of("H2O"), 0.4, "H2O sublimation reaches ~0.4 m during the observation span");
  EXPECT_LT(f.peak, 1000.0) << "perihelion 0.256 AU: ~790 K equilibrium";
}

TEST(Figure3, AcrossPanelsAndWallTime) {
  const double total = fig3a().seconds + fig3b().seconds + fig3c().seconds;
  for (const char* s : {"H2O", "CO2", "CO"})
    EXPECT_LT(fig3b().deepest_of(s), fig3a().deepest_of(s)) << s << ": the fresh fragment keeps more";
  // Main text: near perihelion the H2O front goes deeper than during formation.
  EXPECT_GT(fig3c().observation_of("H2O"), fig3a().deepest_of("H2O"));
  EXPECT_GT(fig3c().observation_of("H2O"), fig3b().deepest_of("H2O"));
  RecordProperty("figure3_seconds", std::to_string(total));
  std::printf("three Figure 3 scenes: %.3f s\n", total);
  EXPECT_LT(total, 5.0);
}
