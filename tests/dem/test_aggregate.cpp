// Rubble-pile builder and the aggregate stage (docs/model.md section 3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/artifact.hpp"
#include "core/scene.hpp"
#include "dem/aggregate/aggregate_builder.hpp"
#include "dem/aggregate/aggregate_stage.hpp"
#include "tests/support/stage_artifact.hpp"
#include "tests/support/stage_names.hpp"

using namespace tidalfrag;
using namespace tidalfrag::dem;

TEST(Aggregate, RadiiFollowTheMinusThreePowerLaw) {
  const auto r = draw_power_law_radii(200000, 3.0, -3.0, 5);
  EXPECT_GE(r.back(), 1.0);
  EXPECT_LE(r.front(), 3.0);
  // CDF of dN/dr ~ r^-3 on [1, 3]: F(2) = (1 - 1/4) / (1 - 1/9) = 0.84375.
  std::size_t below = 0;
  for (double v : r) below += v < 2.0;
  EXPECT_NEAR(static_cast<double>(below) / r.size(), 0.84375, 0.003);
}

namespace {
// Kolmogorov-Smirnov distance between sorted-descending radii and dN/dr ~ r^k on [1, R].
double ks_distance(const std::vector<double>& descending, double R, double k) {
  const std::size_t n = descending.size();
  double d = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = descending[n - 1 - i];  // ascending
    const double F = (std::pow(r, k + 1) - 1.0) / (std::pow(R, k + 1) - 1.0);
    d = std::max({d, std::abs(F - static_cast<double>(i) / n), std::abs(F - static_cast<double>(i + 1) / n)});
  }
  return d;
}
}  // namespace

TEST(Aggregate, SizeLawDifferentialOrCumulative) {
  // d ln N / d ln S = -3 read as dN/dr ~ r^-3 (differential) or N(>r) ~ r^-3 (dN/dr ~ r^-4).
  EXPECT_EQ(differential_size_index(-3.0, SizeLaw::differential), -3.0);
  EXPECT_EQ(differential_size_index(-3.0, SizeLaw::cumulative), -4.0);
  EXPECT_EQ(tidalfrag::choice_from_name<SizeLaw>("cumulative"), SizeLaw::cumulative);
  EXPECT_THROW(tidalfrag::choice_from_name<SizeLaw>("log"), std::invalid_argument);
  const std::size_t n = 200000;
  const double R = 3.0, limit = 1.63 / std::sqrt(static_cast<double>(n));  // KS, 1% level
  for (SizeLaw law : {SizeLaw::differential, SizeLaw::cumulative}) {
    const double k = differential_size_index(-3.0, law);
    const auto r = draw_power_law_radii(n, R, k, 11);
    const double own = ks_distance(r, R, k);
    const double other = ks_distance(r, R, law == SizeLaw::cumulative ? -3.0 : -4.0);
    std::printf("%s: KS distance %.4f to its law, %.4f to the other (1%% limit %.4f)\n",
                tidalfrag::choice_name(law).c_str(), own, other, limit);
    EXPECT_LT(own, limit) << tidalfrag::choice_name(law);
    EXPECT_GT(other, 10 * limit) << tidalfrag::choice_name(law);
    // The cumulative reading in its own terms: N(>r) ~ r^-3 - R^-3 (truncated at r_max),
    // so ln N(>1) - ln N(>1.2) = ln[(1 - R^-3) / (1.2^-3 - R^-3)].
    if (law == SizeLaw::cumulative) {
      auto above = [&](double x) {
        return static_cast<double>(std::count_if(r.begin(), r.end(), [x](double v) { return v > x; }));
      };
      const double measured = std::log(above(1.0) / above(1.2));
      const double expected = std::log((1.0 - std::pow(R, -3.0)) / (std::pow(1.2, -3.0) - std::pow(R, -3.0)));
      EXPECT_NEAR(measured, expected, 0.01);
    }
  }
}

namespace {
// Configures and runs the aggregate stage of `root` into dir/aggregate.h5 (one thread).
std::filesystem::path run_aggregate_stage(ConfigNode& root, const std::filesystem::path& dir) {
  const SceneHeader header = read_scene_header(root, stage_testing::program_stage_names());
  auto stage = make_aggregate_stage();
  stage->configure(root, header);
  root.check_all_used();
  return stage_testing::write_stage_artifact(*stage, header, root, dir);
}
}  // namespace

