// Rubble-pile builder and the aggregate stage (SPEC.md section 3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/artifact.hpp"
#include "core/scene.hpp"
#include "dem/aggregate_builder.hpp"
#include "dem/aggregate_stage.hpp"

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
  const SceneHeader header = read_scene_header(root, {"aggregate", "flyby", "thermal", "drift", "outgassing"});
  auto stage = make_aggregate_stage();
  stage->configure(root, header);
  root.check_all_used();
  Provenance prov;
  prov.schema_name = stage->schema_name();
  const auto path = dir / "aggregate.h5";
  {
    ArtifactWriter w(path, prov);
    StageContext ctx;
    ctx.scene = &header;
    ctx.output_dir = dir;
    ctx.threads = 1;
    stage->run(ctx, w);
    w.commit();
  }
  ArtifactReader r(path, "tidalfrag.aggregate");
  EXPECT_EQ(r.shape("particles/position"), (std::vector<std::size_t>{150, 3}));
  EXPECT_EQ(r.units("particles/radius"), "m");
  EXPECT_NEAR(r.attribute_double("/", "body_radius"), 50.0, 1.0);
  EXPECT_NEAR(r.attribute_double("/", "bulk_density"), 2000.0, 40.0);
  std::filesystem::remove_all(dir);
}
