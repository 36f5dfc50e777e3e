#include "dynamics/outgassing_stage.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/log.hpp"
#include "dynamics/drift_settings.hpp"
#include "dynamics/fragment_table.hpp"
#include "dynamics/gsl_handles.hpp"
#include "dynamics/outgassing_check.hpp"
#include "dynamics/model_production.hpp"
#include "dynamics/thermal_depths.hpp"
#include "dynamics/artifact_summaries.hpp"
#include "dynamics/schema/drift_artifact.hpp"

namespace tidalfrag::dynamics {

namespace {

namespace c = tidalfrag::constants;

struct OutgassingSettings {
  OutgassingInputs nominal;  // body, physics and span; depths filled at run time
  BodySource body_source = BodySource::scene;
  FragmentSelection fragments;
  std::string species = "H2O";
  std::optional<double> dry_depth, reached_depth, span_start_depth;  // scene overrides of thermal.h5
  std::optional<double> mean_illumination;  // scene override of thermal.h5's column illumination
  bool span_given = false;
  double observed_mass_loss = 1.2e6;  // kg, the paper's estimate for two months
};

OutgassingSettings read_outgassing_settings(ConfigNode o) {
  OutgassingSettings s;
  auto& in = s.nominal;
  ConfigNode body = o.child("body");
  s.body_source = body.choice<BodySource>("source", BodySource::scene);
  in.a = body.quantity("semi_major_axis", dim::length, 100.0, Range::positive());
  in.b = body.quantity("intermediate_axis", dim::length, 10.0, Range::positive());
  in.c = body.quantity("semi_minor_axis", dim::length, 10.0, Range::positive());
  if (in.b > in.a) body.fail("intermediate_axis", "exceeds semi_major_axis; allowed: a >= b >= c");
  if (in.c > in.b) body.fail("semi_minor_axis", "exceeds intermediate_axis; allowed: a >= b >= c");
  in.density = body.quantity("density", dim::density, 1000.0, Range::positive());
  ConfigNode fragments = o.child("fragments");
  s.fragments = read_fragment_selection(fragments, FragmentSelection{false, 1e6});

  ConfigNode sub = o.child("sublimation");
  auto& p = in.sublimation;
  p.albedo = sub.quantity("albedo", dim::dimensionless, 0.0, Range::half_open(0.0, 1.0));
  p.emissivity = sub.quantity("emissivity", dim::dimensionless, 0.95, Range::closed(0.0, 1.0));
  p.sublimation_temperature =
      sub.quantity("sublimation_temperature", dim::temperature, 144.0, Range::positive());
  p.enthalpy = sub.quantity("enthalpy", dim::molar_energy, 54000.0, Range::positive());
  p.heat_capacity_ratio = sub.quantity("heat_capacity_ratio", dim::dimensionless, 1.33, Range::positive());
  p.molar_mass = sub.quantity("molar_mass", dim::mass / Dimension(0, 0, 0, 0, 0, 1), 18.01528e-3,
                              Range::positive());
  p.flux_1AU = sub.quantity("flux_1AU", dim::flux, c::solar_constant_1AU, Range::positive());

  ConfigNode thr = o.child("thrust");
  in.thrust.acceleration_1AU =
      thr.quantity("acceleration_1AU", dim::acceleration, 5e-6, Range::positive());
  in.thrust.thermal_speed = thr.quantity("thermal_speed", dim::velocity, 300.0, Range::positive());
  in.thrust.efficiency = thr.quantity("efficiency", dim::dimensionless, 1.0, Range::positive());
  in.rate_area = thr.choice<AreaChoice>("area", AreaChoice::projected);
  if (in.rate_area == AreaChoice::matched)
    thr.fail("area", "'matched' applies to the inventory only; allowed here: projected, orientation_averaged, surface");

  ConfigNode pas = o.child("passage");
  auto& sp = in.span;
  sp.gravitational_parameter =
      c::G * pas.quantity("star_mass", dim::mass, c::M_sun, Range::positive());
  sp.perihelion_distance =
      pas.quantity("perihelion_distance", dim::length, 0.2559116 * c::AU, Range::positive());
  sp.eccentricity = pas.quantity("eccentricity", dim::dimensionless, 1.201134, Range::nonnegative());
  s.span_given = pas.has("observation_start") || pas.has("observation_end");
  sp.start = pas.quantity("observation_start", dim::time, 39.5 * c::day, Range::any());
  sp.end = pas.quantity("observation_end", dim::time, 114.5 * c::day, Range::any());
  if (sp.end <= sp.start) pas.fail("observation_end", "must be after observation_start");
  sp.samples = static_cast<int>(pas.integer("samples", 151, 2, 1000000));

  ConfigNode inv = o.child("inventory");
  s.species = inv.string("species", "H2O");
  in.ice_mass_fraction =
      inv.quantity("ice_mass_fraction", dim::dimensionless, 0.5, Range::closed(0.0, 1.0));
  in.inventory_area = inv.choice<AreaChoice>("area", AreaChoice::matched);
  in.inventory_layer = inv.choice<InventoryLayer>("layer", InventoryLayer::since_formation);
  if (inv.has("span_start_depth"))
    s.span_start_depth = inv.quantity("span_start_depth", dim::length, std::nullopt, Range::nonnegative());
  if (inv.has("mean_illumination"))
    s.mean_illumination =
        inv.quantity("mean_illumination", dim::dimensionless, std::nullopt, Range::closed(0.0, 1.0));
  if (inv.has("dry_depth"))
    s.dry_depth = inv.quantity("dry_depth", dim::length, std::nullopt, Range::nonnegative());
  if (inv.has("reached_depth"))
    s.reached_depth = inv.quantity("reached_depth", dim::length, std::nullopt, Range::nonnegative());
  s.observed_mass_loss =
      inv.quantity("observed_mass_loss", dim::mass, 1.2e6, Range::positive());
  return s;
}

// The stage in one constant (core/stage.hpp): what the pipeline plans, caches, verifies
// and summarises it by.
const StageDescriptor& outgassing_descriptor() {
  static const StageDescriptor descriptor = [] {
    StageDescriptor s;
    s.name = "outgassing";
    s.description = "H2O outgassing check: required vs sublimation-limited Q, ice inventory verdict";
    s.artifact = "outgassing";
    s.optional_inputs = {"thermal", "dem"};
    s.sections = {"outgassing"};
    s.output = {&outgassing_artifact::schema(), &outgassing_summary, &outgassing_headlines};
    s.plot = {"plot_dynamics.py"};  // scripts/plot_dynamics.py ARTIFACT PLOTS_DIR
    return s;
  }();
  return descriptor;
}

class OutgassingStage final : public Stage {
 public:
  const StageDescriptor& descriptor() const override { return outgassing_descriptor(); }

