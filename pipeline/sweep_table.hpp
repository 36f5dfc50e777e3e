#pragma once
// A sweep's combined table: a row per point, the grid's full key paths and each point's
// headline figures (core/stage.hpp Headline) as columns, written beside the points as
// <sweep output_dir>/sweep_table.csv and sweep_table.h5 (docs/artifacts.md) and drawn
// by `tidalfrag report <sweep output_dir>`.
#include <filesystem>
#include <string>
#include <vector>

#include "core/stage.hpp"
#include "pipeline/sweep.hpp"

namespace tidalfrag::pipeline {

inline constexpr const char* kSweepTableSchema = "tidalfrag.sweep_table";
inline constexpr const char* kSweepTableName = "sweep_table";  // .csv and .h5

struct SweepTable {
  struct Column {
    std::string name;  // "<artifact>.<headline name>", e.g. "dem.escaping_mass_fraction"
    std::string unit, description;
  };
  struct Row {
    std::string point;   // its name, its folder under the sweep's output_dir
    std::string status;  // "complete", or what is not: "missing: flyby", "stale: thermal", "error: ..."
    std::vector<std::string> axis_values;  // as written in the grid, one per axis key
    std::vector<double> values;            // one per column; NaN: not there (or not current)
  };
  std::string sweep_file, sweep_text;  // the sweep file's path and its text
  std::vector<std::string> axis_keys;  // full key paths, in the grid's order
  std::vector<Column> columns;         // in the order the first points give them
  std::vector<Row> rows;               // in the grid's order
};

// What is on disk now for every point: current artifacts give their headlines; stale
// or missing ones leave NaN and say so in the row's status. Runs nothing.
SweepTable collect_sweep_table(const std::vector<SweepPoint>& points);

// <dir>/sweep_table.csv (a header line of column names with units, RFC 4180 quoting)
// and <dir>/sweep_table.h5 (schema tidalfrag.sweep_table: points/name, points/status,
// axes/<key> as written and, where every value is a number of one dimension,
// axes_si/<key> in SI units, columns (the headline names in order), headlines/<column>
// with units), each replaced atomically. Returns the CSV's path.
std::filesystem::path write_sweep_table(const SweepTable& table, const std::filesystem::path& dir);

// The contract `tidalfrag info` reads sweep_table.h5 by (no schema: a table of its own
// making, version 1), with a one-line summary.
const ArtifactContract& sweep_table_contract();

}  // namespace tidalfrag::pipeline
