// Engine mechanics: neighbour search, thread determinism, checkpoints, scene parsing,
// error reporting.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <string>

#include "core/config.hpp"
#include "core/constants.hpp"
#include "dem/engine/contact_engine.hpp"
#include "dem/engine/neighbour_list.hpp"
#include "dem/engine/spatial_order.hpp"
#include "dem/flyby/relax.hpp"
#include "dem/scene/engine_sections.hpp"
#include "dem_test_support.hpp"

using namespace tidalfrag;
using namespace tidalfrag::dem;
using namespace tidalfrag::dem::testing;

TEST(NeighbourList, FindsEveryPairForARadiusRatioOfTen) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleArrays p;
  for (int i = 0; i < 1500; ++i)
    p.add_sphere(30 * u(gen), 30 * u(gen), 30 * u(gen), 0.2 + 1.8 * std::pow(u(gen), 4), 1.0);
  const double skin = 0.1;
  NeighbourList list;
  list.build(p, skin, 2);
  std::set<std::pair<std::uint32_t, std::uint32_t>> found;
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    ASSERT_LT(list.first[k], list.second[k]);
    if (k) {
      ASSERT_TRUE(std::make_pair(list.first[k - 1], list.second[k - 1]) < std::make_pair(list.first[k], list.second[k]));
    }
    found.emplace(list.first[k], list.second[k]);
  }
  std::size_t expected = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double d = std::sqrt(std::pow(p.x[i] - p.x[j], 2) + std::pow(p.y[i] - p.y[j], 2) + std::pow(p.z[i] - p.z[j], 2));
      if (d < p.radius[i] + p.radius[j] + skin) {
        ++expected;
        EXPECT_TRUE(found.count({i, j})) << i << " " << j;
      }
    }
  EXPECT_EQ(found.size(), expected);
  EXPECT_GT(expected, 500u);
}

namespace {
// Two clumps of spheres 40 m apart (radius 6 m, radii 0.5-1.5 m).
ParticleArrays two_clumps(unsigned seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleArrays p;
  for (double cx : {-20.0, 20.0})
    for (int placed = 0; placed < 400;) {
      const double x = cx + 6 * u(gen), y = 6 * u(gen), z = 6 * u(gen);
      if ((x - cx) * (x - cx) + y * y + z * z > 36.0) continue;
      p.add_sphere(x, y, z, 1.0 + 0.5 * u(gen), 1.0);
      ++placed;
    }
  return p;
}

std::size_t unlisted_touching_pairs(const ParticleArrays& p, const NeighbourList& list) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  for (std::size_t k = 0; k < list.pair_count(); ++k)
    listed.emplace(std::min(list.first[k], list.second[k]), std::max(list.first[k], list.second[k]));
  std::size_t missing = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double s = p.radius[i] + p.radius[j];
      const double d2 = std::pow(p.x[i] - p.x[j], 2) + std::pow(p.y[i] - p.y[j], 2) + std::pow(p.z[i] - p.z[j], 2);
      if (d2 < s * s && !listed.count({i, j})) ++missing;
    }
  return missing;
}
}  // namespace

