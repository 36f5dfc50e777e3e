#pragma once
// `tidalfrag report <sweep output_dir>`: the sweep's combined table (sweep_table.h5,
// pipeline/sweep_table.hpp) as report.md, summary.json and a plot of its headline
// figures against the grid (scripts/plot_sweep.py).
#include <filesystem>

#include "pipeline/report.hpp"

namespace tidalfrag::pipeline {

// True when `dir` is a sweep's output folder (it holds sweep_table.h5).
bool is_sweep_folder(const std::filesystem::path& dir);

ReportResult write_sweep_report(const std::filesystem::path& output_dir, bool make_plots);

}  // namespace tidalfrag::pipeline
