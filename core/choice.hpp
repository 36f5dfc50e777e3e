#pragma once
// Typed scene choices: an enum class with one name table, read with
// ConfigNode::choice<E>() (core/config.hpp), written back with choice_name(). The table
// is the only place a choice's spelling lives:
//
//   enum class SizeLaw { differential, cumulative };
//   template <> struct ChoiceTable<SizeLaw> {
//     static constexpr std::pair<SizeLaw, const char*> entries[] = {
//         {SizeLaw::differential, "differential"}, {SizeLaw::cumulative, "cumulative"}};
//   };
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tidalfrag {

// Specialised next to each enum with `static constexpr std::pair<E, const char*> entries[]`.
template <class E>
struct ChoiceTable;

// The names, in table order.
template <class E>
std::vector<std::string> choice_names() {
  std::vector<std::string> names;
  for (const auto& [value, name] : ChoiceTable<E>::entries) names.emplace_back(name);
  return names;
}

template <class E>
std::string choice_name(E value) {
  for (const auto& [v, name] : ChoiceTable<E>::entries)
    if (v == value) return name;
  return "?";
}

// The value of `name`; std::invalid_argument naming the allowed names otherwise.
template <class E>
E choice_from_name(const std::string& name) {
  for (const auto& [value, n] : ChoiceTable<E>::entries)
    if (name == n) return value;
  std::string allowed;
  for (const auto& n : choice_names<E>()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown choice '" + name + "'; allowed: " + allowed);
}

}  // namespace tidalfrag