// The list stays valid under motion that keeps neighbours together (dem/
// block_displacement_check.hpp), however far it carries them, and asks for a rebuild
// whenever a contact could start between spheres it does not hold.
TEST(NeighbourList, KeepsItsPairsUnderCoherentMotionAndNeverMissesAContact) {
  const double skin = 0.2;
  const ParticleArrays p0 = two_clumps(5);
  NeighbourList list;
  list.build(p0, skin, 2);
  const auto moved = [&](auto&& f) {
    ParticleArrays q = p0;
    for (std::size_t i = 0; i < q.size(); ++i) f(q, i);
    return q;
  };
  // Everything carried 30 skins: no rebuild (the classic skin/2 test would rebuild).
  EXPECT_FALSE(list.needs_rebuild(moved([](ParticleArrays& q, std::size_t i) { q.x[i] += 6.0; q.y[i] -= 2.0; }), 2));
  // The clumps drifting apart by 0.5 m each (far blocks may drift apart by up to
  // (L - 2 r_max) / 2 = 1.7 m here, L = 2 (2 r_max + skin)).
  EXPECT_FALSE(list.needs_rebuild(moved([](ParticleArrays& q, std::size_t i) { q.x[i] += q.x[i] > 0 ? 0.5 : -0.5; }), 2));
  // Drifting together by 3 m each: still 24 m apart, but far blocks moved towards each
  // other by more than that bound allows, so it asks.
  EXPECT_TRUE(list.needs_rebuild(moved([](ParticleArrays& q, std::size_t i) { q.x[i] += q.x[i] > 0 ? -3.0 : 3.0; }), 2));
  // One sphere moved by 0.6 skin relative to everything else.
  EXPECT_TRUE(list.needs_rebuild(moved([&](ParticleArrays& q, std::size_t i) { if (i == 123) q.y[i] += 0.6 * skin; }), 2));
  // A slow rigid rotation of one clump about its centre: 1e-3 rad moves its rim by 6 mm.
  EXPECT_FALSE(list.needs_rebuild(moved([](ParticleArrays& q, std::size_t i) {
    if (q.x[i] > 0) {
      const double dx = q.x[i] - 20.0, dy = q.y[i];
      q.x[i] = 20.0 + std::cos(1e-3) * dx - std::sin(1e-3) * dy;
      q.y[i] = std::sin(1e-3) * dx + std::cos(1e-3) * dy;
    }
  }), 2));
  // Random motion fields (drift, rotation of each clump, jitter): whenever the list
  // says it is valid, every touching pair is in it.
  std::mt19937_64 gen(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int kept = 0, asked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double drift = 8.0 * u(gen), apart = 0.8 * u(gen), angle = 0.01 * u(gen), jitter = 0.3 * skin * (1.0 + u(gen));
    const ParticleArrays q = moved([&](ParticleArrays& r, std::size_t i) {
      const double c = r.x[i] > 0 ? 20.0 : -20.0;
      const double dx = r.x[i] - c, dy = r.y[i];
      r.x[i] = c + std::cos(angle) * dx - std::sin(angle) * dy + drift + (c > 0 ? apart : -apart) + jitter * u(gen);
      r.y[i] = std::sin(angle) * dx + std::cos(angle) * dy + jitter * u(gen);
      r.z[i] += jitter * u(gen);
    });
    if (list.needs_rebuild(q, 2)) {
      ++asked;
      continue;
    }
    ++kept;
    ASSERT_EQ(unlisted_touching_pairs(q, list), 0u) << "trial " << trial;
  }
  EXPECT_GT(kept, 5);
  EXPECT_GT(asked, 5);
}

