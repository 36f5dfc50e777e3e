#include "pipeline/report.hpp"

#include "core/json.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <cstring>
#include <map>
#include <sstream>

#include "core/artifact.hpp"
#include "core/json.hpp"
#include "core/safe_file.hpp"
#include "pipeline/registry.hpp"
#include "pipeline/runner.hpp"
#include "core/subprocess.hpp"
#include "pipeline/summary.hpp"
#include "pipeline/sweep_report.hpp"

#ifndef TIDALFRAG_SOURCE_DIR
#define TIDALFRAG_SOURCE_DIR "."
#endif

namespace tidalfrag::pipeline {

namespace fs = std::filesystem;

namespace {
// The plot script's command line for `artifact_path` (StageDescriptor::plot): python3, the
// script, its arguments with "{artifact}" and "{plots}" filled in. No shell: every path is
// one argument, whatever characters it holds.
std::vector<std::string> plot_command(const fs::path& script_path, const PlotScript& plot, const fs::path& artifact_path,
                                      const fs::path& plots_dir) {
  std::vector<std::string> argv = {"/usr/bin/python3", script_path.string()};
  for (const std::string& a : plot.arguments)
    argv.push_back(a == "{artifact}" ? artifact_path.string() : a == "{plots}" ? plots_dir.string() : a);
  return argv;
}

// plots/.<artifact>.drawn: first line the artifact's identity (its hash and the bytes'
// checksum), then the PNGs its script wrote. Lets a rerun skip scripts whose input is
// unchanged.
struct DrawnRecord {
  std::string identity;
  std::vector<std::string> pngs;
};

std::optional<DrawnRecord> read_drawn(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(file, ec))) return std::nullopt;
  std::ifstream in(file);
  DrawnRecord r;
  if (!std::getline(in, r.identity) || r.identity.empty()) return std::nullopt;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) r.pngs.push_back(line);
  return r;
}

// True when a plot script's log holds a line other than "wrote ..." (a warning).
bool has_more_than_wrote_lines(const fs::path& log) {
  std::ifstream in(log);
  std::string line;
  for (std::size_t lines = 0; std::getline(in, line) && lines < 10000; ++lines)
    if (!line.empty() && line.rfind("wrote ", 0) != 0) return true;
  return false;
}

std::map<fs::path, fs::file_time_type> pngs_in(const fs::path& dir) {
  std::map<fs::path, fs::file_time_type> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".png" && it->is_regular_file(ec) && !it->is_symlink(ec))
      out[it->path()] = fs::last_write_time(it->path(), ec);
  return out;
}
}  // namespace

fs::path plot_scripts_directory(std::string* looked_in) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("TIDALFRAG_SCRIPTS_DIR")) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "tidalfrag" / "scripts");
  candidates.push_back(fs::path(TIDALFRAG_SOURCE_DIR) / "scripts");
  std::string tried;
  for (const auto& c : candidates) {
    tried += (tried.empty() ? "" : ", ") + c.string();
    if (fs::is_regular_file(c / "plot_thermal.py", ec)) return fs::absolute(c).lexically_normal();
  }
  if (looked_in) *looked_in = tried;
  return {};
}

