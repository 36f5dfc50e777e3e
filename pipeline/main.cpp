// tidalfrag: run scenes, validate them, inspect artifacts, report, sweep.
// Exit codes: 0 ok, 2 bad input (scene, units, missing/stale artifact, usage), 1 failure.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/interrupt.hpp"
#include "core/json.hpp"
#include "core/log.hpp"
#include "core/safe_file.hpp"
#include "core/units.hpp"
#include "core/version.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/registry.hpp"
#include "pipeline/report.hpp"
#include "pipeline/runner.hpp"
#include "pipeline/summary.hpp"
#include "pipeline/sweep.hpp"
#include "pipeline/thread_policy.hpp"

#if TIDALFRAG_WITH_MPI
#include <mpi.h>
#endif

using namespace tidalfrag;
using namespace tidalfrag::pipeline;
namespace fs = std::filesystem;

namespace {

int rank = 0, world = 1;

#if TIDALFRAG_WITH_MPI
// MPI starts only under a launcher (mpirun/mpiexec, or srun with PMI): a plain
// `tidalfrag run` on a workstation never pays for, or depends on, an MPI singleton.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}
#endif

// "--part K/N" of a sweep (a job-array task): K in [0, N).
std::pair<std::size_t, std::size_t> parse_part(const std::string& text) {
  const auto slash = text.find('/');
  std::size_t k = 0, n = 0, used_k = 0, used_n = 0;
  bool ok = slash != std::string::npos;
  if (ok) {
    try {
      k = std::stoul(text.substr(0, slash), &used_k);
      n = std::stoul(text.substr(slash + 1), &used_n);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  ok = ok && used_k == slash && used_n == text.size() - slash - 1 && n > 0 && k < n &&
       text[0] != '-' && text[slash + 1] != '-';
  if (!ok) throw UsageError("--part must be K/N with 0 <= K < N (e.g. --part 3/16 for array task 3 of 16), got '" + text + "'");
  return {k, n};
}

void print_outcomes(const Plan& plan, const std::vector<StageOutcome>& outcomes) {
  std::cout << "\n== " << plan.header.name << " (" << plan.scene_file << ") ==\n";
  for (const auto& o : outcomes) {
    std::cout << "  " << o.stage << ": " << o.status;
    if (o.status == "ran") std::cout << " in " << format_duration(o.seconds);
    std::cout << "  -> " << o.artifact_path << "\n";
  }
  for (const auto& o : outcomes) {
    if (o.status == "skipped" || o.status == "would run" || !fs::exists(o.artifact_path)) continue;
    std::string s = physics_summary(o.artifact_path);
    if (s.empty()) continue;
    std::cout << "\n  [" << o.stage << "]\n";
    std::istringstream lines(s);
    for (std::string line; std::getline(lines, line);) std::cout << "    " << line << "\n";
  }
}

// `run --json FILE`: what ran, for programs (python/tidalfrag/runner.py): the output
// folder and each stage's status and artifact path, JSON-escaped, so no folder name can
// pass for a line of the run's text.
Json run_record(const Plan& plan, const std::vector<StageOutcome>& outcomes, const std::string& report) {
  Json record = Json::object();
  record["scene"] = plan.scene_file;
  record["name"] = plan.header.name;
  record["output_dir"] = plan.output_dir.string();
  Json stages = Json::array();
  for (const auto& o : outcomes) {
    Json entry = Json::object();
    entry["stage"] = o.stage;
    entry["status"] = o.status;
    entry["artifact"] = fs::path(o.artifact_path).stem().string();
    entry["path"] = o.artifact_path;
    entry["seconds"] = o.seconds;
    stages.push_back(entry);
  }
  record["stages"] = stages;
  record["report"] = report.empty() ? Json() : Json(report);
  return record;
}

int run_scene(const std::string& scene, const std::string& out, const std::vector<std::string>& overrides,
              const std::vector<std::string>& removals, const RunOptions& options, bool report,
              const std::string& json_record = "") {
  Plan plan = load_plan(scene, out, overrides, removals);
  if (plan.settings_folder)
    log::info("--set/--unset: these settings' results go to a folder of their own, " + plan.output_dir.string() +
              " (listed in its overrides.txt; --out DIR writes elsewhere)");
  auto outcomes = run_plan(plan, options);
  print_outcomes(plan, outcomes);
  std::string report_path;
  if (report && !options.dry_run) {
    auto result = write_report(plan.output_dir);
    report_path = result.markdown.string();
    std::cout << "\n  report: " << result.markdown.string() << " (" << result.plots.size() << " plots"
              << (result.plots_reused ? ", " + std::to_string(result.plots_reused) + " of them unchanged" : "") << " in "
              << (plan.output_dir / "plots").string() << ")\n";
    for (const auto& w : result.warnings) std::cout << "  warning: " << w << "\n";
  }
  if (!json_record.empty()) replace_file_atomically(json_record, run_record(plan, outcomes, report_path).dump() + "\n");
  return 0;
}

// The top-level help's list of stages, from the registry: every stage this build has.
std::string stages_help() {
  std::string text = "Stages, in the order they run (a scene names those it needs; `tidalfrag stages` has more):";
  for (const auto& s : make_available_stages())
    text += "\n  " + s->name() + " (" + s->artifact() + ".h5): " + s->description();
  return text;
}

// `tidalfrag stages --json`: what `tidalfrag stages` prints, as a list of objects.
Json stages_json() {
  Json list = Json::array();
  for (const auto& s : make_available_stages()) {
    Json entry = Json::object();
    entry["name"] = s->name();
    entry["artifact"] = s->artifact() + ".h5";
    entry["description"] = s->description();
    entry["reads"] = s->inputs();
    entry["reads_if_present"] = s->optional_inputs();
    entry["sections"] = s->sections();
    entry["effects"] = s->effects();
    list.push_back(entry);
  }
  return list;
}

// Where `tidalfrag fragments` writes without --out: <state name>_fragments.h5 beside
// the state, or beside the output folder's artifacts for a checkpoint (its folder is
// the flyby's own, removed when the run ends).
fs::path default_fragments_file(const fs::path& state) {
  fs::path dir = state.parent_path();
  if (dir.filename() == "flyby_checkpoint") dir = dir.parent_path();
  return dir / (state.stem().string() + "_fragments.h5");
}

// `validate`: the inputs: files that do not exist yet, and what writes them.
void report_missing_inputs(const Plan& plan) {
  for (const auto& [artifact, path] : plan.external_inputs)
    if (!fs::exists(path))
      log::warn(plan.scene_file + ": inputs." + artifact + " = " + path.string() + " does not exist yet; build it " +
                "with a scene that runs stage '" + producer_of(artifact) + "' into " +
                path.parent_path().string() + (artifact == "aggregate" ? " (e.g. configs/aggregate_paper.yaml)" : ""));
}

}  // namespace

int main(int argc, char** argv) {
  // Before anything starts a thread or MPI: may execute the program once more.
  apply_wait_policy(argv);
#if TIDALFRAG_WITH_MPI
  const bool mpi = launched_by_mpi();
  if (mpi) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world);
  }
#endif
  // A SIGINT/SIGTERM outside the flyby's checkpointing loop removes the temporaries
  // and says which stage it stopped (core/interrupt.hpp).
  install_interrupt_cleanup();
  CLI::App app{"tidalfrag: tidal fragmentation of rubble piles into 'Oumuamua-like interstellar objects.\n" +
               stages_help()};
  const std::string version_text = std::string(kSoftwareName) + " " + kSoftwareVersion + " (" + kGitCommit + ")";
  app.set_version_flag("--version", version_text);
  app.require_subcommand(1);
  app.fallthrough();  // -q and -v also after the subcommand (inherited by each)
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "Only warnings and errors");
  app.add_flag("-v,--verbose", verbose, "Debug output");

  std::string scene, out, only, from, artifact, sweep_file, report_dir;
  bool force = false, dry_run = false, no_report = false, no_plots = false, resume_across_builds = false;
  std::vector<std::string> overrides, removals;
  const std::string unset_help =
      "Remove a scene key or section before the --set values apply, e.g. --unset flyby.convergence "
      "with --set \"flyby.end_time=12 h\" (repeatable)";

  auto* run = app.add_subcommand("run", "Run the stages a scene names (reusing up-to-date artifacts)");
  run->add_option("scene", scene, "Scene file (YAML)")->required()->check(CLI::ExistingFile);
  run->add_option("--out", out, "Output directory (default: the scene's output_dir)");
  run->add_option("--only", only, "Rerun just this stage from the artifacts on disk");
  run->add_option("--from", from, "Rerun this stage and every stage after it");
  run->add_flag("--force", force, "Ignore the cache and recompute every stage in scope");
  run->add_flag("--dry-run", dry_run, "Say what would run, run nothing");
  run->add_flag("--no-report", no_report, "Skip the Markdown report and plots at the end");
  run->add_flag("--resume-across-builds", resume_across_builds,
                "Let an interrupted flyby continue from a checkpoint that another build of tidalfrag wrote "
                "(same scene; the result is then not bit for bit either build's, and dem.h5 lists both builds)");
  run->add_option("--set", overrides, "Override a scene value, e.g. --set aggregate.count=2000 (repeatable)");
  run->add_option("--unset", removals, unset_help);
  std::string json_record;
  run->add_option("--json", json_record,
                  "Also write what ran to this file as JSON: output_dir and each stage's status and artifact path");

  auto* validate = app.add_subcommand("validate", "Load and check a scene; compute nothing");
  validate->add_option("scene", scene, "Scene file (YAML)")->required()->check(CLI::ExistingFile);
  bool print_resolved = false;
  validate->add_flag("--resolved", print_resolved, "Print the resolved scene (SI, defaults filled in)");
  validate->add_option("--set", overrides, "Override a scene value (repeatable)");
  validate->add_option("--unset", removals, unset_help);

  auto* info = app.add_subcommand("info", "Summarise an artifact (.h5)");
  info->add_option("artifact", artifact, "Artifact file")->required()->check(CLI::ExistingFile);
  bool info_json = false;
  info->add_flag("--json", info_json,
                 "Print JSON: attributes (numbers with their units), the summary lines and every dataset");

  auto* fragments = app.add_subcommand(
      "fragments", "The fragment table of a flyby snapshot, checkpoint or dem.h5, under a scene's flyby settings");
  std::string state_file, fragments_out;
  fragments->add_option("scene", scene, "Scene file (YAML) whose flyby section the run used")
      ->required()
      ->check(CLI::ExistingFile);
  fragments->add_option("state", state_file,
                        "dem_snapshots/snapshot_NNNN.h5, flyby_checkpoint/simulation.h5 or dem.h5")
      ->required()
      ->check(CLI::ExistingFile);
  fragments->add_option("-o,--out", fragments_out,
                        "Output file (default: <state name>_fragments.h5 beside the state; for a checkpoint, in its "
                        "output folder)");
  bool print_table = false;
  fragments->add_flag("--print", print_table, "Print the fragment table, one row a fragment");
  fragments->add_option("--set", overrides, "Override a scene value (repeatable)");
  fragments->add_option("--unset", removals, unset_help);

  auto* stages = app.add_subcommand("stages", "List the stages, their artifacts and effects");
  bool stages_as_json = false;
  stages->add_flag("--json", stages_as_json, "Print JSON: a list of the stages (name, artifact, reads, effects, ...)");

  auto* version = app.add_subcommand("version", "Print the version, the commit it was built from and how threads wait");

  auto* report = app.add_subcommand("report", "Write OUTDIR/report.md and the plots of every stage that ran");
  report->add_option("outdir", report_dir, "A scene's output directory")->required()->check(CLI::ExistingDirectory);
  report->add_flag("--no-plots", no_plots, "Markdown only");
  bool redraw = false;
  report->add_flag("--force", redraw, "Redraw every plot, also those of unchanged artifacts");

  auto* sweep = app.add_subcommand("sweep", "Expand a parameter grid into scenes and run them (MPI: across ranks)");
  sweep->add_option("sweep", sweep_file, "Sweep file (YAML: base, output_dir, grid)")->required()->check(CLI::ExistingFile);
  sweep->add_flag("--force", force, "Ignore the cache");
  sweep->add_flag("--dry-run", dry_run, "Write the scenes and say what would run");
  std::string part;
  sweep->add_option("--part", part,
                    "Run only part K of N (scenes K, K+N, K+2N, ...; 0 <= K < N), e.g. a job-array task: "
                    "--part $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT");

  int code = 0;
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      code = app.exit(e);
      if (code != 0) code = 2;
      throw 0;
    }
    log::set_level(quiet ? log::Level::warn : verbose ? log::Level::debug : log::Level::info);
    RunOptions options;
    options.only = only;
    options.from = from;
    options.force = force;
    options.dry_run = dry_run;
    options.resume_across_builds = resume_across_builds;

    if (*run) {
      code = run_scene(scene, out, overrides, removals, options, !no_report, json_record);
    } else if (*validate && is_sweep_file(scene)) {
      // Every point of the grid, loaded and checked; the scenes go to a scratch folder
      // (validate writes nothing where a sweep run would).
      if (!overrides.empty() || !removals.empty())
        throw UsageError("--set and --unset apply to a scene, not to a sweep file");
      char scratch[] = "/tmp/tidalfrag_validate.XXXXXX";
      if (!::mkdtemp(scratch)) throw std::runtime_error("cannot create a scratch folder in /tmp");
      struct Remove {
        std::filesystem::path dir;
        ~Remove() {
          std::error_code ec;
          std::filesystem::remove_all(dir, ec);
        }
      } remove{scratch};
      const std::vector<SweepPoint> points = expand_sweep(scene, scratch);
      for (const auto& point : points) load_sweep_point(point);
      std::cout << scene << ": ok — sweep of " << points.size() << " scenes, each loads and validates\n";
    } else if (*validate) {
      Plan plan = load_plan(scene, "", overrides, removals);
      report_missing_inputs(plan);
      // Stages whose inputs already exist (inputs: {...}) are checked against them now.
      const int checked = check_stages_on_existing_inputs(plan);
      if (checked > 0) log::info(std::to_string(checked) + " stage(s) checked against their existing input artifacts");
      std::cout << scene << ": ok — scene '" << plan.header.name << "', stages:";
      for (const auto& s : plan.header.stages) std::cout << " " << s;
      std::cout << "; artifacts in " << plan.output_dir.string() << "\n";
      if (print_resolved) std::cout << plan.resolved_scene_yaml << "\n";
    } else if (*info) {
      verify_artifact(artifact);  // wrong schema or version: exit 2 with what was found
      if (info_json) std::cout << artifact_json(artifact, true).dump() << "\n";
      else std::cout << describe_artifact(artifact);
    } else if (*fragments) {
      const Plan plan = load_plan(scene, "", overrides, removals);
      const fs::path target = fragments_out.empty() ? default_fragments_file(state_file) : fs::path(fragments_out);
      const std::size_t rows = fragments_of_flyby_state(plan, state_file, target);
      std::cout << target.string() << ": " << rows << " rows\n" << physics_summary(target);
      if (print_table) std::cout << fragment_table_text(target);
    } else if (*version) {
      std::cout << version_text << "\nwaiting threads: " << wait_policy_description() << "\n";
    } else if (*stages && stages_as_json) {
      std::cout << stages_json().dump() << "\n";
    } else if (*stages) {
      for (const auto& s : make_available_stages()) {
        std::cout << s->name() << "  -> " << s->artifact() << ".h5\n    " << s->description() << "\n";
        auto ins = s->inputs();
        auto opt = s->optional_inputs();
        if (!ins.empty() || !opt.empty()) {
          std::cout << "    reads:";
          for (const auto& i : ins) std::cout << " " << i << ".h5";
          for (const auto& i : opt) std::cout << " [" << i << ".h5]";
          std::cout << "\n";
        }
        auto eff = s->effects();
        if (!eff.empty()) {
          std::cout << "    effects:";
          for (const auto& e : eff) std::cout << " " << e;
          std::cout << "\n";
        }
      }
    } else if (*report) {
      auto result = write_report(report_dir, !no_plots, redraw);
      std::cout << "wrote " << result.markdown.string() << " with " << result.plots.size() << " plots"
                << (result.plots_reused ? " (" + std::to_string(result.plots_reused) + " unchanged, not redrawn)" : "")
                << "\n";
      for (const auto& w : result.warnings) std::cout << "warning: " << w << "\n";
    } else if (*sweep) {
      const auto [part_index, part_count] = part.empty() ? std::pair<std::size_t, std::size_t>{0, 1} : parse_part(part);
      std::vector<SweepPoint> points = expand_sweep(sweep_file);
      check_sweep_points(points);
      // This part's scenes (K, K+N, ...), then spread round-robin over the MPI ranks.
      std::vector<std::size_t> mine;
      for (std::size_t i = part_index; i < points.size(); i += part_count) mine.push_back(i);
      if (rank == 0)
        std::cout << sweep_file << ": " << points.size() << " scenes"
                  << (part.empty() ? "" : ", part " + part + ": " + std::to_string(mine.size()) + " of them") << ", "
                  << world << " rank(s)\n";
      int failures = 0;
      for (std::size_t j = 0; j < mine.size(); ++j) {
        const std::size_t i = mine[j];
        if (static_cast<int>(j % static_cast<std::size_t>(world)) != rank) continue;
        try {
          Plan plan = load_sweep_point(points[i]);
          auto outcomes = run_plan(plan, options);
          print_outcomes(plan, outcomes);
        } catch (const std::exception& e) {
          std::cerr << "error: " << points[i].scene_file << ": " << e.what() << "\n";
          ++failures;
        }
      }
#if TIDALFRAG_WITH_MPI
      if (mpi) {
        int total = 0;
        MPI_Allreduce(&failures, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
        failures = total;
      }
#endif
      code = failures ? 1 : 0;
    }
  } catch (int) {
  } catch (const ConfigError& e) {
    // A scene error a stage found after loading carries only its key: find its line.
    std::cerr << "error: " << e.located().report() << "\n";
    code = 2;
  } catch (const InputError& e) {  // units, artifacts, the command line (core/input_error.hpp)
    std::cerr << "error: " << e.report() << "\n";
    code = 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    code = 1;
  }
#if TIDALFRAG_WITH_MPI
  if (mpi) MPI_Finalize();
#endif
  return code;
}