// Two drifting, spinning clusters that collide: the block test keeps the list for many
// steps while both drift, and the run agrees bit for bit with one whose thin skin
// rebuilds the list almost every step, so no contact was missed.
TEST(Simulation, CollidingDriftingClustersMatchAThinSkinBitForBit) {
  MaterialParameters m;
  m.expected_max_speed = 0.05;
  m.cohesion = 2.0;
  ParticleArrays p;
  const double r = 0.5, spacing = 2.0 * r * (1.0 + 1e-3);  // 5 x 5 x 5 lattices, 1.5 m apart
  for (double side : {-1.0, 1.0})
    for (int a = 0; a < 5; ++a)
      for (int b = 0; b < 5; ++b)
        for (int c = 0; c < 5; ++c) {
          const double x = (a - 2) * spacing, y = (b - 2) * spacing, z = (c - 2) * spacing;
          p.add_sphere(x + side * (2.0 * spacing + r + 0.75), y + 0.3 * side, z, r, sphere_mass(r, 2000.0));
          const std::size_t k = p.size() - 1;
          // Both drift at 0.1 m/s along y, close at 0.02 m/s, and spin at 2e-4 rad/s.
          p.vx[k] = -side * 0.01 - 2e-4 * y;
          p.vy[k] = 0.1 + 2e-4 * x;
          p.wz[k] = 2e-4;
        }
  struct Run {
    Simulation sim;
    std::size_t most_contacts;
  };
  const auto run = [&](double skin_fraction) {
    SimulationOptions o;
    o.effects = engine_effects();
    o.gravity = "tree";
    o.gravity_interval = 5;
    o.threads = 2;
    o.skin_fraction = skin_fraction;
    Run out{Simulation(p, m, o), 0};
    const double meet = 1.5 / 0.02;  // the gap closes at 0.02 m/s
    const auto steps = static_cast<int>(1.3 * meet / out.sim.time_step());
    for (int s = 0; s < steps; ++s) {
      out.sim.step();
      if (s % 50 == 0) out.most_contacts = std::max(out.most_contacts, out.sim.quick_diagnostics().contact_count);
    }
    return out;
  };
  Run a = run(0.5), b = run(0.002);
  const Diagnostics da = a.sim.quick_diagnostics(), db = b.sim.quick_diagnostics();
  std::cout << "steps " << a.sim.step_count() << ", rebuilds " << da.neighbour_rebuilds << " (skin 0.5) and "
            << db.neighbour_rebuilds << " (skin 0.002), at most " << a.most_contacts << " contacts\n";
  // The drift alone carries every sphere 0.1 m/s * t; the classic skin/2 test would
  // rebuild once per 0.125 m of it.
  const double classic = 0.1 * a.sim.time() / (0.5 * 0.5 * r);
  EXPECT_LT(static_cast<double>(da.neighbour_rebuilds), 0.25 * classic);
  EXPECT_GT(db.neighbour_rebuilds, 10 * da.neighbour_rebuilds);
  EXPECT_GT(a.most_contacts, 20u);  // the lattices met
  EXPECT_EQ(a.most_contacts, b.most_contacts);
  const auto &pa = a.sim.particles(), &pb = b.sim.particles();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    ASSERT_EQ(pa.x[i], pb.x[i]) << i;
    ASSERT_EQ(pa.vy[i], pb.vy[i]) << i;
    ASSERT_EQ(pa.wz[i], pb.wz[i]) << i;
  }
}

namespace {
MaterialParameters busy_cloud_material() {
  MaterialParameters m;
  m.expected_max_speed = 5e-3;
  m.cohesion = 2.0;
  return m;
}

SimulationOptions busy_cloud_options(int threads, double skin_fraction = 0.5) {
  SimulationOptions o;
  o.effects = engine_effects();
  o.gravity = "tree";
  o.gravity_interval = 5;
  o.threads = threads;
  o.skin_fraction = skin_fraction;
  return o;
}

// A cohesive 300-sphere cloud, slow enough that its contacts persist.
Simulation busy_cloud(const SimulationOptions& o) {
  return Simulation(random_cloud(300, 5.0, 0.5, 2000.0, 11, 1e-3, 1e-3), busy_cloud_material(), o);
}

Simulation busy_cloud(int threads, double skin_fraction = 0.5) {
  return busy_cloud(busy_cloud_options(threads, skin_fraction));
}

// A weak pull towards the origin with a potential energy: the energy diagnostic sums
// it over the particles it is given.
class HarmonicField : public ExternalField {
 public:
  static constexpr double k = 1e-9;  // 1/s^2
  void add_accelerations(double, const ParticleArrays& p, const std::uint32_t*, double* ax, double* ay,
                         double* az) const override {
    for (std::size_t i = 0; i < p.size(); ++i) {
      ax[i] -= k * p.x[i];
      ay[i] -= k * p.y[i];
      az[i] -= k * p.z[i];
    }
  }
  double potential_energy(double, const ParticleArrays& p) const override {
    double u = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      u += 0.5 * k * p.mass[i] * (p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
    return u;
  }
};

// Every sum of the diagnostics, bit for bit: they must not depend on the slots' order
// or on when the contact list was built (a resumed run sorts and builds at its restart).
void expect_same_diagnostics(Simulation& a, Simulation& b) {
  const Diagnostics x = a.diagnostics(), y = b.diagnostics();
  const auto same = [](double u, double v) { return std::memcmp(&u, &v, sizeof u) == 0; };
  const std::pair<const char*, std::pair<double, double>> values[] = {
      {"kinetic", {x.kinetic_energy, y.kinetic_energy}},
      {"rotational", {x.rotational_energy, y.rotational_energy}},
      {"gravitational", {x.gravitational_energy, y.gravitational_energy}},
      {"spring", {x.spring_energy, y.spring_energy}},
      {"cohesion", {x.cohesion_energy, y.cohesion_energy}},
      {"external", {x.external_energy, y.external_energy}},
      {"total", {x.total_energy(), y.total_energy()}},
      {"momentum x", {x.linear_momentum[0], y.linear_momentum[0]}},
      {"angular momentum z", {x.angular_momentum[2], y.angular_momentum[2]}},
      {"max overlap", {x.max_overlap_fraction, y.max_overlap_fraction}},
      {"mean overlap", {x.mean_overlap_fraction, y.mean_overlap_fraction}}};
  for (const auto& [name, v] : values)
    EXPECT_TRUE(same(v.first, v.second)) << name << ": " << std::hexfloat << v.first << " against " << v.second;
  EXPECT_EQ(x.contact_count, y.contact_count);
  EXPECT_NE(x.spring_energy, 0.0);
}

// Every bit of two runs' states: positions, velocities, spins, the contact list and
// each contact's history.
void expect_same_state(const Simulation& a, const Simulation& b, const std::string& label) {
  const auto &p = a.particles(), &q = b.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.x[i], q.x[i]) << label << " " << i;
    ASSERT_EQ(p.vy[i], q.vy[i]) << label << " " << i;
    ASSERT_EQ(p.wz[i], q.wz[i]) << label << " " << i;
  }
  EXPECT_EQ(a.contacts(), b.contacts()) << label;
  const ContactState ca = a.contact_state(), cb = b.contact_state();
  EXPECT_EQ(ca.first, cb.first) << label;
  EXPECT_EQ(ca.second, cb.second) << label;
  EXPECT_EQ(ca.history.sx, cb.history.sx) << label;
  EXPECT_EQ(ca.history.twist, cb.history.twist) << label;
}
}  // namespace

