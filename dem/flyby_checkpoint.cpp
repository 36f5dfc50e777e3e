#include "dem/flyby_checkpoint.hpp"

#include <unistd.h>

#include "core/artifact.hpp"
#include "core/log.hpp"
#include "core/safe_file.hpp"
#include "dem/schema/dem_artifact.hpp"

namespace tidalfrag::dem {

namespace fs = std::filesystem;

CheckpointFiles checkpoint_files(const fs::path& output_dir) {
  return {output_dir / "flyby_checkpoint" / "simulation.h5",
          output_dir / "flyby_checkpoint" / "state.h5"};
}

void remove_checkpoint_files(const CheckpointFiles& files) {
  const fs::path dir = files.simulation.parent_path();
  std::error_code ec;
  if (fs::is_symlink(dir, ec) || !fs::is_directory(fs::symlink_status(dir, ec))) return;
  for (const auto& f : {files.simulation, files.state}) ::unlink(f.c_str());
  ::rmdir(dir.c_str());  // fails, harmlessly, when anything else is in it
}

void write_checkpoint(const Simulation& sim, const RunRecord& rec, const std::string& key,
                      const CheckpointFiles& files) {
  const fs::path dir = files.simulation.parent_path();
  create_directories_no_symlinks(dir.parent_path(), dir.filename());  // never into a linked folder
  sim.write_checkpoint(files.simulation);
  Provenance prov;
  prov.schema_name = dem_artifact::checkpoint_state_schema().name;
  ArtifactWriter w(files.state, prov);
  w.set_attribute("/", "run_key", key);
  w.set_attribute("/", "steps", static_cast<std::int64_t>(sim.step_count()), "1");
  w.set_attribute("/", "time", sim.time(), "s");
  w.set_attribute("/", "next_exposure", rec.next_exposure, "s");
  w.set_attribute("/", "next_diagnostic", rec.next_diagnostic, "s");
  w.write("exposure", rec.exposure, "s", "first time each particle was on a surface (NaN: not yet)");
  write_series(w, "series", rec.series);
  write_start_record(w, rec);
  write_convergence_state(w, rec);
  w.commit();
}

std::optional<RunRecord> read_checkpoint_state(const CheckpointFiles& files, const std::string& key,
                                               std::uint64_t* steps) {
  if (!fs::exists(files.simulation) || !fs::exists(files.state)) return std::nullopt;
  try {
    ArtifactReader r(files.state, dem_artifact::checkpoint_state_schema().name, dem_artifact::checkpoint_state_schema().version);
    if (r.attribute("/", "run_key") != key) {
      log::warn("flyby: ignoring checkpoint " + files.simulation.string() +
                ": it was written for a different scene or aggregate");
      return std::nullopt;
    }
    RunRecord rec;
    *steps = static_cast<std::uint64_t>(r.attribute_double("/", "steps"));
    rec.next_exposure = r.attribute_double("/", "next_exposure");
    rec.next_diagnostic = r.attribute_double("/", "next_diagnostic");
    rec.exposure = r.read_doubles("exposure");
    rec.series = read_series(r, "series");
    read_start_record(r, rec);
    if (r.has("convergence_state")) rec.convergence = r.read_doubles("convergence_state");
    return rec;
  } catch (const std::exception& e) {
    log::warn("flyby: ignoring unreadable checkpoint state " + files.state.string() + ": " + e.what());
    return std::nullopt;
  }
}

}  // namespace tidalfrag::dem
