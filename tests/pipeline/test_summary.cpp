// The dem.h5 headline of `tidalfrag info` and `report` counts fragments under the rule
// recorded in the file (core/fragment_rule.hpp): single spheres are counted apart.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include <cmath>
#include <map>

#include "core/artifact.hpp"
#include "pipeline/registry.hpp"
#include "pipeline/summary.hpp"

namespace {

using namespace tidalfrag;
namespace fs = std::filesystem;

// An artifact of `schema` at test-out/summary/NAME.h5, its content written by `fill`.
fs::path summary_file(const std::string& name, const std::string& schema,
                      const std::function<void(ArtifactWriter&)>& fill) {
  const fs::path dir = fs::path(TIDALFRAG_BINARY_DIR) / "test-out" / "summary";
  fs::create_directories(dir);
  Provenance p;
  p.schema_name = schema;
  const fs::path path = dir / (name + ".h5");
  ArtifactWriter w(path, p);
  fill(w);
  w.commit();
  return path;
}

fs::path dem_file(const std::string& name, std::int64_t min_spheres,
                  const std::function<void(ArtifactWriter&)>& more = nullptr) {
  return summary_file(name, "tidalfrag.dem", [&](ArtifactWriter& w) {
    if (more) more(w);
    w.set_attribute("/", "fragment_min_spheres", min_spheres, "1");
    // a 100-sphere body, two single spheres (one escaping) and a 3-sphere escaping fragment
    w.write("fragments/mass", std::vector<double>{1e9, 2e7, 1e7, 5e6}, "kg", "test data");
    w.write("fragments/count", std::vector<std::int64_t>{100, 1, 1, 3}, "1", "test data");
    w.write("fragments/escaping", std::vector<std::int64_t>{0, 1, 0, 1}, "1", "test data");
    w.write("fragments/c_over_a", std::vector<double>{0.8, 1.0, 1.0, 0.25}, "1", "test data");
    w.write("fragments/effective_spin_period", std::vector<double>{3600.0, 7200.0, 7200.0, 1800.0}, "s",
        "test data");
  });
}

TEST(Summary, DemHeadlineLeavesSingleSpheresOut) {
  const std::string two = pipeline::physics_summary(dem_file("rule2", 2));
  EXPECT_NE(two.find("fragments (>= 2 spheres): 2, 2 with mass >= 1e6 kg (1 escaping, 1 with c/a < 0.3"),
            std::string::npos)
      << two;
  EXPECT_NE(two.find("2 smaller groups"), std::string::npos) << two;
  const std::string one = pipeline::physics_summary(dem_file("rule1", 1));
  EXPECT_NE(one.find("fragments (>= 1 spheres): 4, 4 with mass >= 1e6 kg (2 escaping"), std::string::npos)
      << one;
}

TEST(Summary, DemHeadlineSaysHowTheRunEndedAndWhatItCost) {
  const fs::path path = dem_file("run_line", 2, [](ArtifactWriter& w) {
    w.set_attribute("/", "stop_reason", std::string("converged"));
    w.set_attribute("/", "end_time", 18000.0, "s");
    w.set_attribute("/", "convergence_last_change", 3000.0, "s");
    w.set_attribute("/", "steps", std::int64_t{1640000}, "1");
    w.set_attribute("/", "time_step", 0.0178, "s");
    w.set_attribute("/", "wall_time", 6334.0, "s");
    w.set_attribute("/", "segments", std::int64_t{2}, "1");
  });
  const std::string s = pipeline::physics_summary(path);
  EXPECT_NE(s.find("run: ended at t = +5 h (converged: the fragment table unchanged since +0.833 h); 1640000 steps "
                   "of 0.0178 s in 1h45m over 2 segments"),
            std::string::npos)
      << s;
  // A table without the run's attributes (tidalfrag fragments) has no run line.
  EXPECT_EQ(pipeline::physics_summary(dem_file("no_run_line", 2)).find("run: "), std::string::npos);
}

// The sweep table's dem columns, by hand from the four rows of dem_file: with the
// rule of 2 spheres the fragments are rows 0 (1e9 kg, bound, c/a 0.8) and 3 (5e6 kg,
// escaping, c/a 0.25, f_E 0.3); the whole mass is 1.035e9 kg.
std::map<std::string, double> dem_headlines(const fs::path& path) {
  const StageDescriptor* flyby = pipeline::descriptor_of_artifact("dem");
  if (!flyby || !flyby->output.headlines) return {};
  std::map<std::string, double> out;
  for (const auto& headline : flyby->output.headlines(ArtifactReader(path))) out[headline.name] = headline.value;
  return out;
}

TEST(Summary, DemHeadlinesAreOverFragmentsByTheRule) {
  if (!pipeline::descriptor_of_artifact("dem")) GTEST_SKIP() << "this build has no flyby stage";
  const fs::path path = dem_file("headlines", 2, [](ArtifactWriter& w) {
    w.write("fragments/energy_change_fraction", std::vector<double>{-0.1, 0.9, 0.5, 0.3}, "1", "test data");
  });
  const std::map<std::string, double> h = dem_headlines(path);
  EXPECT_EQ(h.at("fragments"), 2.0);
  EXPECT_EQ(h.at("fragments_1e6kg"), 2.0);
  EXPECT_EQ(h.at("escaping_1e6kg"), 1.0);
  EXPECT_DOUBLE_EQ(h.at("escaping_mass_fraction"), 5e6 / 1.035e9);
  EXPECT_DOUBLE_EQ(h.at("largest_mass_fraction"), 1e9 / 1.035e9);
  EXPECT_EQ(h.at("min_c_over_a"), 0.25);
  EXPECT_EQ(h.at("max_energy_change_fraction"), 0.3);  // not the single sphere's 0.9
  EXPECT_EQ(h.count("end_time"), 0u);                   // a table without the run's attributes
  // With the rule of 1 sphere the single spheres count: the escaping one's f_E leads.
  const std::map<std::string, double> one = dem_headlines(dem_file("headlines1", 1, [](ArtifactWriter& w) {
    w.write("fragments/energy_change_fraction", std::vector<double>{-0.1, 0.9, 0.5, 0.3}, "1", "test data");
  }));
  EXPECT_EQ(one.at("fragments"), 4.0);
  EXPECT_EQ(one.at("max_energy_change_fraction"), 0.9);
  EXPECT_DOUBLE_EQ(one.at("escaping_mass_fraction"), 2.5e7 / 1.035e9);
}

fs::path outgassing_file(const std::string& name, const std::vector<std::string>& verdicts) {
  return summary_file(name, "tidalfrag.outgassing",
                      [&](ArtifactWriter& w) { w.write_strings("bodies/verdict", verdicts, "verdict"); });
}

TEST(Summary, OutgassingVerdictThatDiffersFromThePaperSaysWhy) {
  const std::string agree = pipeline::physics_summary(outgassing_file("agree", {"sufficient: Q_max/Q_req = 2"}));
  EXPECT_EQ(agree.find("paper:"), std::string::npos) << agree;
  const std::string short_ice = pipeline::physics_summary(
      outgassing_file("ice", {"sufficient: ok",
          "insufficient: Q_max/Q_req = 2 ...; margin 0.1 [inventory too small]"}));
  EXPECT_NE(short_ice.find("1 of 2 bodies sufficient"), std::string::npos) << short_ice;
  EXPECT_NE(short_ice.find("paper: sufficient"), std::string::npos) << short_ice;
  EXPECT_NE(short_ice.find("the ice within reach holds less than the outgassed mass"), std::string::npos) << short_ice;
  const std::string slow = pipeline::physics_summary(outgassing_file("rate", {"insufficient: ... [rate too low]"}));
  EXPECT_NE(slow.find("the sublimation-limited rate falls short"), std::string::npos) << slow;
}

}  // namespace