TEST(SpatialOrder, MortonOrderIsAPermutationThatGroupsCells) {
  const ParticleArrays p = random_cloud(400, 10.0, 0.5, 2000.0, 3);
  const auto order = morton_order(p, 2.0);
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
  EXPECT_FALSE(is_identity(order));
  // Consecutive slots along the curve are close: the mean step is a few cells, against
  // about the cloud's radius for the random input order (3.2 m against 10.6 m here).
  const auto mean_step = [&](const std::vector<std::uint32_t>& o) {
    double sum = 0.0;
    for (std::size_t k = 1; k < o.size(); ++k)
      sum += std::hypot(p.x[o[k]] - p.x[o[k - 1]], p.y[o[k]] - p.y[o[k - 1]], p.z[o[k]] - p.z[o[k - 1]]);
    return sum / static_cast<double>(o.size() - 1);
  };
  std::vector<std::uint32_t> input(p.size());
  for (std::size_t k = 0; k < input.size(); ++k) input[k] = static_cast<std::uint32_t>(k);
  EXPECT_LT(mean_step(order), 0.4 * mean_step(input));
  ParticleArrays q = p;
  apply_order(q, order);
  ParticleArrays back;
  to_caller_order(q, order, back);
  EXPECT_EQ(back.x, p.x);
  EXPECT_EQ(back.inertia, p.inertia);
}

TEST(Simulation, BitwiseIdenticalAcrossThreadCounts) {
  Simulation a = busy_cloud(1), b = busy_cloud(2);
  for (int s = 0; s < 400; ++s) {
    a.step();
    b.step();
  }
  EXPECT_GT(a.quick_diagnostics().contact_count, 5u);
  const auto &p = a.particles(), &q = b.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.x[i], q.x[i]) << i;
    ASSERT_EQ(p.vz[i], q.vz[i]) << i;
    ASSERT_EQ(p.wy[i], q.wy[i]) << i;
  }
}

