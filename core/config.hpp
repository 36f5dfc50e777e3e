#pragma once
// Validated reading of YAML scene files. Every value is read through a ConfigNode
// that knows its file, line, column and key path, converts units, checks ranges,
// records the resolved (SI, defaults filled in) value for provenance, and reports
// unknown keys with a did-you-mean.
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/choice.hpp"
#include "core/effect_set.hpp"
#include "core/units.hpp"

namespace YAML {
class Node;  // yaml-cpp stays inside core/config.cpp and core/scene_tree.cpp
}

namespace tidalfrag {

// A scene error: "file:line:col: key 'a.b': message". A value given with `--set` is
// reported as "--set a.b=VALUE: key 'a.b': message" (file "--set ...", no line).
class ConfigError : public InputError {
 public:
  ConfigError(const std::string& file, int line, int column, const std::string& key_path,
              const std::string& message);
  // The message, then the offending line of the file with a caret under the column
  // (when the file and line are known and readable).
  std::string report() const override;
  // The same error at `key_path`'s position in the file when it was raised without
  // one (by a stage, after loading); itself when the position is known or not found.
  ConfigError located() const;
  const std::string& file() const { return file_; }
  int line() const { return line_; }      // 1-based; 0 when unknown
  int column() const { return column_; }  // 1-based; 0 when unknown
  const std::string& key_path() const { return key_path_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_path_;
  std::string message_;
};

// Allowed interval for a numeric value.
struct Range {
  double lo = -1e308;
  double hi = 1e308;
  bool lo_inclusive = true;
  bool hi_inclusive = true;

  static Range any() { return {}; }
  static Range positive() { return {0.0, 1e308, false, true}; }
  static Range nonnegative() { return {0.0, 1e308, true, true}; }
  static Range closed(double a, double b) { return {a, b, true, true}; }
  static Range half_open(double a, double b) { return {a, b, true, false}; }  // [a, b)
  static Range open(double a, double b) { return {a, b, false, false}; }
  static Range at_least(double a) { return {a, 1e308, true, true}; }
  static Range above(double a) { return {a, 1e308, false, true}; }
  bool contains(double v) const;
  std::string to_string() const;
};

// The largest scene file read (a scene is a few kB; the fuzz corpus stays far below).
inline constexpr std::size_t kMaxSceneBytes = 4u << 20;

class ConfigNode {
 public:
  // Loads a YAML file; parse errors become ConfigError with the position.
  static ConfigNode load_file(const std::string& path);
  static ConfigNode load_string(const std::string& text, const std::string& name = "<string>");

  const std::string& file() const;
  const std::string& path() const { return path_; }  // e.g. "thermal.grid"
  bool defined() const;                              // false for an absent section
  bool has(const std::string& key) const;

  // Typed getters. A missing key takes `fallback`; with no fallback it is an error.
  double quantity(const std::string& key, const Dimension& dimension,
                  std::optional<double> fallback = std::nullopt, Range range = Range::any());
  std::vector<double> quantity_list(const std::string& key, const Dimension& dimension,
                                    std::optional<std::vector<double>> fallback = std::nullopt,
                                    Range range = Range::any());
  long long integer(const std::string& key, std::optional<long long> fallback = std::nullopt,
                    long long min = -(1LL << 62), long long max = (1LL << 62));
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt);
  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt,
                     const std::vector<std::string>& allowed = {});
  std::vector<std::string> string_list(const std::string& key,
                                       std::optional<std::vector<std::string>> fallback = std::nullopt,
                                       const std::vector<std::string>& allowed = {});

  // A typed choice (core/choice.hpp): the value must be one of ChoiceTable<E>'s names.
  template <class E>
  E choice(const std::string& key, std::optional<E> fallback = std::nullopt) {
    const std::optional<std::string> fallback_name =
        fallback ? std::optional<std::string>(choice_name(*fallback)) : std::nullopt;
    return choice_from_name<E>(string(key, fallback_name, choice_names<E>()));
  }
  // The same with only `allowed` (in that order) accepted here, e.g. a choice some of
  // whose values apply only with another key's value.
  template <class E>
  E choice(const std::string& key, std::optional<E> fallback, const std::vector<E>& allowed) {
    const std::optional<std::string> fallback_name =
        fallback ? std::optional<std::string>(choice_name(*fallback)) : std::nullopt;
    std::vector<std::string> names;
    for (const E value : allowed) names.push_back(choice_name(value));
    return choice_from_name<E>(string(key, fallback_name, names));
  }

