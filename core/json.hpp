#pragma once
// A JSON value built in code and printed: what `tidalfrag info --json` and the run's
// summary.json are made of. Writing only; numbers print in their shortest exact form
// (core/number_format.hpp), NaN and infinities as null (JSON has neither).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace tidalfrag {

class Json {
 public:
  Json() = default;  // null
  Json(std::nullptr_t) {}
  Json(bool b) : kind_(Kind::boolean), boolean_(b) {}
  Json(double v) : kind_(Kind::number), number_(v) {}
  Json(int v) : Json(static_cast<double>(v)) {}
  Json(std::int64_t v) : kind_(Kind::integer), integer_(v) {}
  Json(std::size_t v) : Json(static_cast<std::int64_t>(v)) {}
  Json(std::string s) : kind_(Kind::string), string_(std::move(s)) {}
  Json(const char* s) : Json(std::string(s)) {}
  Json(const std::vector<double>& values);
  Json(const std::vector<std::string>& values);

  static Json array();
  static Json object();

  // Arrays: append. Objects: insert or replace a key (keys keep their first order).
  Json& push_back(Json value);
  Json& operator[](const std::string& key);

  bool is_null() const { return kind_ == Kind::null; }
  // Two-space indented text; `indent` < 0 prints on one line.
  std::string dump(int indent = 2) const;

 private:
  enum class Kind { null, boolean, number, integer, string, array, object };
  void write(std::string& out, int indent, int depth) const;
  Kind kind_ = Kind::null;
  bool boolean_ = false;
  double number_ = 0.0;
  std::int64_t integer_ = 0;
  std::string string_;
  std::vector<Json> items_;                             // array
  std::vector<std::pair<std::string, Json>> members_;  // object, in insertion order
};

// The JSON text of a string, quotes included.
std::string json_quote(const std::string& s);

}  // namespace tidalfrag