TEST(Simulation, ChangingTheThreadCountMidRunChangesNoBit) {
  // 2 -> 1 -> 2 threads (and once 3, more than it started with) at steps inside
  // gravity cycles and between neighbour rebuilds (a thin skin rebuilds often, so lists
  // are built and checked on every count), against a plain 2-thread run: every bit
  // must agree, with the tree and with the direct sum.
  for (const char* solver : {"tree", "direct"}) {
    SimulationOptions o = busy_cloud_options(2, 0.005);
    o.gravity = solver;
    Simulation a = busy_cloud(o), b = busy_cloud(o);
    const std::map<int, int> switches = {{301, 1}, {702, 2}, {903, 1}, {1104, 3}, {1257, 2}};
    std::set<int> seen;
    for (int s = 0; s < 1500; ++s) {
      if (const auto it = switches.find(s); it != switches.end()) b.set_threads(it->second);
      seen.insert(b.threads());
      a.step();
      b.step();
    }
    EXPECT_EQ(seen, (std::set<int>{1, 2, 3})) << solver;
    EXPECT_EQ(b.options().threads, 2) << solver;
    EXPECT_EQ(a.threads(), 2) << solver;
    EXPECT_GT(a.quick_diagnostics().neighbour_rebuilds, 20u) << solver;
    EXPECT_GT(a.quick_diagnostics().contact_count, 10u) << solver;
    expect_same_state(a, b, solver);
    EXPECT_EQ(a.diagnostics().total_energy(), b.diagnostics().total_energy()) << solver;
  }
  Simulation c = busy_cloud(1);
  EXPECT_THROW(c.set_threads(0), std::invalid_argument);
}

TEST(Simulation, CheckpointRestartIsExact) {
  Simulation a = busy_cloud(1);
  for (int s = 0; s < 500; ++s) a.step();
  const auto path = std::filesystem::temp_directory_path() / "tidalfrag_dem_checkpoint_test.h5";
  a.write_checkpoint(path);
  Simulation b = Simulation::read_checkpoint(path, busy_cloud_material(), a.options());
  std::filesystem::remove(path);
  EXPECT_EQ(b.step_count(), a.step_count());
  EXPECT_EQ(b.time(), a.time());
  for (int s = 0; s < 500; ++s) {
    a.step();
    b.step();
  }
  const auto &p = a.particles(), &q = b.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.x[i], q.x[i]) << i;
    ASSERT_EQ(p.wx[i], q.wx[i]) << i;
  }
  expect_same_diagnostics(a, b);
}

TEST(Simulation, ContactHistorySurvivesNeighbourRebuilds) {
  // A thin skin rebuilds the list far more often than a thick one; the runs must
  // agree bit for bit, which needs every contact's history carried across rebuilds.
  Simulation a = busy_cloud(1, 0.5), b = busy_cloud(1, 0.002);
  for (int s = 0; s < 1500; ++s) {
    a.step();
    b.step();
  }
  EXPECT_GT(b.quick_diagnostics().neighbour_rebuilds, a.quick_diagnostics().neighbour_rebuilds + 20);
  EXPECT_GT(a.quick_diagnostics().contact_count, 10u);
  const auto &p = a.particles(), &q = b.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.x[i], q.x[i]) << i;
    ASSERT_EQ(p.wz[i], q.wz[i]) << i;
  }
}

TEST(Simulation, SpaceFillingCurveOrderChangesNoBit) {
  // The same cloud with the slots sorted along a Morton curve at every rebuild (a thin
  // skin rebuilds often) and with the caller's order kept: every bit must agree.
  SimulationOptions o = busy_cloud_options(2, 0.005);
  Simulation a = busy_cloud(o);
  o.spatial_order = false;
  Simulation b = busy_cloud(o);
  const auto field = std::make_shared<HarmonicField>();
  a.add_external_field(field);
  b.add_external_field(field);
  for (int s = 0; s < 1500; ++s) {
    a.step();
    b.step();
  }
  expect_same_diagnostics(a, b);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < a.slot_ids().size(); ++k) moved += a.slot_ids()[k] != k;
  EXPECT_GT(moved, 250u) << "the slots were not re-sorted";
  for (std::size_t k = 0; k < b.slot_ids().size(); ++k) ASSERT_EQ(b.slot_ids()[k], k);
  EXPECT_GT(a.quick_diagnostics().neighbour_rebuilds, 20u);
  EXPECT_GT(a.quick_diagnostics().contact_count, 10u);
  expect_same_state(a, b, "spatial order");
}