  // A stage's effects (core/effect_set.hpp): a name or a list of names of ChoiceTable<E>,
  // each one of `allowed` and given once. The resolved scene records the list as written
  // (`fallback` in table order when the key is absent); the errors are string_list's,
  // and "listed twice" for a repeated name.
  template <class E>
  EffectSet<E> effect_list(const std::string& key, const EffectSet<E>& fallback,
                           const EffectSet<E>& allowed = EffectSet<E>::all()) {
    const std::vector<std::string> names = string_list(key, fallback.names(), allowed.names());
    EffectSet<E> out;
    for (const auto& name : names) {
      if (allowed.empty()) fail(key, "\"" + name + "\" is not known here; no effects are allowed");
      const E value = choice_from_name<E>(name);
      if (out.has(value)) fail(key, "\"" + name + "\" is listed twice");
      out.add(value);
    }
    return out;
  }

  // A nested map. An absent key gives an undefined node whose getters all take
  // their fallbacks (so a missing optional section means "all defaults").
  ConfigNode child(const std::string& key);
  // Elements of a sequence of maps (e.g. ISM phases).
  std::vector<ConfigNode> child_list(const std::string& key);

  // Replaces (or adds) the value at a dotted key path, e.g. "aggregate.count" = "2000",
  // before anything is read: command-line overrides. The value is parsed as YAML.
  void apply_override(const std::string& dotted_key, const std::string& value);
  // Removes the key (or section) at a dotted key path before anything is read
  // (--unset), e.g. "flyby.convergence" when --set makes end_time a fixed time. A key
  // the scene does not hold is an error.
  void remove_key(const std::string& dotted_key);

  // Marks a key as read without reading it (for keys handled elsewhere).
  void mark_used(const std::string& key);

  // Throws for any key of this node or its children that no getter read.
  void check_all_used() const;

  // Error at `key` of this node (or the node itself for an empty key).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  // The resolved values read so far (SI numbers, defaults filled in), as YAML text
  // (17 significant digits; keys in the order they were read).
  std::string resolved_yaml() const;
  // The same for the top-level sections `sections` only (absent ones skipped), less the
  // dotted keys `dropped` ("flyby.checkpoint"): the text a stage's cache key is taken over.
  std::string resolved_sections_yaml(const std::vector<std::string>& sections,
                                     const std::vector<std::string>& dropped) const;

 private:
  struct State;
  ConfigNode(std::shared_ptr<State> state, YAML::Node node, YAML::Node resolved, std::string path);
  YAML::Node lookup(const std::string& key) const;
  void record(const std::string& key, const YAML::Node& value);
  void reject_empty(const YAML::Node& value, const std::string& key) const;
  std::string key_path(const std::string& key) const;
  ConfigError error_at(const std::string& path, int line, int column, const std::string& message) const;
  // `key` is required and absent: the error, at a present key that looks like its typo.
  [[noreturn]] void fail_required(const std::string& key, const std::string& what) const;

  struct Nodes;                   // the YAML node and its resolved twin (core/config.cpp)
  std::shared_ptr<State> state_;  // file name, used-key bookkeeping
  std::shared_ptr<Nodes> nodes_;
  std::string path_;
};

// The section `key` of `node` that configures the effect of the same name (a scene
// switches on only the effects it needs): the child (absent keys take their
// defaults) when `effect_on`; nothing when off, and a ConfigError when the section is
// given while its effect is off ("add it to <effects_key> or remove the section").
std::optional<ConfigNode> effect_section(ConfigNode& node, const std::string& key, bool effect_on,
                                         const std::string& effects_key);
// The same for the section named after `effect`, on when `effects` has it.
template <class E>
std::optional<ConfigNode> effect_section(ConfigNode& node, E effect, const EffectSet<E>& effects,
                                         const std::string& effects_key) {
  return effect_section(node, choice_name(effect), effects.has(effect), effects_key);
}

// "flyby.material.preset" -> {"flyby", "material", "preset"} (empty parts kept).
std::vector<std::string> split_key_path(const std::string& dotted_key);

// Closest candidate by edit distance, empty when none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace tidalfrag
