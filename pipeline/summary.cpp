#include "pipeline/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/artifact.hpp"
#include "core/constants.hpp"
#include "core/json.hpp"
#include "core/number_format.hpp"
#include "pipeline/registry.hpp"

namespace tidalfrag::pipeline {

namespace {

bool is_dataset(const ArtifactReader& r, const std::string& name) {
  try {
    r.shape(name);
    return true;
  } catch (const ArtifactError&) {
    return false;
  }
}

void walk(const ArtifactReader& r, const std::string& group, std::ostringstream& out) {
  for (const auto& child : r.list(group)) {
    std::string name = group == "/" ? child : group + "/" + child;
    if (!is_dataset(r, name)) {
      out << "  " << name << "/\n";
      walk(r, name, out);
      continue;
    }
    auto shape = r.shape(name);
    std::string dims;
    for (auto d : shape) dims += (dims.empty() ? "" : " x ") + std::to_string(d);
    if (dims.empty()) dims = "scalar";
    std::string units = r.has_attribute(name, "units") ? r.attribute(name, "units") : "?";
    out << "  " << name << "  [" << dims << "]  " << units;
    std::size_t count = 1;
    for (auto d : shape) count *= d;
    if (count <= 6) {
      try {
        auto values = r.read_doubles(name);
        out << "  =";
        for (double v : values) out << " " << printf_number(v);
      } catch (const ArtifactError&) {
        try {
          auto strings = r.read_strings(name);
          out << "  =";
          for (const auto& s : strings) out << " " << s;
        } catch (const ArtifactError&) {
        }
      }
    }
    out << "\n";
  }
}

// The non-empty lines of a text.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace

// The root attributes beyond provenance (periastron_distance, settled, ...), each with
// its unit; a long or multi-line text (the resolved scene) is named, not printed.
void write_root_attributes(const ArtifactReader& r, const std::set<std::string>& shown, std::ostringstream& out) {
  std::vector<std::string> lines;
  for (const std::string& name : r.attribute_names("/")) {
    const std::string suffix = kAttributeUnitsSuffix;
    if (shown.count(name) ||
        (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0))
      continue;
    if (r.attribute_is_numeric("/", name)) {
      const std::string units = r.attribute_units("/", name);
      const double v = r.attribute_double("/", name);
      const bool whole = v == std::floor(v) && std::abs(v) < 1e15;  // counts and flags as written
      lines.push_back(name + ": " + printf_number(v, whole ? "%.0f" : "%.6g") +
                      (units.empty() || units == "1" ? "" : " " + units));
    } else {
      const std::string text = r.attribute("/", name);
      lines.push_back(name + ": " + (text.size() <= 80 && text.find('\n') == std::string::npos
                                         ? text
                                         : "(" + std::to_string(text.size()) + " characters; info --json shows it)"));
    }
  }
  if (lines.empty()) return;
  out << "attributes:\n";
  for (const auto& line : lines) out << "  " << line << "\n";
}

std::vector<std::string> artifact_warnings(const ArtifactReader& r) {
  if (!r.has_attribute("/", "warnings") || r.attribute_is_numeric("/", "warnings")) return {};
  return lines_of(r.attribute("/", "warnings"));
}

std::string describe_artifact(const std::filesystem::path& path) {
  ArtifactReader r(path);
  std::ostringstream out;
  out << path.string() << "\n";
  const std::vector<std::string> provenance = {"schema_name", "schema_version", "software_name", "software_version",
                                               "git_commit",  "created",        "config_hash",   "input_hashes",
                                               "artifact_hash"};
  for (const std::string& key : provenance)
    if (r.has_attribute("/", key)) out << "  " << key << ": " << r.attribute("/", key) << "\n";
  std::set<std::string> shown(provenance.begin(), provenance.end());
  shown.insert("warnings");  // below, a line each
  write_root_attributes(r, shown, out);
  const std::vector<std::string> warnings = artifact_warnings(r);
  if (!warnings.empty()) {
    out << "warnings (of the stage that wrote it):\n";
    for (const auto& w : warnings) out << "  " << w << "\n";
  }
  std::string phys = physics_summary(path);
  if (!phys.empty()) {
    out << "summary:\n";
    std::istringstream lines(phys);
    for (std::string line; std::getline(lines, line);) out << "  " << line << "\n";
  }
  out << "datasets:\n";
  walk(r, "/", out);
  return out.str();
}

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// An object's attributes: strings as strings, numbers as {"value", "units"}; the
// `<name>_units` companions are folded into the number they belong to.
Json attributes_json(const ArtifactReader& r, const std::string& object, bool with_scene) {
  Json out = Json::object();
  for (const auto& name : r.attribute_names(object)) {
    if (!with_scene && (name == "resolved_scene" || name == "stage_config")) continue;
    if (ends_with(name, kAttributeUnitsSuffix) &&
        r.attribute_is_numeric(object, name.substr(0, name.size() - std::string(kAttributeUnitsSuffix).size())))
      continue;
    if (!r.attribute_is_numeric(object, name)) {
      out[name] = r.attribute(object, name);
      continue;
    }
    Json number = Json::object();
    number["value"] = r.attribute_double(object, name);
    const std::string units = r.attribute_units(object, name);
    number["units"] = units.empty() ? Json() : Json(units);
    out[name] = number;
  }
  return out;
}

void datasets_json(const ArtifactReader& r, const std::string& group, Json& list) {
  for (const auto& child : r.list(group)) {
    const std::string name = group == "/" ? child : group + "/" + child;
    if (!is_dataset(r, name)) {
      datasets_json(r, name, list);
      continue;
    }
    Json d = Json::object();
    d["name"] = name;
    Json shape = Json::array();
    std::size_t count = 1;
    for (auto n : r.shape(name)) shape.push_back(n), count *= n;
    d["shape"] = shape;
    d["units"] = r.has_attribute(name, "units") ? Json(r.attribute(name, "units")) : Json();
    d["description"] = r.has_attribute(name, "description") ? Json(r.attribute(name, "description")) : Json();
    if (count <= 6) {
      try {
        d["values"] = Json(r.read_doubles(name));
      } catch (const ArtifactError&) {
        try {
          d["values"] = Json(r.read_strings(name));
        } catch (const ArtifactError&) {
        }
      }
    }
    list.push_back(d);
  }
}

}  // namespace

Json artifact_json(const std::filesystem::path& path, bool with_datasets, bool with_scene) {
  ArtifactReader r(path);
  Json out = Json::object();
  out["path"] = path.string();
  out["attributes"] = attributes_json(r, "/", with_scene);
  out["summary"] = Json(lines_of(physics_summary(path)));
  out["warnings"] = Json(artifact_warnings(r));
  if (with_datasets) {
    Json list = Json::array();
    datasets_json(r, "/", list);
    out["datasets"] = list;
  }
  return out;
}

std::string physics_summary(const std::filesystem::path& path) {
  ArtifactReader r(path);
  if (!r.has_attribute("/", "schema_name")) return "";
  // The summary of the stage that writes this schema (its descriptor, core/stage.hpp).
  const KnownSchema known = find_schema(r.schema_name());
  if (!known.contract || !known.contract->summary) return "";
  // A dataset the summary cannot read (wrong shape, damaged) is an ArtifactError for the
  // caller: info and report exit 2 naming it, as the stages that read the file would.
  return known.contract->summary(r);
}


}  // namespace tidalfrag::pipeline