TEST(Simulation, EditParticlesWorksInTheCallersOrder) {
  Simulation a = busy_cloud(1);
  for (int s = 0; s < 50; ++s) a.step();
  const double x7 = a.particles().x[7];
  a.edit_particles([](ParticleArrays& p) { p.vx[7] = 1e-3; });
  EXPECT_EQ(a.particles().vx[7], 1e-3);
  EXPECT_EQ(a.particles().x[7], x7);
  EXPECT_THROW(a.edit_particles([](ParticleArrays& p) { p.resize(3); }), std::invalid_argument);
}

TEST(Simulation, AbortsOnExcessiveOverlapWithIds) {
  MaterialParameters m;
  m.k_N = 1.0;  // far too soft
  ParticleArrays p;
  p.add_sphere(-0.2, 0, 0, 0.1, 1.0);
  p.add_sphere(0.2, 0, 0, 0.1, 1.0);
  p.vx[0] = 1.0;
  p.vx[1] = -1.0;
  SimulationOptions o = contact_only({});
  o.time_step = 1e-3;
  Simulation sim(p, m, o);
  try {
    sim.advance_to(1.0);
    FAIL() << "expected SimulationError";
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("particles 0 and 1"), std::string::npos) << what;
    EXPECT_NE(what.find("t = "), std::string::npos) << what;
  }
}

TEST(Simulation, RejectsUnknownEffectsAndBadParticles) {
  ParticleArrays p;
  p.add_sphere(0, 0, 0, 0.1, 1.0);
  EXPECT_THROW(Simulation(p, MaterialParameters{}, contact_only({DemEffect::stellar_tide})), std::invalid_argument);
  p.radius[0] = -1.0;
  EXPECT_THROW(Simulation(p, MaterialParameters{}, contact_only({})), std::invalid_argument);
}

TEST(SceneParsing, MaterialPresetsAndIntegration) {
  auto root = ConfigNode::load_string(
      "material: {preset: phi38, cohesion_preset: C5.2, eps_N: 0.6}\n"
      "integration: {gravity_interval: 20, opening_angle: 0.3, gravity_solver: direct}\n");
  const MaterialParameters m = read_material(root.child("material"));
  EXPECT_DOUBLE_EQ(m.mu_S, 1.3);
  EXPECT_DOUBLE_EQ(m.beta, 0.7);
  EXPECT_DOUBLE_EQ(m.cohesion, 400.0);
  EXPECT_DOUBLE_EQ(m.eps_N, 0.6);
  EXPECT_DOUBLE_EQ(m.mu_R, 1.05);
  const SimulationOptions o =
      read_integration(root.child("integration"),
                       {DemEffect::self_gravity, DemEffect::friction, DemEffect::stellar_tide});
  EXPECT_EQ(o.gravity_interval, 20);
  EXPECT_EQ(o.gravity, "direct");
  EXPECT_DOUBLE_EQ(o.opening_angle, 0.3);
  EXPECT_EQ(o.effects.names(), (std::vector<std::string>{"self_gravity", "friction"}));
  EXPECT_NO_THROW(root.check_all_used());
  auto bad = ConfigNode::load_string("material: {preset: phi99}\n");
  EXPECT_THROW(read_material(bad.child("material")), ConfigError);
  auto no_gravity = ConfigNode::load_string("integration: {}\n");
  EXPECT_EQ(read_integration(no_gravity.child("integration"), {DemEffect::friction}).gravity, "none");
}

TEST(Material, DerivedStiffnessKeepsTheDesignOverlap) {
  // Two of the heaviest spheres meeting at expected_max_speed overlap by
  // max_overlap_fraction of the smallest radius (undamped bound).
  ParticleArrays p;
  p.add_sphere(-0.31, 0, 0, 0.3, sphere_mass(0.3, 3000));
  p.add_sphere(0.31, 0, 0, 0.3, sphere_mass(0.3, 3000));
  p.add_sphere(5, 0, 0, 0.1, sphere_mass(0.1, 3000));
  p.vx[0] = 0.5;
  p.vx[1] = -0.5;
  MaterialParameters m;
  m.expected_max_speed = 1.0;
  m.eps_N = 1.0;
  Simulation sim(p, m, contact_only({}));
  double worst = 0.0;
  while (sim.time() < 1.0) {
    sim.step();
    worst = std::max(worst, sim.quick_diagnostics().max_overlap_fraction * 0.3 / 0.1);
  }
  EXPECT_NEAR(worst, 0.01, 0.0005);
  EXPECT_NEAR(sim.time_step() * 30.0, sim.material().contact_time, 1e-12);
}

