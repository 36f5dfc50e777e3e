#pragma once
// An artifact's contract (docs/architecture.md, "Artifact schemas"): its schema name
// and version and its datasets, each named once with its unit, description and the
// values it may hold.
//
// The stage that writes an artifact owns its schema header,
// <module>/schema/<artifact>_artifact.hpp. Those headers are header-only and include
// nothing but core, so a stage that reads another stage's artifact includes that
// artifact's contract, never the other stage's code; the writer writes through the
// same specs, and the pipeline verifies a file against them. A dataset's name and unit
// are spelled in one place.
#include <cstdint>
#include <string>
#include <vector>

#include "core/artifact.hpp"

namespace tidalfrag {

// What a dataset's (or a numeric attribute's) values must be; the pipeline refuses a
// file that breaks it (`tidalfrag verify`, and before a stage reads its inputs).
// Every rule but `any` also bounds the magnitude to what can be squared and cubed:
// |v| <= 1e100, and v >= 1e-100 where it must be positive (core/schema.cpp).
// `positive_or_infinite`: positive, or +inf (a period of a body that does not turn).
enum class ValueRule { any, finite, positive, nonnegative, positive_or_infinite };

// One dataset of an artifact. `name` is the path in the file ("fragments/mass"), or,
// for the datasets of a repeated group (thermal.h5's runs), the path inside that group.
struct DatasetSpec {
  const char* name;
  const char* units;  // SI; "1" for pure numbers and counts
  const char* description;
  ValueRule rule = ValueRule::any;
};

struct AttributeSpec {
  const char* name;  // a root attribute
  const char* units;
  ValueRule rule = ValueRule::any;
};

struct ArtifactSchema {
  const char* name;  // "tidalfrag.dem": the root attribute schema_name
  int version = 1;   // schema_version
  // The datasets a reader may rely on: a file without one is damaged or hand-made.
  std::vector<DatasetSpec> required;
  // Datasets and root attributes whose values are checked (ValueRule) where present.
  std::vector<DatasetSpec> checked;
  std::vector<AttributeSpec> checked_attributes;
};

// Throws ArtifactWriteError naming the dataset and the first value that breaks the
// spec's rule: a NaN position or a zero mass is never written into an artifact, so a
// stage that went wrong fails (exit 1) instead of committing what no reader accepts.
void check_before_write(const DatasetSpec& d, const std::vector<double>& values);

// Writes through a spec: its name, unit and description, its values held to its rule.
inline void write(ArtifactWriter& out, const DatasetSpec& d, const std::vector<double>& values) {
  check_before_write(d, values);
  out.write(d.name, values, d.units, d.description);
}
inline void write(ArtifactWriter& out, const DatasetSpec& d, const std::vector<std::int64_t>& values) {
  out.write(d.name, values, d.units, d.description);
}
inline void write(ArtifactWriter& out, const DatasetSpec& d, const Matrix& values) {
  check_before_write(d, values.data);
  out.write_matrix(d.name, values, d.units, d.description);
}
inline void write(ArtifactWriter& out, const DatasetSpec& d, const std::vector<std::string>& values) {
  out.write_strings(d.name, values, d.description);
}

// A dataset's values, or none when the file lacks it (an optional column).
inline std::vector<double> read_if_present(const ArtifactReader& r, const DatasetSpec& d) {
  return r.has(d.name) ? r.read_doubles(d.name) : std::vector<double>{};
}

// The first required dataset of `schema` that `reader` lacks; empty when none.
std::string first_missing_dataset(const ArtifactReader& reader, const ArtifactSchema& schema);

// Throws ArtifactError naming the first value of `schema.checked` /
// `schema.checked_attributes` that breaks its rule ("the file is damaged ...").
void check_values(const ArtifactReader& reader, const ArtifactSchema& schema);

// The rule as words, for messages: "finite and > 0".
const char* describe(ValueRule rule);

}  // namespace tidalfrag