  void configure(ConfigNode& root, const SceneHeader&) override {
    settings_ = read_outgassing_settings(root.child("outgassing"));
  }
  void run(const StageContext& context, ArtifactWriter& out) override;

 private:
  OutgassingSettings settings_;
};

// One body's row of outgassing.h5: the isotherm estimate and, with thermal effect
// ice_retreat, the thermal model's own production.
struct BodyVerdict {
  FragmentRow body;
  double dry_depth = 0.0;             // m, the depth left dry at formation it was checked with
  OutgassingResult result;            // the isotherm estimate (check_outgassing)
  std::optional<ModelVerdict> model;  // the thermal model's production, when thermal.h5 has it
  std::string verdict;                // the model's summary first, when there is one
};

// Where the depths and the illumination of the check come from: "scene", "thermal",
// "default" or "none" (outgassing.h5's *_source root attributes).
struct DepthSources {
  std::string dry = "scene";
  std::string reached = "scene";
  std::string span_start = "none";
  std::string illumination = "default";  // the paper's permanently sub-solar column
};

// bodies/, one row per body (write_body_columns writes fragment_index, a, b, c, density).
const std::vector<Column<BodyVerdict>>& body_verdict_columns() {
  namespace o = outgassing_artifact;
  using B = BodyVerdict;
  static const std::vector<Column<B>> columns = {
      {o::span_required_rate, [](const B& b) { return b.result.required_rate; }},
      {o::span_maximum_rate, [](const B& b) { return b.result.maximum_rate; }},
      {o::mass, [](const B& b) { return b.result.mass; }},
      {o::projected_area, [](const B& b) { return b.result.projected_area; }},
      {o::orientation_averaged_area, [](const B& b) { return b.result.averaged_area; }},
      {o::surface_area, [](const B& b) { return b.result.surface_area; }},
      {o::required_rate_1AU, [](const B& b) { return b.result.required_rate_1AU; }},
      {o::maximum_rate_1AU_projected, [](const B& b) { return b.result.maximum_rate_1AU_projected; }},
      {o::maximum_rate_1AU_averaged, [](const B& b) { return b.result.maximum_rate_1AU_averaged; }},
      {o::rate_margin_1AU, [](const B& b) { return b.result.rate_margin_1AU; }},
      {o::minimum_rate_margin_span, [](const B& b) { return b.result.minimum_rate_margin_span; }},
      {o::required_mass_span, [](const B& b) { return b.result.required_mass_span; }},
      {o::required_mass_fraction, [](const B& b) { return b.result.required_mass_fraction; }},
      {o::dry_depth, [](const B& b) { return b.dry_depth; }},
      {o::inventory, [](const B& b) { return b.result.inventory; }},
      {o::inventory_margin, [](const B& b) { return b.result.inventory_margin; }},
      {o::inventory_layer_top, [](const B& b) { return b.result.inventory_top; }},
      {o::inventory_layer_bottom, [](const B& b) { return b.result.inventory_bottom; }},
      {o::inventory_area, [](const B& b) { return b.result.inventory_area_m2; }},
      {o::matched_area, [](const B& b) { return b.result.matched_area; }},
      {o::inventory_since_formation_surface, [](const B& b) { return b.result.since_formation_surface.mass; }},
      {o::inventory_margin_since_formation_surface,
       [](const B& b) { return b.result.since_formation_surface.margin; }},
      {o::inventory_deciding_choice, [](const B& b) { return b.result.deciding_choice; }},
      {o::break_even_ice_fraction, [](const B& b) { return b.result.break_even_ice_fraction; }},
      {o::rate_sufficient, [](const B& b) { return b.result.rate_sufficient; }},
      {o::inventory_sufficient, [](const B& b) { return b.result.inventory_sufficient; }},
      {o::verdict, [](const B& b) { return b.verdict; }},
  };
  return columns;
}

// The thermal model's production (thermal effect ice_retreat): rows that have a model.
const std::vector<Column<BodyVerdict>>& model_columns() {
  namespace o = outgassing_artifact;
  using B = BodyVerdict;
  static const std::vector<Column<B>> columns = {
      {o::span_model_rate, [](const B& b) { return b.model->rate; }},
      {o::model_minimum_rate_margin, [](const B& b) { return b.model->minimum_rate_margin; }},
      {o::model_mass_span, [](const B& b) { return b.model->mass_span; }},
      {o::model_mass_margin, [](const B& b) { return b.model->mass_margin; }},
      {o::model_ice_left, [](const B& b) { return b.model->ice_left; }},
      {o::model_sufficient, [](const B& b) { return b.model->sufficient; }},
  };
  return columns;
}

// thermal.h5's depths of `species`, when the scene's run has a thermal artifact.
std::optional<ThermalDepths> thermal_input(const StageContext& context, const std::string& species) {
  const auto it = context.inputs.find("thermal");
  if (it == context.inputs.end()) return std::nullopt;
  return read_thermal_depths(it->second, species);
}

// The scene's body, or the selected dem fragments (outgassing.body.source).
std::vector<FragmentRow> bodies_to_check(const OutgassingSettings& s, const StageContext& context) {
  if (s.body_source == BodySource::dem) {
    const auto it = context.inputs.find("dem");
    if (it == context.inputs.end())
      context.scene_error("outgassing.body.source",
                          "is 'dem' but no dem artifact is available; run the flyby stage first, give "
                          "inputs.dem, or set outgassing.body.source: scene");
    return read_fragments(it->second, s.fragments);
  }
  FragmentRow r;
  r.a = s.nominal.a;
  r.b = s.nominal.b;
  r.c = s.nominal.c;
  r.density = s.nominal.density;
  return {r};
}

// The inputs every body shares: the scene's, with the span, the depths reached and the
// column's illumination taken from thermal.h5 where the scene does not give them.
OutgassingInputs shared_inputs(const OutgassingSettings& s, const std::optional<ThermalDepths>& thermal,
                               const StageContext& context, DepthSources& sources) {
  OutgassingInputs base = s.nominal;
  if (thermal && thermal->observation_span && !s.span_given) {
    base.span.start = thermal->observation_span->first;
    base.span.end = thermal->observation_span->second;
  }
  if (s.reached_depth) {
    base.reached_depth = *s.reached_depth;
  } else if (thermal && thermal->observation_depth) {
    base.reached_depth = *thermal->observation_depth;
    sources.reached = "thermal";
  } else {
    context.scene_error("outgassing.inventory",
                        "no depth reached during the observation span; give "
                        "outgassing.inventory.reached_depth or run the thermal stage with a passage run "
                        "(thermal.h5 passage/run_000/observation_front_depth)");
  }
  if (s.span_start_depth) {
    base.span_start_depth = *s.span_start_depth;
    sources.span_start = "scene";
  } else if (thermal && thermal->observation_start_depth) {
    base.span_start_depth = *thermal->observation_start_depth;
    sources.span_start = "thermal";
  } else if (base.inventory_layer == InventoryLayer::in_span) {
    context.scene_error("outgassing.inventory.layer",
                        "'in_span' needs the front depth at the start of the observation span; give "
                        "outgassing.inventory.span_start_depth, rerun the thermal stage "
                        "(thermal.h5 passage/run_000/observation_start_front_depth), or set "
                        "outgassing.inventory.layer: since_formation");
  }
  if (s.mean_illumination) {
    base.mean_illumination = *s.mean_illumination;
    sources.illumination = "scene";
  } else if (thermal && thermal->mean_illumination) {
    base.mean_illumination = *thermal->mean_illumination;
    sources.illumination = "thermal";
  }
  return base;
}

// The depth left dry at formation for `body`: the scene's, else its thermal.h5 run's.
double dry_depth_of(const FragmentRow& body, const OutgassingSettings& s, const std::optional<ThermalDepths>& thermal,
                    const StageContext& context, DepthSources& sources) {
  if (s.dry_depth) return *s.dry_depth;
  if (thermal && thermal->dry_depth_for(body.index)) {
    sources.dry = "thermal";
    return *thermal->dry_depth_for(body.index);
  }
  context.scene_error("outgassing.inventory",
                      "no depth left dry at formation; give outgassing.inventory.dry_depth or run the "
                      "thermal stage (thermal.h5 formation/run_*/deepest_front_depth)");
}

// One body checked: the isotherm estimate, then the model's production when there is one.
BodyVerdict check_body(const FragmentRow& body, double dry_depth, OutgassingInputs in,
                       const ModelProduction* production) {
  in.a = body.a;
  in.b = body.b;
  in.c = body.c;
  in.density = body.density;
  in.dry_depth = dry_depth;
  BodyVerdict v{body, dry_depth, {}, std::nullopt, ""};
  try {
    v.result = check_outgassing(in);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string(body.index < 0 ? "outgassing.body" :
                             "dem fragment " + std::to_string(body.index)) + ": " + e.what());
  }
  const OutgassingResult& r = v.result;
  v.verdict = r.verdict;
  if (production) {
    v.model = compare_model_production(*production, r.matched_area, r.time, r.required_rate, r.required_mass_span);
    v.verdict = v.model->summary + "; isotherm estimate: " + r.verdict;
  }
  return v;
}

// The root attributes and scalars: the choices, where each depth came from, and the values used.
void write_check_settings(ArtifactWriter& out, const OutgassingSettings& s, const OutgassingInputs& base,
                          const DepthSources& sources, bool model_decides) {
  namespace o = outgassing_artifact;
  write_attribute(out, o::attr::species, s.species);
  write_attribute(out, o::attr::body_source, choice_name(s.body_source));
  write_attribute(out, o::attr::dry_depth_source, sources.dry);
  write_attribute(out, o::attr::reached_depth_source, sources.reached);
  write_attribute(out, o::attr::rate_area, choice_name(base.rate_area));
  write_attribute(out, o::attr::inventory_area, choice_name(base.inventory_area));
  write_attribute(out, o::attr::inventory_layer, choice_name(base.inventory_layer));
  write_attribute(out, o::attr::span_start_depth_source, sources.span_start);
  write_attribute(out, o::attr::mean_illumination_source, sources.illumination);
  write_attribute(out, o::attr::verdict_source, std::string(model_decides ? "ice_retreat" : "isotherm"));
  write_scalar(out, o::span_start_depth, base.span_start_depth);
  write_scalar(out, o::mean_illumination, base.mean_illumination);
  write_scalar(out, o::ice_mass_fraction, base.ice_mass_fraction);
  write_scalar(out, o::reached_depth, base.reached_depth);
  write_scalar(out, o::observed_mass_loss, s.observed_mass_loss);
}

void OutgassingStage::run(const StageContext& context, ArtifactWriter& out) {
  const auto& s = settings_;
  GslErrorsAsStatus gsl_guard;
  const std::optional<ThermalDepths> thermal = thermal_input(context, s.species);
  const std::vector<FragmentRow> bodies = bodies_to_check(s, context);
  DepthSources sources;
  const OutgassingInputs base = shared_inputs(s, thermal, context, sources);
  // The thermal model's own production (thermal effect ice_retreat), when thermal.h5 has it.
  const ModelProduction* production = thermal && thermal->production ? &*thermal->production : nullptr;

  std::vector<BodyVerdict> rows;
  for (const FragmentRow& body : bodies) {
    rows.push_back(check_body(body, dry_depth_of(body, s, thermal, context, sources), base, production));
    if (rows.size() == 1) log::info("outgassing: " + rows.front().verdict);
  }

  write_check_settings(out, s, base, sources, production != nullptr);
  write(out, outgassing_artifact::span_time, rows.front().result.time);
  write(out, outgassing_artifact::span_distance, rows.front().result.distance);
  write_body_columns(out, bodies);
  write_rows(out, rows, body_verdict_columns());
  if (production) write_rows(out, rows, model_columns());
}

}  // namespace

std::unique_ptr<Stage> make_outgassing_stage() { return std::make_unique<OutgassingStage>(); }

}  // namespace tidalfrag::dynamics
