// tidalfrag: run scenes, validate them, inspect artifacts, report, sweep.
// Exit codes: 0 ok, 2 bad input (scene, units, missing/stale artifact, usage), 1 failure.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>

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
#include "pipeline/sweep_table.hpp"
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

// What a run did, a line a stage, then each artifact's summary.
void write_outcomes(std::ostream& out, const Plan& plan, const std::vector<StageOutcome>& outcomes);

void print_outcomes(const Plan& plan, const std::vector<StageOutcome>& outcomes) {
  std::ostringstream text;
  write_outcomes(text, plan, outcomes);
  // One write, every line with the prefix (under mpirun: the rank), so ranks do not interleave.
  std::istringstream lines(text.str());
  std::string block;
  for (std::string line; std::getline(lines, line);) block += (line.empty() ? "" : log::line_prefix()) + line + "\n";
  std::cout << block << std::flush;
}

void write_outcomes(std::ostream& out, const Plan& plan, const std::vector<StageOutcome>& outcomes) {
  out << "\n== " << plan.header.name << " (" << plan.scene_file << ") ==\n";
  for (const auto& o : outcomes) {
    out << "  " << o.stage << ": " << o.status;
    if (o.status == "ran") out << " in " << format_duration(o.seconds);
    out << "  -> " << o.artifact_path << "\n";
  }
  for (const auto& o : outcomes) {
    if (o.status == "skipped" || o.status == "would run" || !fs::exists(o.artifact_path)) continue;
    std::string s = physics_summary(o.artifact_path);
    if (s.empty()) continue;
    out << "\n  [" << o.stage << "]\n";
    std::istringstream lines(s);
    for (std::string line; std::getline(lines, line);) out << "    " << line << "\n";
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

// `validate`: the inputs: files that do not exist yet, and what writes them.
void report_missing_inputs(const Plan& plan) {
  for (const auto& [artifact, path] : plan.external_inputs)
    if (!fs::exists(path))
      log::warn(plan.scene_file + ": inputs." + artifact + " = " + path.string() + " does not exist yet; build it " +
                "with a scene that runs stage '" + producer_of(artifact) + "' into " +
                path.parent_path().string() + example_run_hint(artifact));
}

// Everything the command line sets, for every subcommand.
struct CommandLine {
  bool quiet = false, verbose = false;
  std::string scene, out, only, from, artifact, sweep_file, report_dir, part;
  bool force = false, dry_run = false, no_report = false, no_plots = false, resume_across_builds = false;
  std::vector<std::string> overrides, removals;
  bool print_resolved = false, info_json = false, command_print = false, stages_as_json = false, redraw = false;
  std::string command_input, command_output;  // a stage's command (StageDescriptor::commands)
  std::string json_record;  // run --json FILE
};

// The subcommands, to tell which one was given.
struct Subcommands {
  CLI::App *run = nullptr, *validate = nullptr, *info = nullptr, *stages = nullptr, *version = nullptr,
           *report = nullptr, *sweep = nullptr;
  std::vector<std::pair<std::string, CLI::App*>> stage_commands;  // name -> its subcommand
};

const char* const kUnsetHelp =
    "Remove a scene key or section before the --set values apply, e.g. --unset flyby.convergence "
    "with --set \"flyby.end_time=12 h\" (repeatable)";

CLI::App* add_run(CLI::App& app, CommandLine& c) {
  auto* run = app.add_subcommand("run", "Run the stages a scene names (reusing up-to-date artifacts)");
  run->add_option("scene", c.scene, "Scene file (YAML)")->required()->check(CLI::ExistingFile);
  run->add_option("--out", c.out, "Output directory (default: the scene's output_dir)");
  run->add_option("--only", c.only, "Rerun just this stage from the artifacts on disk");
  run->add_option("--from", c.from, "Rerun this stage and every stage after it");
  run->add_flag("--force", c.force, "Ignore the cache and recompute every stage in scope");
  run->add_flag("--dry-run", c.dry_run, "Say what would run, run nothing");
  run->add_flag("--no-report", c.no_report, "Skip the Markdown report and plots at the end");
  run->add_flag("--resume-across-builds", c.resume_across_builds,
                "Let an interrupted flyby continue from a checkpoint that another build of tidalfrag wrote "
                "(same scene; the result is then not bit for bit either build's, and dem.h5 lists both builds)");
  run->add_option("--set", c.overrides, "Override a scene value, e.g. --set aggregate.count=2000 (repeatable)");
  run->add_option("--unset", c.removals, kUnsetHelp);
  run->add_option("--json", c.json_record,
                  "Also write what ran to this file as JSON: output_dir and each stage's status and artifact path");
  return run;
}

CLI::App* add_validate(CLI::App& app, CommandLine& c) {
  auto* validate = app.add_subcommand("validate", "Load and check a scene; compute nothing");
  validate->add_option("scene", c.scene, "Scene file (YAML)")->required()->check(CLI::ExistingFile);
  validate->add_flag("--resolved", c.print_resolved, "Print the resolved scene (SI, defaults filled in)");
  validate->add_option("--set", c.overrides, "Override a scene value (repeatable)");
  validate->add_option("--unset", c.removals, kUnsetHelp);
  return validate;
}

CLI::App* add_info(CLI::App& app, CommandLine& c) {
  auto* info = app.add_subcommand("info", "Summarise an artifact (.h5)");
  info->add_option("artifact", c.artifact, "Artifact file")->required()->check(CLI::ExistingFile);
  info->add_flag("--json", c.info_json,
                 "Print JSON: attributes (numbers with their units), the summary lines and every dataset");
  return info;
}

// A stage's own command (StageDescriptor::commands, e.g. the flyby's `fragments`):
// SCENE INPUT [-o FILE] [--print] [--set ...] [--unset ...].
CLI::App* add_stage_command(CLI::App& app, CommandLine& c, const StageCommand& command, const std::string& stage) {
  auto* sub = app.add_subcommand(command.name, command.description + " (stage " + stage + ")");
  sub->add_option("scene", c.scene, "Scene file (YAML) whose " + stage + " section applies")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("input", c.command_input, command.input_help)->required()->check(CLI::ExistingFile);
  sub->add_option("-o,--out", c.command_output, command.output_help);
  if (!command.print_help.empty()) sub->add_flag("--print", c.command_print, command.print_help);
  sub->add_option("--set", c.overrides, "Override a scene value (repeatable)");
  sub->add_option("--unset", c.removals, kUnsetHelp);
  return sub;
}

CLI::App* add_stages(CLI::App& app, CommandLine& c) {
  auto* stages = app.add_subcommand("stages", "List the stages, their artifacts and effects");
  stages->add_flag("--json", c.stages_as_json, "Print JSON: a list of the stages (name, artifact, reads, effects, ...)");
  return stages;
}

CLI::App* add_report(CLI::App& app, CommandLine& c) {
  auto* report = app.add_subcommand("report", "Write OUTDIR/report.md and the plots of every stage that ran");
  report->add_option("outdir", c.report_dir, "A scene's output directory")->required()->check(CLI::ExistingDirectory);
  report->add_flag("--no-plots", c.no_plots, "Markdown only");
  report->add_flag("--force", c.redraw, "Redraw every plot, also those of unchanged artifacts");
  return report;
}

CLI::App* add_sweep(CLI::App& app, CommandLine& c) {
  auto* sweep = app.add_subcommand("sweep", "Expand a parameter grid into scenes and run them (MPI: across ranks)");
  sweep->add_option("sweep", c.sweep_file, "Sweep file (YAML: base, output_dir, grid)")->required()->check(CLI::ExistingFile);
  sweep->add_flag("--force", c.force, "Ignore the cache");
  sweep->add_flag("--dry-run", c.dry_run, "Write the scenes and say what would run");
  sweep->add_option("--part", c.part,
                    "Run only part K of N (scenes K, K+N, K+2N, ...; 0 <= K < N), e.g. a job-array task: "
                    "--part $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT");
  return sweep;
}

RunOptions run_options(const CommandLine& c) {
  RunOptions options;
  options.only = c.only;
  options.from = c.from;
  options.force = c.force;
  options.dry_run = c.dry_run;
  options.resume_across_builds = c.resume_across_builds;
  return options;
}

// `validate SWEEP`: every point of the grid, loaded and checked; the scenes go to a
// scratch folder (validate writes nothing where a sweep run would).
int validate_sweep(const CommandLine& c) {
  if (!c.overrides.empty() || !c.removals.empty())
    throw UsageError("--set and --unset apply to a scene, not to a sweep file");
  // The points' scenes go to a scratch folder in $TMPDIR (or /tmp), removed on return
  // and, by the interrupt handler, on SIGINT or SIGTERM (core/interrupt.hpp).
  std::error_code ec;
  fs::path tmp = fs::temp_directory_path(ec);
  if (ec) tmp = "/tmp";
  std::string scratch = (tmp / "tidalfrag_validate.XXXXXX").string();
  if (!::mkdtemp(scratch.data()))
    throw std::runtime_error("cannot create a scratch folder in " + tmp.string() + ": " + std::strerror(errno));
  ScratchFolderGuard guard(scratch);
  struct Remove {
    std::filesystem::path dir;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } remove{scratch};
  const std::vector<SweepPoint> points = expand_sweep(c.scene, scratch);
  for (const auto& point : points) load_sweep_point(point);
  std::cout << c.scene << ": ok — sweep of " << points.size() << " scenes, each loads and validates\n";
  return 0;
}

int validate_scene(const CommandLine& c) {
  Plan plan = load_plan(c.scene, "", c.overrides, c.removals);
  report_missing_inputs(plan);
  // Stages whose inputs already exist (inputs: {...}) are checked against them now.
  const int checked = check_stages_on_existing_inputs(plan);
  if (checked > 0) log::info(std::to_string(checked) + " stage(s) checked against their existing input artifacts");
  std::cout << c.scene << ": ok — scene '" << plan.header.name << "', stages:";
  for (const auto& s : plan.header.stages) std::cout << " " << s;
  std::cout << "; artifacts in " << plan.output_dir.string() << "\n";
  if (c.print_resolved) std::cout << plan.resolved_scene_yaml << "\n";
  return 0;
}

int info(const CommandLine& c) {
  verify_artifact(c.artifact);  // wrong schema or version: exit 2 with what was found
  if (c.info_json) std::cout << artifact_json(c.artifact, true).dump() << "\n";
  else std::cout << describe_artifact(c.artifact);
  return 0;
}

int stage_command(const std::string& name, const CommandLine& c) {
  const Plan plan = load_plan(c.scene, "", c.overrides, c.removals);
  std::cout << run_stage_command(plan, name, {c.command_input, c.command_output, c.command_print});
  return 0;
}

int list_stages(const CommandLine& c) {
  if (c.stages_as_json) {
    std::cout << stages_json().dump() << "\n";
    return 0;
  }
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
  return 0;
}

int report(const CommandLine& c) {
  auto result = write_report(c.report_dir, !c.no_plots, c.redraw);
  std::cout << "wrote " << result.markdown.string() << " with " << result.plots.size() << " plots"
            << (result.plots_reused ? " (" + std::to_string(result.plots_reused) + " unchanged, not redrawn)" : "")
            << "\n";
  for (const auto& w : result.warnings) std::cout << "warning: " << w << "\n";
  return 0;
}

// This part's scenes (K, K+N, ...), spread round-robin over the MPI ranks; exit 1 if any failed.
int sweep(const CommandLine& c, bool mpi) {
  const auto [part_index, part_count] =
      c.part.empty() ? std::pair<std::size_t, std::size_t>{0, 1} : parse_part(c.part);
  std::vector<SweepPoint> points = expand_sweep(c.sweep_file);
  check_sweep_points(points);
  std::vector<std::size_t> mine;
  for (std::size_t i = part_index; i < points.size(); i += part_count) mine.push_back(i);
  if (world > 1) log::set_line_prefix("[rank " + std::to_string(rank) + "/" + std::to_string(world) + "] ");
  if (rank == 0)
    std::cout << c.sweep_file << ": " << points.size() << " scenes"
              << (c.part.empty() ? "" : ", part " + c.part + ": " + std::to_string(mine.size()) + " of them") << ", "
              << world << " rank(s)\n";
  RunOptions options = run_options(c);
  for (const auto& point : points) options.shared_folders.push_back(point.output_dir);  // by cache key
  int failures = 0;
  for (std::size_t j = 0; j < mine.size(); ++j) {
    const std::size_t i = mine[j];
    if (static_cast<int>(j % static_cast<std::size_t>(world)) != rank) continue;
    try {
      Plan plan = load_sweep_point(points[i]);
      auto outcomes = run_plan(plan, options);
      print_outcomes(plan, outcomes);
    } catch (const std::exception& e) {
      std::cerr << log::line_prefix() << "error: " << points[i].scene_file << ": " << e.what() << "\n";
      ++failures;
    }
  }
#if TIDALFRAG_WITH_MPI
  if (mpi) {
    int total = 0;
    MPI_Allreduce(&failures, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    failures = total;
  }
#else
  (void)mpi;
#endif
  // The combined table of what every point has now (this part's and the others'): one
  // writer, after every rank is done. A dry run writes only the scenes.
  if (rank == 0 && !c.dry_run) {
    const fs::path dir = points.empty() ? fs::path() : points.front().output_dir.parent_path();
    const fs::path table = write_sweep_table(collect_sweep_table(points), dir);
    std::cout << log::line_prefix() << "sweep table: " << table.string() << " (and "
              << (dir / (std::string(kSweepTableName) + ".h5")).string() << "); draw it with: tidalfrag report "
              << dir.string() << "\n";
  }
  return failures ? 1 : 0;
}

int dispatch(const Subcommands& sub, const CommandLine& c, const std::string& version_text, bool mpi) {
  if (*sub.run) return run_scene(c.scene, c.out, c.overrides, c.removals, run_options(c), !c.no_report, c.json_record);
  if (*sub.validate) return is_sweep_file(c.scene) ? validate_sweep(c) : validate_scene(c);
  if (*sub.info) return info(c);
  for (const auto& [name, command] : sub.stage_commands)
    if (*command) return stage_command(name, c);
  if (*sub.version) {
    std::cout << version_text << "\nwaiting threads: " << wait_policy_description() << "\n";
    return 0;
  }
  if (*sub.stages) return list_stages(c);
  if (*sub.report) return report(c);
  if (*sub.sweep) return sweep(c, mpi);
  return 0;
}

// Runs `command` and turns what it throws into the exit code: 2 for bad input (the
// scene, units, artifacts, the command line), 1 for anything else.
template <class Command>
int exit_code_of(const Command& command) {
  try {
    return command();
  } catch (const ConfigError& e) {
    // A scene error a stage found after loading carries only its key: find its line.
    std::cerr << "error: " << e.located().report() << "\n";
  } catch (const InputError& e) {  // units, artifacts, the command line (core/input_error.hpp)
    std::cerr << "error: " << e.report() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  // Before anything starts a thread or MPI: may execute the program once more.
  apply_wait_policy(argv);
  bool mpi = false;
#if TIDALFRAG_WITH_MPI
  mpi = launched_by_mpi();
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
  CommandLine c;
  app.add_flag("-q,--quiet", c.quiet, "Only warnings and errors");
  app.add_flag("-v,--verbose", c.verbose, "Debug output");
  Subcommands sub;
  sub.run = add_run(app, c);
  sub.validate = add_validate(app, c);
  sub.info = add_info(app, c);
  for (const KnownCommand& known : stage_commands())
    sub.stage_commands.emplace_back(known.command->name, add_stage_command(app, c, *known.command, known.stage));
  sub.stages = add_stages(app, c);
  sub.version = app.add_subcommand("version", "Print the version, the commit it was built from and how threads wait");
  sub.report = add_report(app, c);
  sub.sweep = add_sweep(app, c);

  const int code = exit_code_of([&] {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      const int help_or_error = app.exit(e);  // 0 after --help or --version
      return help_or_error != 0 ? 2 : 0;
    }
    log::set_level(c.quiet ? log::Level::warn : c.verbose ? log::Level::debug : log::Level::info);
    return dispatch(sub, c, version_text, mpi);
  });
#if TIDALFRAG_WITH_MPI
  if (mpi) MPI_Finalize();
#endif
  return code;
}
