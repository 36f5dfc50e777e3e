#pragma once
// `tidalfrag report OUTDIR`: a Markdown summary of every artifact in a scene's
// output directory and the plots of every stage that ran, and the same summary as
// JSON (summary.json) for programs.
#include <filesystem>
#include <string>
#include <vector>

namespace tidalfrag::pipeline {

struct ReportResult {
  std::filesystem::path markdown;
  std::filesystem::path json;  // summary.json: each artifact's attributes and summary lines
  std::vector<std::filesystem::path> plots;
  std::size_t plots_reused = 0;       // of `plots`, drawn by an earlier report of the same artifacts
  std::vector<std::string> warnings;  // plot scripts that failed or were not found, with their message
};

// Plots are redrawn only for artifacts whose content changed since they were last
// drawn (plots/.<artifact>.drawn records the artifact's identity and its PNGs), unless
// `force_plots`. A directory without any artifact is a UsageError.
ReportResult write_report(const std::filesystem::path& output_dir, bool make_plots = true,
                          bool force_plots = false);

// Where the plot scripts are: $TIDALFRAG_SCRIPTS_DIR, else ../share/tidalfrag/scripts
// beside the executable (an installed copy), else the source tree's scripts/ (a build
// tree). Empty when none holds them; `looked_in` lists the places tried.
std::filesystem::path plot_scripts_directory(std::string* looked_in = nullptr);

}  // namespace tidalfrag::pipeline
