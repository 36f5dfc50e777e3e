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
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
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

// One attribute (a root one unless written on a group), named once with its unit
// ("" for a string attribute) and description; numbers are held to `rule` on write and,
// when listed in ArtifactSchema::checked_attributes, on read.
struct AttributeSpec {
  const char* name;
  const char* units;
  const char* description;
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

// Writes through a spec at another path: the datasets of a repeated group (thermal.h5's
// runs, "formation/run_000/" + spec.name) share one spec.
inline void write_at(ArtifactWriter& out, const std::string& path, const DatasetSpec& d,
                     const std::vector<double>& values) {
  check_before_write(d, values);
  out.write(path, values, d.units, d.description);
}
inline void write_at(ArtifactWriter& out, const std::string& path, const DatasetSpec& d,
                     const std::vector<std::int64_t>& values) {
  out.write(path, values, d.units, d.description);
}
inline void write_at(ArtifactWriter& out, const std::string& path, const DatasetSpec& d, const Matrix& values) {
  check_before_write(d, values.data);
  out.write_matrix(path, values, d.units, d.description);
}
inline void write_at(ArtifactWriter& out, const std::string& path, const DatasetSpec& d,
                     const std::vector<std::string>& values) {
  out.write_strings(path, values, d.description);
}
inline void write_scalar_at(ArtifactWriter& out, const std::string& path, const DatasetSpec& d, double value) {
  check_before_write(d, {value});
  out.write_scalar(path, value, d.units, d.description);
}

// Writes through a spec: its name, unit and description, its values held to its rule.
inline void write(ArtifactWriter& out, const DatasetSpec& d, const std::vector<double>& values) {
  write_at(out, d.name, d, values);
}
inline void write(ArtifactWriter& out, const DatasetSpec& d, const std::vector<std::int64_t>& values) {
  write_at(out, d.name, d, values);
}
inline void write(ArtifactWriter& out, const DatasetSpec& d, const Matrix& values) { write_at(out, d.name, d, values); }
inline void write(ArtifactWriter& out, const DatasetSpec& d, const std::vector<std::string>& values) {
  write_at(out, d.name, d, values);
}
// Writes an attribute through its spec on `object` (the root by default): a number with
// its unit, held to the spec's rule (ArtifactWriteError otherwise); a string when the
// spec has no unit. A number through a unitless spec, or a string through one with a
// unit, is a programming error (std::logic_error).
void write_attribute(ArtifactWriter& out, const AttributeSpec& a, double value, const std::string& object = "/");
void write_attribute(ArtifactWriter& out, const AttributeSpec& a, std::int64_t value, const std::string& object = "/");
void write_attribute(ArtifactWriter& out, const AttributeSpec& a, const std::string& value,
                     const std::string& object = "/");

// A one-element dataset read back with ArtifactReader::read_scalar.
inline void write_scalar(ArtifactWriter& out, const DatasetSpec& d, double value) {
  write_scalar_at(out, d.name, d, value);
}

namespace detail {

// The values of one column over `rows`, as the type write() takes for it.
template <class Row, class Accessor>
auto column_values(const std::vector<Row>& rows, const Accessor& get) {
  using Value = std::decay_t<std::invoke_result_t<const Accessor&, const Row&>>;
  if constexpr (std::is_same_v<Value, std::vector<double>>) {
    Matrix m;
    m.rows = rows.size();
    m.cols = rows.empty() ? 0 : std::invoke(get, rows.front()).size();
    m.data.reserve(m.rows * m.cols);
    for (const Row& r : rows) {
      const std::vector<double> v = std::invoke(get, r);
      if (v.size() != m.cols) throw std::logic_error("write_rows: rows of a matrix column differ in width");
      m.data.insert(m.data.end(), v.begin(), v.end());
    }
    return m;
  } else if constexpr (std::is_same_v<Value, std::string>) {
    std::vector<std::string> out;
    for (const Row& r : rows) out.push_back(std::invoke(get, r));
    return out;
  } else if constexpr (std::is_integral_v<Value>) {  // bool included: 0/1
    std::vector<std::int64_t> out;
    for (const Row& r : rows) out.push_back(static_cast<std::int64_t>(std::invoke(get, r)));
    return out;
  } else {
    static_assert(std::is_floating_point_v<Value>, "a column holds numbers, strings or matrix rows");
    std::vector<double> out;
    for (const Row& r : rows) out.push_back(static_cast<double>(std::invoke(get, r)));
    return out;
  }
}

}  // namespace detail

// A table with one row per body (or per anything): each column is a dataset spec and the
// accessor that reads its value from a row, so a stage keeps its results as rows and
// names each dataset once, in its schema header:
//
//   const std::vector<Column<BodyRow>> columns = {
//       {outgassing_artifact::mass, [](const BodyRow& b) { return b.result.mass; }}, ...};
//   write_rows(out, rows, columns);
//
// An accessor returns a floating-point number (a 1-D double dataset), an integer or a
// bool (1-D int64, true as 1), a std::string (strings) or a std::vector<double> (one row
// of an n_rows x width matrix; every row must have the same width).
template <class Row>
class Column {
 public:
  template <class Accessor>
  Column(const DatasetSpec& spec, Accessor accessor)
      : spec_(spec),
        write_([accessor](ArtifactWriter& out, const std::string& path, const DatasetSpec& d,
                          const std::vector<Row>& rows) { write_at(out, path, d, detail::column_values(rows, accessor)); }) {}

  const DatasetSpec& spec() const { return spec_; }
  // The column over `rows` at `path` (spec().name, or inside a repeated group).
  void write_column(ArtifactWriter& out, const std::string& path, const std::vector<Row>& rows) const {
    write_(out, path, spec_, rows);
  }

 private:
  DatasetSpec spec_;
  std::function<void(ArtifactWriter&, const std::string&, const DatasetSpec&, const std::vector<Row>&)> write_;
};

// Writes every column of `columns` over `rows`, in the columns' order; inside `group`
// ("formation/run_000") when one is given, else at the specs' names.
template <class Row>
void write_rows(ArtifactWriter& out, const std::vector<Row>& rows, const std::vector<Column<Row>>& columns,
                const std::string& group = "") {
  for (const Column<Row>& c : columns)
    c.write_column(out, group.empty() ? std::string(c.spec().name) : group + "/" + c.spec().name, rows);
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