TEST(Aggregate, BuilderDrawsTheChosenLaw) {
  // The builder's radii, scaled by their largest, are the draws of the chosen law.
  const auto dir = std::filesystem::temp_directory_path() / "tidalfrag_aggregate_size_law_test";
  std::filesystem::create_directories(dir);
  auto root = ConfigNode::load_string(
      "name: t\nstages: [aggregate]\noutput_dir: " + dir.string() + "\nseed: 4\n"
      "star: {mass: 0.5 M_sun}\norbit: {periastron_distance: 3.5e8 m, eccentricity: 1}\n"
      "aggregate: {count: 60, time_limit: 1, size_distribution: cumulative, integration: {gravity_interval: 2}}\n");
  const auto path = run_aggregate_stage(root, dir);
  ArtifactReader r(path, "tidalfrag.aggregate");
  EXPECT_EQ(r.attribute("/", "size_distribution"), "cumulative");
  auto radii = r.read_doubles("particles/radius");
  std::sort(radii.begin(), radii.end(), std::greater<double>());
  const auto expect = draw_power_law_radii(60, 3.0, -4.0, 4);
  const auto differential = draw_power_law_radii(60, 3.0, -3.0, 4);
  ASSERT_EQ(radii.size(), expect.size());
  double worst = 0.0, worst_other = 0.0;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    worst = std::max(worst, std::abs(radii[i] / radii[0] - expect[i] / expect[0]));
    worst_other = std::max(worst_other, std::abs(radii[i] / radii[0] - differential[i] / differential[0]));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(worst_other, 1e-3);
  std::filesystem::remove_all(dir);
  // Bad input names the key.
  for (const char* bad : {"{size_distribution: cumulative, size_index: 0}", "{size_distribution: log}"}) {
    auto b = ConfigNode::load_string(
        std::string("name: t\nstages: [aggregate]\nstar: {mass: 0.5 M_sun}\n"
                    "orbit: {periastron_distance: 3.5e8 m}\naggregate: ") + bad + "\n");
    const SceneHeader h = read_scene_header(b, {"aggregate"});
    EXPECT_THROW(make_aggregate_stage()->configure(b, h), ConfigError) << bad;
  }
}

namespace {
void check_aggregate(std::size_t count, double tolerance_overlap) {
  AggregateSpec spec;
  spec.count = count;
  spec.seed = 42;
  SimulationOptions o;
  o.threads = 1;
  o.gravity_interval = 5;
  const AggregateResult r = build_aggregate(spec, MaterialParameters{}, o);
  const ParticleArrays& p = r.particles;
  // Independent recomputation from the particles.
  double c[3];
  p.centre_of_mass(c);
  const double R = second_moment_radius(p);
  const double bulk = p.total_mass() / (4.0 / 3.0 * M_PI * R * R * R);
  double outer = 0.0, speed = 0.0, r_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    outer = std::max(outer, std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]) + p.radius[i]);
    r_max = std::max(r_max, p.radius[i]);
    speed = std::max(speed, std::fabs(p.vx[i]) + std::fabs(p.vy[i]) + std::fabs(p.vz[i]));
  }
  std::printf("aggregate N=%zu: R=%.3f m, outer %.2f m, bulk %.2f kg/m^3, particle density %.1f, "
              "max overlap %.4f%%, K/|U| %.2e, settled %d after %.0f s (%llu steps)\n",
              count, R, outer, bulk, r.particle_density, 100 * r.max_overlap_fraction, r.kinetic_to_potential,
              r.settled, r.settle_time, static_cast<unsigned long long>(r.steps));
  EXPECT_TRUE(r.settled);
  EXPECT_NEAR(bulk / 2000.0, 1.0, 0.02);
  EXPECT_NEAR(R / 100.0, 1.0, 0.02);
  EXPECT_LT(outer, R + 2.0 * r_max) << "no particle left outside the body's surface layer";
  EXPECT_LT(r.max_overlap_fraction, tolerance_overlap);
  EXPECT_LT(r.kinetic_to_potential, 1e-8);
  EXPECT_NEAR(std::hypot(c[0], c[1], c[2]), 0.0, 1e-9);
  EXPECT_EQ(speed, 0.0);
  EXPECT_GT(r.particle_density, 2000.0);  // packing fraction below 1
}
}  // namespace

TEST(Aggregate, SmallPileSettlesToTheRequestedBody) { check_aggregate(150, 0.01); }

TEST(Aggregate, StageWritesTheArtifact) {
  const auto dir = std::filesystem::temp_directory_path() / "tidalfrag_aggregate_stage_test";
  std::filesystem::create_directories(dir);
  auto root = ConfigNode::load_string(
      "name: t\nstages: [aggregate]\noutput_dir: " + dir.string() + "\nseed: 3\n"
      "star: {mass: 0.5 M_sun, radius: 0.46 R_sun}\norbit: {periastron_distance: 3.5e8 m, eccentricity: 1}\n"
      "aggregate: {count: 150, body_radius: 50 m, integration: {gravity_interval: 2}}\n");
  const auto path = run_aggregate_stage(root, dir);
  ArtifactReader r(path, "tidalfrag.aggregate");
  EXPECT_EQ(r.shape("particles/position"), (std::vector<std::size_t>{150, 3}));
  EXPECT_EQ(r.units("particles/radius"), "m");
  EXPECT_NEAR(r.attribute_double("/", "body_radius"), 50.0, 1.0);
  EXPECT_NEAR(r.attribute_double("/", "bulk_density"), 2000.0, 40.0);
  std::filesystem::remove_all(dir);
}
