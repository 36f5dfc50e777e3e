#include "dem/aggregate/aggregate_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/gsl_handles.hpp"
#include "core/log.hpp"
#include "core/number_format.hpp"
#include "dem/aggregate/aggregate_builder.hpp"
#include "dem/artifact_summaries.hpp"
#include "dem/schema/aggregate_artifact.hpp"
#include "dem/scene/engine_sections.hpp"
#include "dem/engine/work_estimate.hpp"

namespace tidalfrag::dem {
namespace {

Matrix columns(const std::vector<double>& a, const std::vector<double>& b,
               const std::vector<double>& c) {
  return stack_columns(a, b, c);
}

// The stage in one constant (core/stage.hpp): what the pipeline plans, caches, verifies
// and summarises it by.
const StageDescriptor& aggregate_descriptor() {
  static const StageDescriptor descriptor = [] {
    StageDescriptor s;
    s.name = "aggregate";
    s.description = "build a settled self-gravitating rubble pile (power-law spheres)";
    s.artifact = "aggregate";
    s.sections = {"aggregate"};
    s.header_sections = {"seed"};
    s.effects = engine_effects().names();
    s.output = {&aggregate_artifact::schema(), &aggregate_summary, &aggregate_headlines};
    s.example_scene = "configs/aggregate_paper.yaml";
    return s;
  }();
  return descriptor;
}

class AggregateStage : public Stage {
 public:
  const StageDescriptor& descriptor() const override { return aggregate_descriptor(); }

  void configure(ConfigNode& root, const SceneHeader& scene) override {
    ConfigNode a = root.child("aggregate");
    const Dimension none = dim::dimensionless;
    spec_ = AggregateSpec{};
    spec_.count = static_cast<std::size_t>(a.integer("count", 20000, 2, 50000000));
    spec_.radius_ratio = a.quantity("radius_ratio", none, 3.0, Range::closed(1.0, 100.0));
    spec_.size_index = a.quantity("size_index", none, -3.0, Range::closed(-10.0, 0.0));
    // Read only when given, so that scenes without the key keep their aggregate's cache hash.
    if (a.has("size_distribution"))
      spec_.size_law = a.choice<SizeLaw>("size_distribution");
    if (spec_.size_law == SizeLaw::cumulative && !(spec_.size_index < 0.0))
      a.fail("size_index", "must be < 0 with size_distribution: cumulative (N(>r) falls with r)");
    spec_.body_radius = a.quantity("body_radius", dim::length, 100.0, Range::positive());
    spec_.bulk_density = a.quantity("bulk_density", dim::density, 2000.0, Range::positive());
    spec_.initial_packing = a.quantity("initial_packing", none, 0.30, Range::open(0.0, 0.4));
    spec_.packing_guess = a.quantity("packing_guess", none, 0.60, Range::open(0.3, 0.74));
    spec_.drag_time = a.quantity("drag_time", none, 0.25, Range::positive());
    spec_.time_limit = a.quantity("time_limit", none, 30.0, Range::positive());
    spec_.rest_tolerance = a.quantity("rest_tolerance", none, spec_.rest_tolerance, Range::positive());
    spec_.collapse_rest_tolerance =
        a.quantity("collapse_rest_tolerance", none, spec_.collapse_rest_tolerance, Range::positive());
    spec_.collapse_gravity_interval = static_cast<int>(
        a.integer("collapse_gravity_interval", spec_.collapse_gravity_interval, 1, 1000));
    spec_.static_overlap_fraction =
        a.quantity("static_overlap_fraction", none, 0.002, Range::open(0.0, 0.01));
    spec_.steps_per_contact = a.quantity("steps_per_contact", none, 20.0, Range::at_least(5.0));
    spec_.seed = static_cast<std::uint64_t>(scene.seed);
    const DemEffects effects = a.effect_list<DemEffect>(
        "effects", {DemEffect::self_gravity, DemEffect::friction, DemEffect::rolling, DemEffect::twisting},
        engine_effects());
    material_ = read_material(a.child("material"));
    options_ = read_integration(a.child("integration"), effects);
    threads_ = scene.threads;
  }

