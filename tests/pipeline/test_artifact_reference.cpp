// docs/artifacts.md against the schema headers: each artifact's section holds the table
// of its datasets (name, unit, description) exactly as the schema header spells them,
// so the reference cannot drift from what the stages write.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/schema.hpp"
#include "dem/schema/aggregate_artifact.hpp"
#include "dem/schema/dem_artifact.hpp"
#include "dynamics/schema/drift_artifact.hpp"
#include "lightcurve/schema/lightcurve_artifact.hpp"
#include "thermal/schema/thermal_artifact.hpp"

using namespace tidalfrag;

namespace {

std::string artifacts_md() {
  std::ifstream in(std::string(TIDALFRAG_SOURCE_DIR) + "/docs/artifacts.md");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A Markdown table cell: '|' escaped.
std::string cell(const std::string& text) {
  std::string out;
  for (const char ch : text) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

// The table the reference holds for `datasets`, between its two marker lines.
std::string dataset_table(const std::string& schema_name, const std::vector<DatasetSpec>& datasets) {
  std::string t = "<!-- datasets of " + schema_name + " -->\n| dataset | units | description |\n|---|---|---|\n";
  for (const DatasetSpec& d : datasets)
    t += "| `" + std::string(d.name) + "` | " + cell(d.units) + " | " + cell(d.description) + " |\n";
  return t + "<!-- end of datasets of " + schema_name + " -->\n";
}

// The table the reference holds for `attributes` (a string attribute's unit shows as "text").
std::string attribute_table(const std::string& label, const std::vector<AttributeSpec>& attributes) {
  std::string t = "<!-- attributes of " + label + " -->\n| attribute | units | description |\n|---|---|---|\n";
  for (const AttributeSpec& a : attributes)
    t += "| `" + std::string(a.name) + "` | " + (a.units[0] ? cell(a.units) : std::string("text")) + " | " +
         cell(a.description) + " |\n";
  return t + "<!-- end of attributes of " + label + " -->\n";
}

// The block of docs/artifacts.md from the opening marker to the closing one; empty if absent.
std::string documented_table(const std::string& text, const std::string& schema_name,
                             const std::string& kind = "datasets") {
  const std::string open = "<!-- " + kind + " of " + schema_name + " -->\n";
  const std::string close = "<!-- end of " + kind + " of " + schema_name + " -->\n";
  const auto start = text.find(open);
  const auto end = start == std::string::npos ? std::string::npos : text.find(close, start);
  return end == std::string::npos ? "" : text.substr(start, end + close.size() - start);
}

void expect_documented(const std::string& schema_name, const std::vector<DatasetSpec>& datasets) {
  const std::string expected = dataset_table(schema_name, datasets);
  EXPECT_EQ(documented_table(artifacts_md(), schema_name), expected)
      << "docs/artifacts.md's table of " << schema_name
      << " differs from the schema header; replace it with:\n" << expected;
}

void expect_attributes_documented(const std::string& label, const std::vector<AttributeSpec>& attributes) {
  const std::string expected = attribute_table(label, attributes);
  EXPECT_EQ(documented_table(artifacts_md(), label, "attributes"), expected)
      << "docs/artifacts.md's attribute table of " << label << " differs from the schema header; replace it with:\n"
      << expected;
}

}  // namespace

TEST(ArtifactReference, AggregateTablesMatchTheSchema) {
  expect_documented(aggregate_artifact::schema().name, aggregate_artifact::datasets());
  expect_attributes_documented(aggregate_artifact::schema().name, aggregate_artifact::attributes());
}

TEST(ArtifactReference, DemTablesMatchTheSchema) {
  expect_documented(dem_artifact::schema().name, dem_artifact::datasets());
  expect_documented(std::string(dem_artifact::schema().name) + " " + dem_artifact::kDiagnosticsGroup + "/",
                    dem_artifact::diagnostics_datasets());
  expect_attributes_documented(dem_artifact::schema().name, dem_artifact::attributes());
}

TEST(ArtifactReference, FlybyStateFileTablesMatchTheSchema) {
  expect_documented(dem_artifact::snapshot_schema().name, dem_artifact::snapshot_datasets());
  expect_attributes_documented(dem_artifact::snapshot_schema().name, dem_artifact::snapshot_attributes());
  expect_documented(dem_artifact::fragments_schema().name, dem_artifact::fragments_file_datasets());
  expect_attributes_documented(dem_artifact::fragments_schema().name, dem_artifact::fragments_file_attributes());
  expect_attributes_documented(dem_artifact::checkpoint_schema().name, dem_artifact::checkpoint_attributes());
  expect_attributes_documented(std::string(dem_artifact::checkpoint_schema().name) + " run/",
                               dem_artifact::checkpoint_run_attributes());
}

TEST(ArtifactReference, ThermalTableMatchesTheSchema) {
  expect_documented(thermal_artifact::schema().name, thermal_artifact::datasets());
  expect_attributes_documented(thermal_artifact::schema().name, thermal_artifact::attributes());
  expect_attributes_documented(std::string(thermal_artifact::schema().name) + " run groups",
                               thermal_artifact::run_attributes());
}

TEST(ArtifactReference, DriftTableMatchesTheSchema) {
  expect_documented(drift_artifact::schema().name, drift_artifact::datasets());
  expect_attributes_documented(drift_artifact::schema().name, drift_artifact::attributes());
}

TEST(ArtifactReference, OutgassingTableMatchesTheSchema) {
  expect_documented(outgassing_artifact::schema().name, outgassing_artifact::datasets());
  expect_attributes_documented(outgassing_artifact::schema().name, outgassing_artifact::attributes());
}

TEST(ArtifactReference, LightcurveTableMatchesTheSchema) {
  expect_documented(lightcurve_artifact::schema().name, lightcurve_artifact::datasets());
  expect_attributes_documented(lightcurve_artifact::schema().name, lightcurve_artifact::attributes());
}

// Every dataset a schema header lists is named once: a copied line would show twice.
TEST(ArtifactReference, EveryDatasetIsListedOnce) {
  for (const auto* list :
       {&aggregate_artifact::datasets(), &dem_artifact::datasets(), &dem_artifact::diagnostics_datasets(),
        &dem_artifact::snapshot_datasets(), &dem_artifact::fragments_file_datasets(), &thermal_artifact::datasets(),
        &drift_artifact::datasets(), &outgassing_artifact::datasets(), &lightcurve_artifact::datasets()})
    for (std::size_t i = 0; i < list->size(); ++i)
      for (std::size_t j = i + 1; j < list->size(); ++j) EXPECT_STRNE((*list)[i].name, (*list)[j].name);
  for (const auto* list : {&aggregate_artifact::attributes(), &dem_artifact::attributes(),
                           &dem_artifact::snapshot_attributes(), &dem_artifact::fragments_file_attributes(),
                           &dem_artifact::checkpoint_attributes(), &dem_artifact::checkpoint_run_attributes(),
                           &thermal_artifact::attributes(), &thermal_artifact::run_attributes(),
                           &outgassing_artifact::attributes(), &drift_artifact::attributes(),
                           &lightcurve_artifact::attributes()})
    for (std::size_t i = 0; i < list->size(); ++i)
      for (std::size_t j = i + 1; j < list->size(); ++j)
        EXPECT_STRNE((*list)[i].name, (*list)[j].name);
}
