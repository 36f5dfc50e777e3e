#include "pipeline/sweep_report.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/artifact.hpp"
#include "core/json.hpp"
#include "core/number_format.hpp"
#include "core/safe_file.hpp"
#include "core/subprocess.hpp"
#include "pipeline/runner.hpp"
#include "pipeline/sweep_table.hpp"

namespace tidalfrag::pipeline {

namespace fs = std::filesystem;

namespace {

fs::path table_path(const fs::path& dir) { return dir / (std::string(kSweepTableName) + ".h5"); }

// A Markdown cell: '|' escaped, line breaks as spaces.
std::string cell(std::string text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out;
}

// The table as Markdown: point, status, the grid's keys, then every headline column
// that holds a number somewhere (NaN: "-").
std::string markdown_table(const ArtifactReader& r) {
  const auto names = r.read_strings("points/name");
  const auto statuses = r.read_strings("points/status");
  std::vector<std::string> header = {"point", "status"};
  std::vector<std::vector<std::string>> columns = {names, statuses};
  for (const auto& key : r.list("axes")) {
    header.push_back("`" + key + "`");
    columns.push_back(r.read_strings("axes/" + key));
  }
  if (r.has("columns"))
    for (const auto& name : r.read_strings("columns")) {
      const std::string path = "headlines/" + name;
      const auto values = r.read_doubles(path);
      bool any = false;
      std::vector<std::string> text;
      for (double v : values) {
        any = any || std::isfinite(v);
        text.push_back(std::isfinite(v) ? readable_number(v, 4) : "-");
      }
      if (!any) continue;
      const std::string unit = r.has_attribute(path, "units") ? r.attribute(path, "units") : "1";
      header.push_back(name + (unit == "1" ? "" : " [" + unit + "]"));
      columns.push_back(text);
    }
  std::ostringstream md;
  md << "|";
  for (const auto& h : header) md << " " << cell(h) << " |";
  md << "\n|";
  for (std::size_t c = 0; c < header.size(); ++c) md << "---|";
  md << "\n";
  for (std::size_t row = 0; row < names.size(); ++row) {
    md << "|";
    for (const auto& column : columns) md << " " << cell(row < column.size() ? column[row] : "") << " |";
    md << "\n";
  }
  return md.str();
}

}  // namespace

bool is_sweep_folder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(table_path(dir), ec);
}

ReportResult write_sweep_report(const fs::path& output_dir, bool make_plots) {
  ReportResult result;
  OutputLock lock(output_dir);  // as a run's report: the plot script's temporaries are recorded
  TemporaryRecord record(output_dir);
  record.remove_leftovers();
  verify_artifact(table_path(output_dir));
  const ArtifactReader reader(table_path(output_dir));
  std::ostringstream md;
  md << "# tidalfrag sweep report: " << output_dir.filename().string() << "\n\n"
     << "- sweep file: `" << (reader.has_attribute("/", "sweep_file") ? reader.attribute("/", "sweep_file") : "?")
     << "`, table written " << (reader.has_attribute("/", "created") ? reader.attribute("/", "created") : "?")
     << ", commit " << (reader.has_attribute("/", "git_commit") ? reader.attribute("/", "git_commit") : "?") << "\n"
     << "- every column, with units and descriptions: `" << kSweepTableName << ".csv`, `" << kSweepTableName
     << ".h5`; each point's own report: `tidalfrag report " << output_dir.filename().string() << "/<point>`\n\n"
     << markdown_table(reader) << "\n";
  std::string looked_in;
  const fs::path scripts_dir = make_plots ? plot_scripts_directory(&looked_in) : fs::path();
  if (make_plots && scripts_dir.empty())
    result.warnings.push_back("no plots: the plot scripts were not found (looked in " + looked_in +
                              "); set TIDALFRAG_SCRIPTS_DIR to the folder holding plot_*.py");
  if (make_plots && !scripts_dir.empty()) {
    create_directories_no_symlinks(output_dir, "plots");
    const fs::path plots = output_dir / "plots", log_path = plots / "sweep.log";
    const ProgramResult run = run_program({"/usr/bin/python3", (scripts_dir / "plot_sweep.py").string(),
                                           table_path(output_dir).string(), plots.string()},
                                          log_path);
    const fs::path png = plots / "sweep_headlines.png";
    if (!run.started || run.exit_code != 0)
      result.warnings.push_back("plot_sweep.py failed for " + table_path(output_dir).string() +
                                (run.started ? " (exit " + std::to_string(run.exit_code) + "; see " + log_path.string() + ")"
                                             : ": " + run.error));
    else if (fs::is_regular_file(png)) {
      result.plots.push_back(png);
      md << "![headline figures against the grid](plots/sweep_headlines.png)\n";
    }
  }
  result.markdown = output_dir / "report.md";
  replace_file_atomically(result.markdown, md.str());
  Json summary = Json::object();
  summary["output_dir"] = output_dir.string();
  summary["report"] = "report.md";
  summary["sweep_table"] = std::string(kSweepTableName) + ".csv";
  Json plots = Json::array();
  for (const auto& p : result.plots) plots.push_back(fs::relative(p, output_dir).string());
  summary["plots"] = plots;
  result.json = output_dir / "summary.json";
  replace_file_atomically(result.json, summary.dump() + "\n");
  return result;
}

}  // namespace tidalfrag::pipeline