  // About 740 bytes a particle at peak (particle arrays, neighbour and contact lists,
  // the gravity tree): 5e7 particles were measured heading for ~37 GB.
  ResourceEstimate estimate(const StageContext& context) const override {
    ResourceEstimate e;
    e.memory_bytes = 740.0 * static_cast<double>(spec_.count) + 64.0 * 1048576.0;
    e.key = "aggregate.count";
    e.detail = std::to_string(spec_.count) + " particles x ~740 bytes";
    // Work: both settling phases to their time limits (an upper bound; a pile usually
    // settles in a fraction of it), each at the measured cost of a step at its gravity
    // refresh interval (dem/engine/work_estimate.hpp): the collapse refreshes gravity every
    // collapse_gravity_interval steps, the rest at the integration's interval.
    AggregateStepBound steps;
    try {
      steps = aggregate_step_bound(spec_, material_, options_);
    } catch (const SettingError& e) {  // a given step the settling stiffness cannot take
      context.scene_error("aggregate.integration." + e.key(), e.what());
    }
    // A settling step that overflowed (an absurd k_N, radius or density) is refused here
    // at the key that sets it, not run as 0 steps of NaN seconds.
    if (!(std::isfinite(steps.time_step) && steps.time_step > 0.0))
      context.scene_error(options_.time_step > 0.0 ? "aggregate.integration.time_step"
                          : material_.k_N > 0.0    ? "aggregate.material.k_N"
                                                   : "aggregate.body_radius",
                          "gives a settling time step of " + readable_number(steps.time_step) +
                              " s; allowed: values that make the step finite and > 0");
    const SimulationOptions collapse = collapse_options(spec_, options_);
    const StepCost collapse_cost = engine_step_cost(collapse, spec_.count);
    const StepCost rest_cost = engine_step_cost(options_, spec_.count);
    const double n = static_cast<double>(spec_.count);
    e.cpu_seconds = n * (steps.collapse_steps * collapse_cost.total() + steps.rest_steps * rest_cost.total());
    char detail[200];
    std::snprintf(detail, sizeof detail, "%zu spheres x at most %.3g steps of %.3g s (collapse with gravity every %d steps, then the rest); ",
                  spec_.count, steps.total(), steps.time_step, collapse.gravity_interval);
    e.work_detail = detail + rest_cost.detail;
    e.work_keys = "aggregate.count, aggregate.time_limit, aggregate.material (k_N) or aggregate.integration.time_step";
    return e;
  }

  void run(const StageContext& context, ArtifactWriter& out) override {
    GslErrorsAsStatus gsl_guard;  // GSL errors as status codes, never abort() (the builder draws with gsl_rng)
    SimulationOptions options = options_;
    options.threads = context.threads > 0 ? context.threads : threads_;
    const AggregateResult r = build_aggregate(spec_, material_, options);
    const ParticleArrays& p = r.particles;
    namespace g = aggregate_artifact;
    write(out, g::position, columns(p.x, p.y, p.z));
    write(out, g::velocity, columns(p.vx, p.vy, p.vz));
    write(out, g::spin, columns(p.wx, p.wy, p.wz));
    write(out, spec_.size_law == SizeLaw::cumulative ? g::radius_cumulative : g::radius_differential, p.radius);
    write_attribute(out, g::attr::size_index, spec_.size_index);
    write_attribute(out, g::attr::size_distribution, choice_name(spec_.size_law));
    write(out, g::mass, p.mass);
    write_attribute(out, g::attr::bulk_density, r.bulk_density);
    write_attribute(out, g::attr::body_radius, r.body_radius);
    write_attribute(out, g::attr::particle_density, r.particle_density);
    write_attribute(out, g::attr::max_overlap_fraction, r.max_overlap_fraction);
    write_attribute(out, g::attr::settle_time, r.settle_time);
    write_attribute(out, g::attr::settle_steps, static_cast<std::int64_t>(r.steps));
    write_attribute(out, g::attr::settled, static_cast<std::int64_t>(r.settled ? 1 : 0));
    log::info("aggregate: N " + std::to_string(p.size()) + ", R " + readable_number(r.body_radius) + " m, bulk " +
              readable_number(r.bulk_density) + " kg/m^3, max overlap " +
              readable_number(100 * r.max_overlap_fraction) + "%");
  }

 private:
  AggregateSpec spec_;
  MaterialParameters material_;
  SimulationOptions options_;
  int threads_ = 0;
};

}  // namespace

std::unique_ptr<tidalfrag::Stage> make_aggregate_stage() { return std::make_unique<AggregateStage>(); }

}  // namespace tidalfrag::dem
