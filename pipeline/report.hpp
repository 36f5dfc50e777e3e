#pragma once
// `tidalfrag report OUTDIR`: a Markdown summary of every artifact in a scene's
// output directory and the plots of every stage that ran.
#include <filesystem>
#include <string>
#include <vector>

namespace tidalfrag::pipeline {

struct ReportResult {
  std::filesystem::path markdown;
  std::vector<std::filesystem::path> plots;
  std::vector<std::string> warnings;  // plot scripts that failed, with their message
};

ReportResult write_report(const std::filesystem::path& output_dir, bool make_plots = true);

}  // namespace tidalfrag::pipeline
