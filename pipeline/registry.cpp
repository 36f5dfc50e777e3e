#include "pipeline/registry.hpp"

#if TIDALFRAG_HAVE_AGGREGATE
#include "dem/aggregate_stage.hpp"
#endif
#if TIDALFRAG_HAVE_FLYBY
#include "dem/flyby_stage.hpp"
#endif
#if TIDALFRAG_HAVE_THERMAL
#include "thermal/thermal_stage.hpp"
#endif
#if TIDALFRAG_HAVE_DRIFT
#include "dynamics/drift_stage.hpp"
#endif
#if TIDALFRAG_HAVE_OUTGASSING
#include "dynamics/outgassing_stage.hpp"
#endif
#if TIDALFRAG_HAVE_LIGHTCURVE
#include "lightcurve/lightcurve_stage.hpp"
#endif

#include "pipeline/runner.hpp"

namespace tidalfrag::pipeline {

const std::vector<std::string>& all_stage_names() {
  static const std::vector<std::string> names = {"aggregate", "flyby", "thermal", "drift", "outgassing", "lightcurve"};
  return names;
}

std::vector<std::unique_ptr<Stage>> make_available_stages() {
  std::vector<std::unique_ptr<Stage>> stages;
#if TIDALFRAG_HAVE_AGGREGATE
  stages.push_back(tidalfrag::dem::make_aggregate_stage());
#endif
#if TIDALFRAG_HAVE_FLYBY
  stages.push_back(tidalfrag::dem::make_flyby_stage());
#endif
#if TIDALFRAG_HAVE_THERMAL
  stages.push_back(tidalfrag::thermal::make_thermal_stage());
#endif
#if TIDALFRAG_HAVE_DRIFT
  stages.push_back(tidalfrag::dynamics::make_drift_stage());
#endif
#if TIDALFRAG_HAVE_OUTGASSING
  stages.push_back(tidalfrag::dynamics::make_outgassing_stage());
#endif
#if TIDALFRAG_HAVE_LIGHTCURVE
  stages.push_back(tidalfrag::lightcurve::make_lightcurve_stage());
#endif
  return stages;
}

std::string producer_of(const std::string& artifact) {
  if (artifact == "aggregate") return "aggregate";
  if (artifact == "dem") return "flyby";
  if (artifact == "thermal") return "thermal";
  if (artifact == "drift") return "drift";
  if (artifact == "outgassing") return "outgassing";
  if (artifact == "lightcurve") return "lightcurve";
  return "";
}

std::size_t fragments_of_flyby_state(const Plan& plan, const std::filesystem::path& state,
                                     const std::filesystem::path& out) {
#if TIDALFRAG_HAVE_FLYBY
  const PlannedStage* flyby = plan.find("flyby");
  if (!flyby || !flyby->stage)
    throw UsageError(plan.scene_file + " has no flyby section: the fragments of a flyby state are found under "
                     "the scene's flyby settings (orbit, star, flyby.fragments)");
  return tidalfrag::dem::write_fragments_of_state(*flyby->stage, state, out);
#else
  (void)plan, (void)state, (void)out;
  throw UsageError("this build has no flyby stage (-DTIDALFRAG_MODULES)");
#endif
}

}  // namespace tidalfrag::pipeline
