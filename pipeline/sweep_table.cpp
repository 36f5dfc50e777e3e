#include "pipeline/sweep_table.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/artifact.hpp"
#include "core/number_format.hpp"
#include "core/safe_file.hpp"
#include "core/units.hpp"
#include "pipeline/registry.hpp"
#include "pipeline/runner.hpp"

namespace tidalfrag::pipeline {

namespace fs = std::filesystem;

namespace {

// The headlines of one current artifact, by column name ("dem.fragments").
std::vector<std::pair<SweepTable::Column, double>> headlines_of(const std::string& artifact, const fs::path& path) {
  const StageDescriptor* d = descriptor_of_artifact(artifact);
  if (!d || !d->output.headlines) return {};
  std::vector<std::pair<SweepTable::Column, double>> out;
  for (const Headline& h : d->output.headlines(ArtifactReader(path)))
    out.push_back({{artifact + "." + h.name, h.unit, h.description}, h.value});
  return out;
}

std::size_t column_index(SweepTable& table, const SweepTable::Column& column) {
  for (std::size_t c = 0; c < table.columns.size(); ++c)
    if (table.columns[c].name == column.name) return c;
  table.columns.push_back(column);
  for (auto& row : table.rows) row.values.push_back(std::nan(""));
  return table.columns.size() - 1;
}

// One point's row: the plan's artifacts as the cache sees them, the headlines of the
// current ones. A point that no longer loads (its base scene changed) says why.
SweepTable::Row row_of(SweepTable& table, const SweepPoint& point) {
  SweepTable::Row row;
  row.point = point.name;
  for (const auto& [key, value] : point.axis_values) row.axis_values.push_back(value);
  row.values.assign(table.columns.size(), std::nan(""));
  std::string missing, stale;
  try {
    const Plan plan = load_sweep_point(point);
    const std::map<std::string, std::string> states = artifact_states(plan);
    for (const auto& s : plan.stages) {
      if (!s.selected) continue;
      const std::string artifact = s.stage->artifact();
      const std::string state = states.at(artifact);
      if (state == "missing") missing += (missing.empty() ? "" : ", ") + s.stage->name();
      if (state == "stale") stale += (stale.empty() ? "" : ", ") + s.stage->name();
      if (state != "current") continue;
      for (const auto& [column, value] : headlines_of(artifact, plan.artifact_path(artifact))) {
        const std::size_t c = column_index(table, column);
        row.values.resize(table.columns.size(), std::nan(""));
        row.values[c] = value;
      }
    }
    row.status = missing.empty() && stale.empty() ? "complete"
                 : !missing.empty() && !stale.empty() ? "missing: " + missing + "; stale: " + stale
                 : !missing.empty() ? "missing: " + missing : "stale: " + stale;
  } catch (const std::exception& e) {
    row.status = std::string("error: ") + e.what();
  }
  return row;
}

// RFC 4180: a field with a comma, quote or line break is quoted, quotes doubled.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_number(double v) { return std::isfinite(v) ? printf_number(v, "%.10g") : std::string(); }

std::string csv_text(const SweepTable& t) {
  std::ostringstream out;
  out << "point,status";
  for (const auto& key : t.axis_keys) out << "," << csv_field(key);
  for (const auto& c : t.columns) out << "," << csv_field(c.name + " [" + c.unit + "]");
  out << "\n";
  for (const auto& row : t.rows) {
    out << csv_field(row.point) << "," << csv_field(row.status);
    for (const auto& v : row.axis_values) out << "," << csv_field(v);
    for (const double v : row.values) out << "," << csv_number(v);
    out << "\n";
  }
  return out.str();
}

// The values of one axis in SI units and that unit ("m", "1"), when every one of them
// is a number of one dimension; no values otherwise (a preset name, a list, mixed units).
std::pair<std::vector<double>, std::string> si_values(const SweepTable& t, std::size_t axis) {
  std::vector<double> out;
  std::string unit;
  for (const auto& row : t.rows) {
    try {
      const Quantity q = parse_quantity(row.axis_values[axis]);
      const std::string u = q.dimension == dim::dimensionless ? "1" : q.dimension.si_unit();
      if (!unit.empty() && u != unit) return {};
      unit = u;
      out.push_back(q.value);
    } catch (const std::exception&) {
      return {};
    }
  }
  return {out, unit};
}

void write_h5(const SweepTable& t, const fs::path& path) {
  Provenance provenance;
  provenance.schema_name = kSweepTableSchema;
  provenance.schema_version = 1;
  provenance.resolved_scene_yaml = t.sweep_text;  // what was swept, as written
  ArtifactWriter out(path, provenance);
  out.set_attribute("/", "sweep_file", t.sweep_file);
  std::vector<std::string> names, statuses;
  for (const auto& row : t.rows) names.push_back(row.point), statuses.push_back(row.status);
  out.write_strings("points/name", names, "the point's name, its folder under the sweep's output_dir");
  out.write_strings("points/status", statuses, "complete, or which stages are missing or stale");
  for (std::size_t a = 0; a < t.axis_keys.size(); ++a) {
    std::vector<std::string> values;
    for (const auto& row : t.rows) values.push_back(row.axis_values[a]);
    out.write_strings("axes/" + t.axis_keys[a], values, "grid value as written in the sweep file");
    const auto [si, unit] = si_values(t, a);
    if (!si.empty()) out.write("axes_si/" + t.axis_keys[a], si, unit, "grid value in SI units");
  }
  std::vector<std::string> order;  // HDF5 lists names sorted; readers keep the table's order
  for (const auto& c : t.columns) order.push_back(c.name);
  out.write_strings("columns", order, "the headline columns in the table's order (headlines/<name>)");
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    std::vector<double> values;
    for (const auto& row : t.rows) values.push_back(row.values[c]);
    out.write("headlines/" + t.columns[c].name, values, t.columns[c].unit,
              t.columns[c].description + "; NaN: not computed or not current");
  }
  out.commit();
}

std::string sweep_table_summary(const ArtifactReader& r) {
  if (!r.has("points/status")) return "";
  const auto statuses = r.read_strings("points/status");
  std::size_t complete = 0;
  for (const auto& s : statuses) complete += s == "complete" ? 1 : 0;
  return "sweep table: " + std::to_string(statuses.size()) + " points, " + std::to_string(complete) + " complete; " +
         std::to_string(r.has("headlines") ? r.list("headlines").size() : 0) + " headline columns\n";
}

}  // namespace

SweepTable collect_sweep_table(const std::vector<SweepPoint>& points) {
  SweepTable table;
  if (points.empty()) return table;
  table.sweep_file = points.front().sweep_file;
  std::ifstream in(table.sweep_file);
  std::ostringstream text;
  text << in.rdbuf();
  table.sweep_text = text.str();
  for (const auto& [key, value] : points.front().axis_values) table.axis_keys.push_back(key);
  for (const auto& point : points) table.rows.push_back(row_of(table, point));
  return table;
}

fs::path write_sweep_table(const SweepTable& table, const fs::path& dir) {
  const fs::path csv = dir / (std::string(kSweepTableName) + ".csv");
  replace_file_atomically(csv, csv_text(table));
  write_h5(table, dir / (std::string(kSweepTableName) + ".h5"));
  return csv;
}

const ArtifactContract& sweep_table_contract() {
  static const ArtifactContract contract{nullptr, &sweep_table_summary, nullptr};
  return contract;
}

}  // namespace tidalfrag::pipeline
