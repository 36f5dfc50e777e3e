#pragma once
// A scene file as a tree to copy and edit, for `tidalfrag sweep` (pipeline/sweep.cpp):
// the base scene is cloned per grid point, the swept keys set, and the result written
// as YAML. Reading a scene's values is ConfigNode's job (core/config.hpp); this only
// rewrites files. yaml-cpp stays inside core.
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace tidalfrag {

class SceneTree {
 public:
  // Parses a YAML file (ConfigError with the position on a syntax error).
  static SceneTree load_file(const std::string& path);

  SceneTree clone() const;  // a deep copy: editing it leaves this tree alone

  bool is_scalar() const;
  std::string scalar() const;  // the text of a scalar value ("6e8 m"); "" otherwise
  // The top-level scalar `key`, or `fallback` when absent.
  std::string scalar(const std::string& key, const std::string& fallback) const;

  // Sets a dotted key ("orbit.periastron_distance") to a copy of `value`, creating maps.
  void set(const std::string& dotted_key, const SceneTree& value);
  void set_scalar(const std::string& key, const std::string& value);

  // 1-based line and column of the value at a dotted key; {0, 0} when it is absent.
  std::pair<int, int> position_of(const std::string& dotted_key) const;

  // The entries of the top-level map `key` in file order (a sweep's `grid:`): each key,
  // its position, and its values (a list's elements, or the one value).
  struct Entry {
    std::string key;
    int line = 0, column = 0;
    std::vector<SceneTree> values;
  };
  // Empty when `key` is absent or not a map.
  std::vector<Entry> map_entries(const std::string& key) const;

  std::string dump() const;       // YAML text
  std::string flow_text() const;  // on one line, in flow style: "[0 m, 1 m]", "{period: 5 h}"

 private:
  struct Impl;
  explicit SceneTree(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

}  // namespace tidalfrag
