#include "core/schema.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace tidalfrag {

namespace {

// Magnitudes a stage can square and cube without overflow or subnormal results: a
// checked value has |v| <= 1e100, and a positive one v >= 1e-100 (a mass of 5e-324, a
// radius of 1e-300 or 1e300, a position of 1e200 pass "finite and > 0" but give a zero
// volume, an infinite density or an overflowing square later).
constexpr double kLargestMagnitude = 1e100;
constexpr double kSmallestPositive = 1e-100;

bool holds(ValueRule rule, double v) {
  if (rule == ValueRule::any) return true;
  if (rule == ValueRule::positive_or_infinite)  // NaN fails, +inf holds
    return v >= kSmallestPositive && (v <= kLargestMagnitude || v == std::numeric_limits<double>::infinity());
  if (!std::isfinite(v) || std::abs(v) > kLargestMagnitude) return false;
  if (rule == ValueRule::positive) return v >= kSmallestPositive;
  if (rule == ValueRule::nonnegative) return v >= 0.0;
  return true;
}

std::string show(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

[[noreturn]] void refuse(const ArtifactReader& r, const std::string& what, const std::string& detail, ValueRule rule) {
  throw ArtifactError(r.path().string() + ": " + what + " " + detail + "; allowed: " + describe(rule) +
                      " (the file is damaged or was not written by tidalfrag; rebuild it with the stage that "
                      "writes it)");
}

}  // namespace

const char* describe(ValueRule rule) {
  switch (rule) {
    case ValueRule::any: return "any value";
    case ValueRule::finite: return "finite, |v| <= 1e100";
    case ValueRule::positive: return "1e-100 <= v <= 1e100";
    case ValueRule::nonnegative: return "0 <= v <= 1e100";
    case ValueRule::positive_or_infinite: return "1e-100 <= v <= 1e100, or +inf; not NaN";
  }
  return "";
}

std::string first_missing_dataset(const ArtifactReader& reader, const ArtifactSchema& schema) {
  for (const DatasetSpec& d : schema.required)
    if (!reader.has(d.name)) return d.name;
  return "";
}

void check_before_write(const DatasetSpec& d, const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!holds(d.rule, values[i]))
      throw ArtifactWriteError("refusing to write dataset '" + std::string(d.name) + "': element " +
                               std::to_string(i) + " is " + show(values[i]) + "; allowed: " + describe(d.rule) +
                               " (a stage computed a value its artifact's contract forbids; nothing is committed)");
}

namespace {

void check_attribute_spec(const AttributeSpec& a, bool numeric) {
  if (numeric == (a.units[0] == '\0'))
    throw std::logic_error(std::string("attribute spec '") + a.name + "': " +
                           (numeric ? "a number needs a unit (\"1\" for pure numbers)" : "a string has no unit"));
}

// A number through its spec: the spec fits a number, and the value its rule.
void check_attribute_value(const AttributeSpec& a, double value, const std::string& shown) {
  check_attribute_spec(a, true);
  if (!holds(a.rule, value))
    throw ArtifactWriteError("refusing to write attribute '" + std::string(a.name) + "': it is " + shown +
                             "; allowed: " + describe(a.rule) +
                             " (a stage computed a value its artifact's contract forbids; nothing is committed)");
}

}  // namespace

void write_attribute(ArtifactWriter& out, const AttributeSpec& a, double value, const std::string& object) {
  check_attribute_value(a, value, show(value));
  out.set_attribute(object, a.name, value, a.units);
}

void write_attribute(ArtifactWriter& out, const AttributeSpec& a, std::int64_t value, const std::string& object) {
  check_attribute_value(a, static_cast<double>(value), std::to_string(value));
  out.set_attribute(object, a.name, value, a.units);
}

void write_attribute(ArtifactWriter& out, const AttributeSpec& a, const std::string& value, const std::string& object) {
  check_attribute_spec(a, false);
  out.set_attribute(object, a.name, value);
}

namespace {

// The datasets with a value rule of one group ("particles/", "fragments/") hold one value (or
// row) per item: each has rank 1 or 2 (never a scalar) and all share their row count.
// A crafted file with a short or empty column would otherwise be indexed past its end
// by a reader that sizes its loops by another column.
void check_shapes(const ArtifactReader& r, const ArtifactSchema& schema) {
  std::map<std::string, std::pair<std::string, std::size_t>> rows;  // group -> first dataset, its rows
  std::vector<DatasetSpec> specs = schema.required;  // a snapshot's arrays are required, not checked
  specs.insert(specs.end(), schema.checked.begin(), schema.checked.end());
  for (const DatasetSpec& d : specs) {
    if (d.rule == ValueRule::any || !r.has(d.name)) continue;
    const std::vector<std::size_t> shape = r.shape(d.name);
    if (shape.empty() || shape.size() > 2)
      throw ArtifactError(r.path().string() + ": dataset '" + d.name + "' has rank " + std::to_string(shape.size()) +
                          "; expected one value or row per item (the file is damaged or was not written by tidalfrag)");
    const std::string name = d.name;
    const std::string group = name.substr(0, name.find_last_of('/') + 1);
    const auto [first, fresh] = rows.emplace(group, std::make_pair(name, shape[0]));
    if (!fresh && first->second.second != shape[0])
      throw ArtifactError(r.path().string() + ": dataset '" + name + "' has " + std::to_string(shape[0]) +
                          " rows but '" + first->second.first + "' has " + std::to_string(first->second.second) +
                          " (one row per item in both; the file is damaged or was not written by tidalfrag)");
  }
}

}  // namespace

void check_values(const ArtifactReader& r, const ArtifactSchema& schema) {
  check_shapes(r, schema);
  for (const DatasetSpec& d : schema.checked) {
    if (d.rule == ValueRule::any || !r.has(d.name)) continue;  // presence is first_missing_dataset's business
    const std::vector<double> values = r.read_doubles(d.name);
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!holds(d.rule, values[i]))
        refuse(r, "dataset '" + std::string(d.name) + "'", "element " + std::to_string(i) + " is " + show(values[i]),
               d.rule);
  }
  for (const AttributeSpec& a : schema.checked_attributes) {
    if (a.rule == ValueRule::any || !r.has_attribute("/", a.name)) continue;
    const double v = r.attribute_double("/", a.name);
    if (!holds(a.rule, v)) refuse(r, "attribute '" + std::string(a.name) + "'", "is " + show(v), a.rule);
  }
}

}  // namespace tidalfrag