ReportResult write_report(const fs::path& output_dir_arg, bool make_plots, bool force_plots) {
  if (!fs::is_directory(output_dir_arg)) throw UsageError(output_dir_arg.string() + " is not a directory");
  // Absolute paths for the scripts: a relative one starting with '-' would read as an option.
  const fs::path output_dir = fs::absolute(output_dir_arg).lexically_normal();
  check_path_length(output_dir);  // too long for the plots' temporaries: exit 2, nothing written
  if (::access(output_dir.c_str(), W_OK) != 0)
    throw UsageError("cannot write the report into " + output_dir_arg.string() + ": " + std::strerror(errno) +
                     " (read-only file system or no permission); run `tidalfrag report` on a writable copy, "
                     "or pass --no-report to `run`");
  if (is_sweep_folder(output_dir)) return write_sweep_report(output_dir, make_plots);  // a sweep's table
  ReportResult result;
  const std::vector<std::string>& artifacts = all_artifact_names();  // pipeline/registry.hpp
  bool any = false;
  for (const auto& a : artifacts) any = any || fs::exists(output_dir / (a + ".h5"));
  if (!any)
    throw UsageError(output_dir_arg.string() + " holds no artifact (" + [&] {
      std::string list;
      for (const auto& a : artifacts) list += (list.empty() ? "" : ", ") + a + ".h5";
      return list;
    }() + "): give a scene's output directory after `tidalfrag run`");
  // Under the folder's lock, like a run: the plot scripts' temporaries are recorded
  // (TIDALFRAG_TEMPORARY_RECORD), so a killed script's leftover is removed later and
  // nothing of the user's is.
  OutputLock lock(output_dir);
  TemporaryRecord record(output_dir);
  record.remove_leftovers();
  std::string looked_in;
  const fs::path scripts_dir = make_plots ? plot_scripts_directory(&looked_in) : fs::path();
  if (make_plots && scripts_dir.empty()) {
    result.warnings.push_back("no plots: the plot scripts were not found (looked in " + looked_in +
                              "); set TIDALFRAG_SCRIPTS_DIR to the folder holding plot_*.py");
    make_plots = false;
  }
  const fs::path plots_dir = output_dir / "plots";
  if (make_plots) create_directories_no_symlinks(output_dir, "plots");
  std::ostringstream md;
  // summary.json: the same, for programs (docs/artifacts.md "summary.json").
  Json summary_json = Json::object();
  summary_json["output_dir"] = output_dir.string();
  summary_json["report"] = "report.md";
  Json& artifacts_json = summary_json["artifacts"];
  artifacts_json = Json::object();
  md << "# tidalfrag report: " << output_dir.filename().string() << "\n\n";
  for (const std::string& artifact : artifacts) {
    fs::path path = output_dir / (artifact + ".h5");
    if (!fs::exists(path)) continue;
    ArtifactReader reader(path);
    md << "## " << artifact << ".h5\n\n";
    md << "- schema: `" << (reader.has_attribute("/", "schema_name") ? reader.schema_name() : "?") << "`, created "
       << (reader.has_attribute("/", "created") ? reader.attribute("/", "created") : "?") << ", commit "
       << (reader.has_attribute("/", "git_commit") ? reader.attribute("/", "git_commit") : "?") << "\n\n";
    std::string summary = physics_summary(path);
    if (!summary.empty()) md << "```\n" << summary << "```\n\n";
    if (const auto warnings = artifact_warnings(reader); !warnings.empty()) {
      md << "**Warnings of the stage that wrote it:**\n\n";
      for (const auto& w : warnings) md << "- " << w << "\n";
      md << "\n";
    }
    artifacts_json[artifact] = artifact_json(path, false, false);  // the scene: scene.resolved.yaml
    const StageDescriptor* stage = descriptor_of_artifact(artifact);  // pipeline/registry.hpp
    if (make_plots && stage && !stage->plot.script.empty()) {
      const fs::path script_path = scripts_dir / stage->plot.script;
      if (!fs::exists(script_path)) {
        result.warnings.push_back("no plots for " + artifact + ".h5: " + script_path.string() + " is missing");
        continue;
      }
      // Unchanged artifact, its PNGs still there: reuse them (no Python start-up).
      const std::string identity = reader.artifact_hash() + "@" + reader.content_id();
      const fs::path drawn_file = plots_dir / ("." + artifact + ".drawn");
      if (!force_plots) {
        if (auto drawn = read_drawn(drawn_file); drawn && drawn->identity == identity) {
          bool all_there = true;
          for (const auto& png : drawn->pngs) all_there = all_there && fs::is_regular_file(plots_dir / png);
          if (all_there) {
            for (const auto& png : drawn->pngs) {
              result.plots.push_back(plots_dir / png);
              md << "![" << fs::path(png).stem().string() << "](plots/" << png << ")\n\n";
            }
            result.plots_reused += drawn->pngs.size();
            continue;
          }
        }
      }
      auto before = pngs_in(plots_dir);
      const fs::path log_path = plots_dir / (artifact + ".log");
      const ProgramResult run = run_program(plot_command(script_path, stage->plot, path, plots_dir), log_path);
      if (!run.started || run.exit_code != 0) {
        result.warnings.push_back(stage->plot.script + " failed for " + path.string() +
                                  (run.started ? " (exit " + std::to_string(run.exit_code) + "; see " +
                                                     log_path.string() + ")"
                                               : ": " + run.error));
        continue;
      }
      std::string record = identity + "\n";
      for (const auto& [png, mtime] : pngs_in(plots_dir))
        if (!before.count(png) || before.at(png) != mtime) {  // written by this script now
          result.plots.push_back(png);
          record += png.filename().string() + "\n";
          md << "![" << png.stem().string() << "](plots/" << png.filename().string() << ")\n\n";
        }
      replace_file_atomically(drawn_file, record);
      // A log is kept only when the script said something beyond the "wrote <png>"
      // lines every script prints (the report lists the PNGs itself): warnings.
      std::error_code ec;
      if (fs::is_regular_file(fs::symlink_status(log_path, ec)) && !has_more_than_wrote_lines(log_path))
        fs::remove(log_path, ec);
    }
  }
  result.markdown = output_dir / "report.md";
  replace_file_atomically(result.markdown, md.str());  // never through a planted symlink
  Json plots = Json::array();
  for (const auto& png : result.plots) plots.push_back(fs::relative(png, output_dir).string());
  summary_json["plots"] = plots;
  result.json = output_dir / "summary.json";
  replace_file_atomically(result.json, summary_json.dump() + "\n");
  return result;
}

}  // namespace tidalfrag::pipeline
