#include "pipeline/sweep.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "core/config.hpp"
#include "core/hash.hpp"
#include "core/number_format.hpp"
#include "core/safe_file.hpp"
#include "core/scene_tree.hpp"
#include "pipeline/plan.hpp"

namespace tidalfrag::pipeline {

namespace fs = std::filesystem;

namespace {

// Grid keys a point must not set: the sweep names each point and gives it its own folder.
const std::set<std::string>& reserved_grid_keys() {
  static const std::set<std::string> keys = {"name", "output_dir"};
  return keys;
}

constexpr long long kDefaultMaxPoints = 10000;
constexpr std::size_t kMaxPointNameLength = 200;  // the scene-name rule (core/scene.cpp)

std::string sanitize(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == '=' || c == '+'))
      c = '_';
  return s;
}

std::string short_hash(const std::string& text) { return content_hash(text).substr(0, 8); }

// A value readable in a name as it is, single spaces written as '_' ("3.5e8 m" ->
// "3.5e8_m"); anything else (quotes, commas, slashes, brackets) would lose characters.
bool plain_value(const std::string& text) {
  if (text.empty() || text.front() == ' ' || text.back() == ' ' || text.find("  ") != std::string::npos) return false;
  for (const char c : text)
    if (c != ' ' && sanitize(std::string(1, c)) != std::string(1, c)) return false;
  return true;
}

// How a value appears in a point's name: a plain value itself, else its characters
// made plain and a short hash of its YAML text ("list-7b0d14aa" for [0 m, 1 m]), so two
// values never give one name by losing characters. (A value that differs from another
// only by '_' against ' ' would: expand_sweep refuses that collision.)
std::string value_label(const SceneTree& v) {
  if (!v.is_scalar()) return "list-" + short_hash(v.dump());
  const std::string text = v.scalar();
  return plain_value(text) ? sanitize(text) : sanitize(text) + "-" + short_hash(text);
}

// "__<full key path>=<value label>" per axis; a name over the scene-name limit keeps
// the base name and a hash of the whole suffix instead.
std::string point_name(const std::string& base_name, const std::vector<SceneTree::Entry>& axes,
                       const std::vector<std::size_t>& index) {
  std::string suffix;
  for (std::size_t a = 0; a < axes.size(); ++a)
    suffix += "__" + sanitize(axes[a].key) + "=" + value_label(axes[a].values[index[a]]);
  const std::string name = sanitize(base_name) + suffix;
  if (name.size() <= kMaxPointNameLength) return name;
  return sanitize(base_name).substr(0, kMaxPointNameLength - 20) + "__point-" + short_hash(suffix);
}

// The grid's keys and lists, refused before anything is written: a reserved key, an
// empty list, more points than `max_points` (the budget of a sweep, like a stage's).
void check_grid(const ConfigNode& sweep, const std::vector<SceneTree::Entry>& axes, long long max_points) {
  const std::string& file = sweep.file();
  double points = 1;
  std::string sizes;
  for (const auto& axis : axes) {
    if (reserved_grid_keys().count(axis.key))
      throw ConfigError(file, axis.line, axis.column, "grid." + axis.key,
                        "cannot be swept: the sweep names each point and writes it under <output_dir>/<point name>");
    if (axis.values.empty())
      throw ConfigError(file, axis.line, axis.column, "grid." + axis.key, "an empty list; give at least one value");
    points *= static_cast<double>(axis.values.size());
    sizes += (sizes.empty() ? "" : " x ") + std::to_string(axis.values.size());
  }
  if (points > static_cast<double>(max_points)) {
    const auto [line, column] = SceneTree::load_file(file).position_of("grid");
    throw ConfigError(file, line, column, "grid",
                      "the grid has " + readable_number(points, 6) + " points (" + sizes + "), above the budget of " +
                          std::to_string(max_points) + " (max_points, at most 1e7); shrink the grid or raise max_points");
  }
}

// The grid's points in the order written (the first key varies fastest); check_grid
// has bounded their number.
std::vector<std::vector<std::size_t>> grid_indices(const std::vector<SceneTree::Entry>& axes) {
  std::vector<std::vector<std::size_t>> out;
  std::vector<std::size_t> index(axes.size(), 0);
  while (true) {
    out.push_back(index);
    std::size_t a = 0;
    while (a < axes.size() && ++index[a] == axes[a].values.size()) index[a++] = 0;
    if (a == axes.size()) return out;
  }
}

// A sweep's base is a scene that names its stages: not another sweep (bases do not
// nest), and not a scene without `stages` (every point would fail the same way).
void check_base_is_a_scene(const ConfigNode& sweep, const std::string& base_rel, const SceneTree& base_scene,
                           const std::string& base_file) {
  const auto present = [&](const std::string& key) { return base_scene.position_of(key).first > 0; };
  if (present("grid") || present("base"))
    sweep.fail("base", "'" + base_rel + "' is a sweep file (base, grid), not a scene; give the scene it sweeps "
                       "(sweeps do not nest: put every axis in one grid)");
  if (!present("stages")) {
    const auto [line, column] = present("name") ? base_scene.position_of("name") : std::pair<int, int>{1, 1};
    throw ConfigError(base_file, line, column, "stages",
                      "is required: the base scene of sweep " + sweep.file() + " must name the stages its points run");
  }
}

}  // namespace

