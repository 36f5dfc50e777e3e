#include "core/json.hpp"

#include <cmath>
#include <cstdio>

#include "core/number_format.hpp"

namespace tidalfrag {

Json::Json(const std::vector<double>& values) : kind_(Kind::array) {
  for (double v : values) items_.emplace_back(v);
}

Json::Json(const std::vector<std::string>& values) : kind_(Kind::array) {
  for (const auto& v : values) items_.emplace_back(v);
}

Json Json::array() {
  Json j;
  j.kind_ = Kind::array;
  return j;
}

Json Json::object() {
  Json j;
  j.kind_ = Kind::object;
  return j;
}

Json& Json::push_back(Json value) {
  if (kind_ == Kind::null) kind_ = Kind::array;
  items_.push_back(std::move(value));
  return items_.back();
}

Json& Json::operator[](const std::string& key) {
  if (kind_ == Kind::null) kind_ = Kind::object;
  for (auto& [k, v] : members_)
    if (k == key) return v;
  members_.emplace_back(key, Json());
  return members_.back().second;
}

std::string json_quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);  // UTF-8 passes through
        }
    }
  }
  return out + "\"";
}

std::string Json::dump(int indent) const {
  std::string out;
  write(out, indent, 0);
  return out;
}

void Json::write(std::string& out, int indent, int depth) const {
  const auto newline = [&](int d) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(indent * d), ' ');
  };
  switch (kind_) {
    case Kind::null: out += "null"; return;
    case Kind::boolean: out += boolean_ ? "true" : "false"; return;
    case Kind::number: out += std::isfinite(number_) ? shortest_number(number_) : "null"; return;
    case Kind::integer: out += std::to_string(integer_); return;
    case Kind::string: out += json_quote(string_); return;
    case Kind::array: {
      if (items_.empty()) {
        out += "[]";
        return;
      }
      // Short arrays of numbers stay on one line: a shape, a spin vector.
      bool flat = items_.size() <= 8;
      for (const auto& i : items_) flat = flat && (i.kind_ == Kind::number || i.kind_ == Kind::integer);
      out += '[';
      for (std::size_t k = 0; k < items_.size(); ++k) {
        if (k) out += flat || indent < 0 ? ", " : ",";
        if (!flat) newline(depth + 1);
        items_[k].write(out, indent, depth + 1);
      }
      if (!flat) newline(depth);
      out += ']';
      return;
    }
    case Kind::object: {
      if (members_.empty()) {
        out += "{}";
        return;
      }
      out += '{';
      for (std::size_t k = 0; k < members_.size(); ++k) {
        if (k) out += indent < 0 ? ", " : ",";
        newline(depth + 1);
        out += json_quote(members_[k].first) + ": ";
        members_[k].second.write(out, indent, depth + 1);
      }
      newline(depth);
      out += '}';
      return;
    }
  }
}

}  // namespace tidalfrag