// Default k_N: two heaviest spheres meeting at the pile's escape speed sqrt(2GM/R)
// overlap by 1% of the smallest radius. Scale-free: a pile scaled by s in length at the
// same density has k_N x s^3 and the same contact time.
TEST(Material, EscapeSpeedDefaultIsScaleFree) {
  auto pile = [](double s) {
    ParticleArrays p;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double r = s * (1.0 + 0.5 * ((i + j) % 3));
        p.add_sphere(s * 6.0 * i, s * 6.0 * j, 0.0, r, sphere_mass(r, 2000));
      }
    return p;
  };
  const ParticleArrays small = pile(1.0), big = pile(1000.0);
  MaterialParameters m;  // expected_max_speed = 0: escape speed
  const ResolvedMaterial a = resolve_material(m, small), b = resolve_material(m, big);
  double c[3];
  small.centre_of_mass(c);
  double extent = 0.0;
  for (std::size_t i = 0; i < small.size(); ++i)
    extent = std::max(extent, std::hypot(small.x[i] - c[0], small.y[i] - c[1], small.z[i] - c[2]) + small.radius[i]);
  EXPECT_NEAR(a.impact_speed, std::sqrt(2.0 * tidalfrag::constants::G * small.total_mass() / extent), 1e-6 * a.impact_speed);
  EXPECT_NEAR(b.impact_speed / a.impact_speed, 1000.0, 1e-9);
  EXPECT_NEAR(b.k_N / a.k_N, 1e9, 1e-3);
  EXPECT_NEAR(b.contact_time / a.contact_time, 1.0, 1e-9);
  const double m_max = sphere_mass(2.0, 2000), x = 0.01 * 1.0;
  EXPECT_NEAR(a.k_N, 0.5 * m_max * a.impact_speed * a.impact_speed / (x * x), 1e-9 * a.k_N);
}

TEST(Material, ExpectedMaxSpeedReadsEscapeOrASpeed) {
  auto read = [](const std::string& text) {
    auto root = ConfigNode::load_string(text);
    return read_material(root.child("material")).expected_max_speed;
  };
  EXPECT_EQ(read("material: {}\n"), 0.0);
  EXPECT_EQ(read("material: {expected_max_speed: escape}\n"), 0.0);
  EXPECT_DOUBLE_EQ(read("material: {expected_max_speed: 2 km/s}\n"), 2000.0);
  EXPECT_THROW(read("material: {expected_max_speed: -1 m/s}\n"), ConfigError);
  EXPECT_THROW(read("material: {expected_max_speed: fast}\n"), ConfigError);
}

// dem/relax: a row of spheres squeezed by 1% of their radius (a pile settled with a
// soft spring, seen by a stiff one) relaxes to overlaps far below the start, ends at
// rest, and keeps its centre of mass.
TEST(Relax, SqueezedRowRelaxesToRestAtTheNewSpring) {
  ParticleArrays p;
  const double r = 1.0;
  for (int i = 0; i < 5; ++i) p.add_sphere(i * 1.99 * r, 0.0, 0.0, r, sphere_mass(r, 2000));
  double c0[3];
  p.centre_of_mass(c0);
  MaterialParameters m;
  m.expected_max_speed = 0.1;
  SimulationOptions o;
  o.effects = {DemEffect::friction};
  o.gravity = "none";
  o.threads = 1;
  RelaxReport report;
  const ParticleArrays out = relax_under_contact_law(p, m, o, 200.0, &report);
  EXPECT_NEAR(report.max_overlap_before, 0.01, 1e-6);
  EXPECT_LT(report.max_overlap_after, 1e-4);
  EXPECT_GT(report.steps, 1000u);
  double c1[3];
  out.centre_of_mass(c1);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(c1[a], c0[a], 1e-12);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out.vx[i], 0.0);
    EXPECT_EQ(out.wz[i], 0.0);
  }
  EXPECT_GT(report.radius_change, 0.0);  // the row lengthens as the contacts open
}