std::vector<SweepPoint> expand_sweep(const std::string& sweep_file, const fs::path& scenes_dir) {
  ConfigNode sweep = ConfigNode::load_file(sweep_file);
  const std::string base_rel = sweep.string("base");
  fs::path base = fs::path(sweep_file).parent_path() / base_rel;
  if (!fs::exists(base)) base = base_rel;  // also accept paths relative to the working directory
  if (!fs::exists(base)) sweep.fail("base", "scene '" + base_rel + "' does not exist");
  const std::string output_dir = sweep.string("output_dir", "out/" + fs::path(sweep_file).stem().string());
  const long long max_points = sweep.integer("max_points", kDefaultMaxPoints, 1, 10000000);
  const std::vector<SceneTree::Entry> axes = SceneTree::load_file(sweep_file).map_entries("grid");
  sweep.mark_used("grid");
  sweep.check_all_used();
  if (axes.empty()) sweep.fail("grid", "must map key paths to lists of values");
  check_grid(sweep, axes, max_points);

  const SceneTree base_scene = SceneTree::load_file(base.string());
  check_base_is_a_scene(sweep, base_rel, base_scene, base.string());
  const std::string base_name = base_scene.scalar("name", base.stem().string());
  const fs::path scenes = scenes_dir.empty() ? fs::path(output_dir) / "scenes" : scenes_dir;

  // Every point's name first: a collision is refused before any scene is written.
  const std::vector<std::vector<std::size_t>> grid = grid_indices(axes);
  std::vector<std::string> names;
  std::map<std::string, std::size_t> named;  // point name -> its position in `grid`
  for (std::size_t k = 0; k < grid.size(); ++k) {
    names.push_back(point_name(base_name, axes, grid[k]));
    // Unique by construction but for '_' against ' '; checked, so no point replaces another.
    if (auto [other, fresh] = named.emplace(names.back(), k); !fresh) {
      std::size_t a = 0;
      while (a + 1 < axes.size() && grid[other->second][a] == grid[k][a]) ++a;
      throw ConfigError(sweep_file, axes[a].line, axes[a].column, "grid." + axes[a].key,
                        "two points would both be named " + names.back() + "; give values that differ in more "
                        "than '_' against ' '");
    }
  }
  fs::create_directories(scenes);
  std::vector<SweepPoint> points;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    SweepPoint p;
    p.name = names[k];
    SceneTree scene = base_scene.clone();
    for (std::size_t a = 0; a < axes.size(); ++a) scene.set(axes[a].key, axes[a].values[grid[k][a]]);
    scene.set_scalar("name", p.name);
    p.output_dir = fs::path(output_dir) / p.name;
    scene.set_scalar("output_dir", p.output_dir.string());
    p.scene_file = (scenes / (p.name + ".yaml")).string();
    // Atomically, through a fresh exclusive temporary: never through a planted link.
    replace_file_atomically(p.scene_file,
                            "# generated by tidalfrag sweep from " + sweep_file + "\n" + scene.dump() + "\n");
    p.sweep_file = sweep_file;
    p.base_file = base.string();
    for (std::size_t a = 0; a < axes.size(); ++a) {
      p.axis_positions[axes[a].key] = {axes[a].line, axes[a].column};
      const SceneTree& value = axes[a].values[grid[k][a]];
      p.axis_values.emplace_back(axes[a].key, value.is_scalar() ? value.scalar() : value.flow_text());
    }
    points.push_back(p);
  }
  return points;
}

bool is_sweep_file(const std::string& file) {
  const ConfigNode node = ConfigNode::load_file(file);
  return node.has("grid") && node.has("base") && !node.has("stages");
}

Plan load_sweep_point(const SweepPoint& p) {
  try {
    return load_plan(p.scene_file);
  } catch (const ConfigError& e) {
    // Reported against what the user wrote: the grid key of the sweep file when the
    // faulty key is swept, the base scene otherwise; not the generated file.
    const std::string what = e.what();
    const std::string marker = "key '" + e.key_path() + "': ";
    const auto at = what.find(marker);
    const std::string message = at == std::string::npos ? what : what.substr(at + marker.size());
    auto axis = p.axis_positions.find(e.key_path());
    if (axis != p.axis_positions.end())
      throw ConfigError(p.sweep_file, axis->second.first, axis->second.second, "grid." + e.key_path(),
                        "point " + p.name + ": " + message);
    const auto [line, column] = SceneTree::load_file(p.base_file).position_of(e.key_path());
    throw ConfigError(p.base_file, line, column, e.key_path(),
                      message + " (base scene of sweep " + p.sweep_file + ", point " + p.name + ")");
  }
}

void check_sweep_points(const std::vector<SweepPoint>& points) {
  for (const auto& point : points) load_sweep_point(point);
}

}  // namespace tidalfrag::pipeline
