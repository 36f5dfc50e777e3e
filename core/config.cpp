#include "core/config.hpp"

#include "core/number_format.hpp"
#include "core/yaml_path.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace tidalfrag {

namespace {

std::string format_location(const std::string& file, int line, int column) {
  std::ostringstream out;
  out << printable(file);  // a --set text or a file name may hold a newline
  if (line > 0) {
    out << ':' << line;
    if (column > 0) out << ':' << column;
  }
  return out.str();
}

// " m", " kg/m^3", or nothing for a pure number (not " 1").
std::string unit_suffix(const Dimension& d) {
  return d == dim::dimensionless ? std::string() : " " + d.si_unit();
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// yaml-cpp keeps every pair of a map and looks up the first: a repeated key (`seed: 5`
// then `seed: 99`, or a second `orbit:` section) would be silently ignored. An alias
// may refer to a map or list that contains it (`star: &s {mass: 0.5 M_sun, self: *s}`,
// `a: &a [*a]`): the tree is then infinite, and any walk of it (this one, the sweep's
// clone, the resolved scene's dump) would run out of memory. So the walk keeps the
// chain of containers above each node, refuses a node that is one of them, and is
// bounded in depth and in the values it visits (aliases can make a finite tree look
// exponentially large), never building a path longer than kMaxNesting keys.
class SceneTreeCheck {
 public:
  explicit SceneTreeCheck(const std::string& file) : file_(file) {}

  void walk(const YAML::Node& node, const std::string& path, const YAML::Mark& mark) {
    if (++visited_ > kMaxValues)
      throw ConfigError(file_, 0, 0, "", "the scene holds over " + std::to_string(kMaxValues) +
                                             " values (aliases that expand without end?)");
    if (node.IsScalar()) return check_scalar(node, path, mark);
    if (!node.IsMap() && !node.IsSequence()) return;
    for (const YAML::Node& above : containers_)
      if (above.is(node))
        fail(path, mark, "an alias refers to a map or list that contains it (an endless cycle); "
                         "write the values out instead");
    if (containers_.size() >= kMaxNesting)
      fail(path, mark, "maps and lists nest deeper than " + std::to_string(kMaxNesting) + " levels");
    containers_.push_back(node);
    if (node.IsMap()) walk_map(node, path);
    else walk_sequence(node, path);
    containers_.pop_back();
  }

 private:
  static constexpr std::size_t kMaxValues = 200000;
  static constexpr std::size_t kMaxNesting = 64;

  [[noreturn]] void fail(const std::string& path, const YAML::Mark& mark, const std::string& message) const {
    throw ConfigError(file_, mark.is_null() ? 0 : mark.line + 1, mark.is_null() ? 0 : mark.column + 1, path, message);
  }

  // A NUL inside a value ("0.5 M_sun\0junk" through a YAML escape) would cut the text
  // every C-string reader sees: the unit parser would read "0.5 M_sun" and drop the rest.
  void check_scalar(const YAML::Node& node, const std::string& path, const YAML::Mark& mark) const {
    if (node.Scalar().find('\0') != std::string::npos)
      fail(path, mark, "the value holds a NUL character; remove it");
  }

  void walk_map(const YAML::Node& node, const std::string& path) {
    std::map<std::string, YAML::Mark> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
      const std::string key_path = path.empty() ? key : path + "." + key;
      const YAML::Mark key_mark = it->first.Mark();
      if (key.find('\0') != std::string::npos) fail(key_path, key_mark, "the key holds a NUL character");
      auto [first, inserted] = seen.emplace(key, key_mark);
      if (!inserted)
        fail(key_path, key_mark, "duplicate key (first given on line " + std::to_string(first->second.line + 1) +
                                     "); give each key once");
      walk(it->second, key_path, key_mark);
    }
  }

  void walk_sequence(const YAML::Node& node, const std::string& path) {
    std::size_t i = 0;
    for (auto it = node.begin(); it != node.end(); ++it, ++i)
      walk(*it, path + "[" + std::to_string(i) + "]", it->Mark());
  }

  const std::string& file_;
  std::size_t visited_ = 0;
  std::vector<YAML::Node> containers_;
};

// One YAML document, held to the scene rules: a second document ('---', or a '...'
// and more after it) is refused, then the tree is checked (SceneTreeCheck). Every
// YAML text the program reads (a scene file, a --set value) goes through here.
YAML::Node load_one_document(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    std::vector<YAML::Node> documents = YAML::LoadAll(text);
    if (documents.size() > 1) {
      const YAML::Mark mark = documents[1].Mark();
      throw ConfigError(name, mark.is_null() ? 0 : mark.line + 1, mark.is_null() ? 0 : mark.column + 1, "",
                        "a second YAML document ('---'); a scene is one document (split it into two files)");
    }
    if (!documents.empty()) root = documents[0];
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
  SceneTreeCheck(name).walk(root, "", root.Mark());
  return root;
}

}  // namespace

ConfigError::ConfigError(const std::string& file, int line, int column,
                         const std::string& key_path, const std::string& message)
    : InputError(format_location(file, line, column) + (key_path.empty() ? "" : ": key '" + printable(key_path) + "'") +
                 ": " + message),
      file_(file),
      line_(line),
      column_(column),
      key_path_(key_path),
      message_(message) {}

namespace {
// Line `line` (1-based) of a scene file, read no further than kMaxSceneBytes; empty
// when the file or the line cannot be read.
std::string line_of_file(const std::string& file, int line) {
  std::error_code ec;
  if (line <= 0 || !std::filesystem::is_regular_file(file, ec)) return "";
  std::ifstream in(file);
  std::string text;
  std::size_t read = 0;
  for (int i = 1; std::getline(in, text); ++i) {
    read += text.size() + 1;
    if (read > kMaxSceneBytes) return "";
    if (i == line) return text;
  }
  return "";
}

// The position of a dotted key path ("flyby.snapshots.times") in a scene file: the
// key's own mark, (0, 0) when the file, a map on the way or the key is missing.
std::pair<int, int> key_position(const std::string& file, const std::string& key_path) {
  try {
    ConfigNode::load_file(file);  // the same checks (regular file, size) as any scene read
    YAML::Node node = YAML::LoadFile(file);
    const std::vector<std::string> parts = split_key_path(key_path);
    for (std::size_t k = 0; k < parts.size(); ++k) {
      if (!node.IsMap()) return {0, 0};
      YAML::Node next;
      YAML::Mark mark;
      bool found = false;
      for (auto it = node.begin(); it != node.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == parts[k]) {
          next = it->second;
          mark = it->first.Mark();
          found = true;
          break;
        }
      if (!found) return {0, 0};
      if (k + 1 == parts.size()) return {mark.line + 1, mark.column + 1};
      node = next;
    }
    return {0, 0};
  } catch (const std::exception&) {
    return {0, 0};
  }
}
}  // namespace

std::string ConfigError::report() const {
  std::string out = what();
  const std::string text = line_of_file(file_, line_);
  if (text.empty()) return out;
  const std::string number = std::to_string(line_);
  out += "\n  " + number + " | " + text + "\n  " + std::string(number.size(), ' ') + " | ";
  if (column_ > 0) {
    // Tabs stay tabs so the caret lines up under the column however they are shown.
    for (int c = 1; c < column_ && c <= static_cast<int>(text.size()); ++c) out += text[c - 1] == '\t' ? '\t' : ' ';
    out += '^';
  }
  return out;
}

ConfigError ConfigError::located() const {
  if (line_ > 0 || key_path_.empty() || file_.rfind("--set ", 0) == 0) return *this;
  const auto [line, column] = key_position(file_, key_path_);
  if (line == 0) return *this;
  return ConfigError(file_, line, column, key_path_, message_);
}

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  bool lo_ok = lo_inclusive ? v >= lo : v > lo;
  bool hi_ok = hi_inclusive ? v <= hi : v < hi;
  return lo_ok && hi_ok;
}

std::string Range::to_string() const {
  bool no_lo = lo <= -1e307, no_hi = hi >= 1e307;
  if (no_lo && no_hi) return "any value";
  if (no_hi) return std::string(lo_inclusive ? ">= " : "> ") + readable_number(lo, 12);
  if (no_lo) return std::string(hi_inclusive ? "<= " : "< ") + readable_number(hi, 12);
  return std::string(lo_inclusive ? "[" : "(") + readable_number(lo, 12) + ", " + readable_number(hi, 12) +
         (hi_inclusive ? "]" : ")");
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

// Bookkeeping shared by all nodes of one file: which keys of which map were asked for.
struct ConfigNode::State {
  std::string file;
  std::map<std::string, std::string> overrides;  // dotted key -> value text given with --set
  struct Entry {
    YAML::Node node;
    std::set<std::string> asked;
  };
  std::map<std::string, Entry> maps;  // key path of the map -> entry
};

struct ConfigNode::Nodes {
  YAML::Node node;
  YAML::Node resolved;
};

ConfigNode::ConfigNode(std::shared_ptr<State> state, YAML::Node node, YAML::Node resolved,
                       std::string path)
    : state_(std::move(state)), nodes_(std::make_shared<Nodes>(Nodes{std::move(node), std::move(resolved)})),
      path_(std::move(path)) {
  if (nodes_->node.IsDefined() && nodes_->node.IsMap()) {
    auto& entry = state_->maps[path_];
    entry.node = nodes_->node;
  }
}

ConfigNode ConfigNode::load_file(const std::string& path) {
  // Only a regular file, and at most kMaxSceneBytes of it: `validate /dev/zero` or a
  // FIFO must not read forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw ConfigError(path, 0, 0, "", std::string("cannot open scene file: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw ConfigError(path, 0, 0, "", S_ISDIR(st.st_mode) ? "is a directory, not a scene file"
                                                          : "is not a regular file (a device, FIFO or socket); "
                                                            "a scene is a YAML file");
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxSceneBytes)
    throw ConfigError(path, 0, 0, "", "is " + std::to_string(st.st_size) + " bytes; a scene file may hold at most " +
                                          std::to_string(kMaxSceneBytes) + " bytes");
  std::string text;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ConfigError(path, 0, 0, "", std::string("cannot read scene file: ") + std::strerror(errno));
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > kMaxSceneBytes)
      throw ConfigError(path, 0, 0, "", "holds more than " + std::to_string(kMaxSceneBytes) + " bytes");
  }
  return load_string(text, path);
}

ConfigNode ConfigNode::load_string(const std::string& text, const std::string& name) {
  YAML::Node root = load_one_document(text, name);
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap())
    throw ConfigError(name, root.Mark().line + 1, root.Mark().column + 1, "",
                      "a scene must be a YAML map of keys to values");
  auto state = std::make_shared<State>();
  state->file = name;
  return ConfigNode(state, root, YAML::Node(YAML::NodeType::Map), "");
}

const std::string& ConfigNode::file() const { return state_->file; }

bool ConfigNode::defined() const { return nodes_->node.IsDefined() && !nodes_->node.IsNull(); }

bool ConfigNode::has(const std::string& key) const {
  if (!nodes_->node.IsDefined() || !nodes_->node.IsMap()) return false;
  YAML::Node v = nodes_->node[key];
  return v.IsDefined();
}

std::string ConfigNode::key_path(const std::string& key) const {
  if (key.empty()) return path_;
  return path_.empty() ? key : path_ + "." + key;
}

YAML::Node ConfigNode::lookup(const std::string& key) const {
  if (!nodes_->node.IsDefined() || !nodes_->node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  auto it = state_->maps.find(path_);
  if (it != state_->maps.end()) it->second.asked.insert(key);
  // operator[] on a const node does not insert.
  const YAML::Node& const_node = nodes_->node;
  return const_node[key];
}

void ConfigNode::reject_empty(const YAML::Node& value, const std::string& key) const {
  // `count:` or `--set aggregate.count=` is a value left out, not a request for the default.
  if (!value.IsDefined() || !value.IsNull()) return;
  const std::string message = "has no value (empty or null); give a value, or remove the key to take the default";
  // The key's own position: an empty value's mark is where the next token starts.
  if (nodes_->node.IsMap())
    for (auto it = nodes_->node.begin(); it != nodes_->node.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key && !it->first.Mark().is_null())
        throw error_at(key_path(key), it->first.Mark().line + 1, it->first.Mark().column + 1, message);
  fail(key, message);
}

void ConfigNode::record(const std::string& key, const YAML::Node& value) {
  nodes_->resolved[key] = value;
}

void ConfigNode::fail_required(const std::string& key, const std::string& what) const {
  // A required key that is missing is most often misspelt: the typo is the error, at its
  // line, as for any other unknown key.
  if (nodes_->node.IsDefined() && nodes_->node.IsMap()) {
    const auto entry = state_->maps.find(path_);
    for (auto it = nodes_->node.begin(); it != nodes_->node.end(); ++it) {
      const std::string present = it->first.Scalar();
      if (entry != state_->maps.end() && entry->second.asked.count(present)) continue;
      if (did_you_mean(present, {key}) != key) continue;
      const YAML::Mark mark = it->first.Mark();
      throw error_at(key_path(present), mark.line + 1, mark.column + 1,
                     "unknown key (did you mean '" + key + "'? it is required: " + what + ")");
    }
  }
  fail(key, "is required (" + what + ")");
}

ConfigError ConfigNode::error_at(const std::string& path, int line, int column, const std::string& message) const {
  // A value that came from --set (or sits under a map that did) is reported as that
  // --set: its YAML marks point into the override text, not the file.
  for (const auto& [key, value] : state_->overrides)
    if (path == key || path.rfind(key + ".", 0) == 0 || path.rfind(key + "[", 0) == 0)
      return ConfigError("--set " + key + "=" + value, 0, 0, path, message);
  return ConfigError(state_->file, line, column, path, message);
}

void ConfigNode::fail(const std::string& key, const std::string& message) const {
  int line = 0, column = 0;
  if (nodes_->node.IsDefined()) {
    const YAML::Node& const_node = nodes_->node;
    const YAML::Node value = (!key.empty() && nodes_->node.IsMap()) ? const_node[key] : YAML::Node();
    YAML::Mark mark = (value.IsDefined() && !key.empty()) ? value.Mark() : nodes_->node.Mark();
    if (!mark.is_null()) {
      line = mark.line + 1;
      column = mark.column + 1;
    }
  }
  throw error_at(key_path(key), line, column, message);
}

void ConfigNode::apply_override(const std::string& dotted_key, const std::string& value) {
  if (!nodes_->node.IsMap()) fail("", "cannot override keys of a section that is not a map");
  const std::vector<std::string> parts = split_key_path(dotted_key);
  for (const auto& p : parts)
    if (p.empty())
      throw ConfigError("--set " + dotted_key + "=" + value, 0, 0, dotted_key, "override key has an empty part");
  // Held to the file's rules: one document, no repeated key in a flow map, no cycle.
  const YAML::Node parsed = load_one_document(value, "--set " + dotted_key + "=" + value);
  detail::set_yaml_path(nodes_->node, dotted_key, parsed);
  state_->overrides[path_.empty() ? dotted_key : path_ + "." + dotted_key] = value;
}

std::vector<std::string> split_key_path(const std::string& dotted_key) {
  std::vector<std::string> parts;
  std::size_t start = 0, dot;
  while ((dot = dotted_key.find('.', start)) != std::string::npos) {
    parts.push_back(dotted_key.substr(start, dot - start));
    start = dot + 1;
  }
  parts.push_back(dotted_key.substr(start));
  return parts;
}

void detail::set_yaml_path(YAML::Node root, const std::string& dotted_key, const YAML::Node& value) {
  const std::vector<std::string> parts = split_key_path(dotted_key);
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsMap()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

bool detail::remove_yaml_path(YAML::Node root, const std::string& dotted_key) {
  const std::vector<std::string> parts = split_key_path(dotted_key);
  // A chain of handles, as in set_yaml_path: assigning one YAML::Node to another
  // overwrites its value rather than rebinding it.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const YAML::Node& at = chain.back();
    if (!at.IsMap() || !at[parts[i]].IsDefined()) return false;
    chain.push_back(at[parts[i]]);
  }
  const YAML::Node& last = chain.back();
  if (!last.IsMap() || !last[parts.back()].IsDefined()) return false;
  return chain.back().remove(parts.back());
}

void ConfigNode::remove_key(const std::string& dotted_key) {
  const std::vector<std::string> parts = split_key_path(dotted_key);
  for (const auto& p : parts)
    if (p.empty()) throw ConfigError("--unset " + dotted_key, 0, 0, dotted_key, "key has an empty part");
  if (!nodes_->node.IsMap() || !detail::remove_yaml_path(nodes_->node, dotted_key))
    throw ConfigError("--unset " + dotted_key, 0, 0, dotted_key,
                      "the scene has no such key (" + state_->file + "); nothing to remove");
}

void ConfigNode::mark_used(const std::string& key) {
  auto it = state_->maps.find(path_);
  if (it != state_->maps.end()) it->second.asked.insert(key);
  YAML::Node v = lookup(key);
  if (v.IsDefined()) record(key, v);
}

namespace {
std::string scalar_text(const YAML::Node& v) {
  return v.IsScalar() ? v.Scalar() : std::string();
}
}  // namespace

double ConfigNode::quantity(const std::string& key, const Dimension& dimension,
                            std::optional<double> fallback, Range range) {
  YAML::Node v = lookup(key);
  double value;
  reject_empty(v, key);
  if (!v.IsDefined()) {
    if (!fallback) fail_required(key, "a quantity in " + dimension.si_unit());
    value = *fallback;
  } else {
    if (!v.IsScalar())
      fail(key, "expected a quantity in " + dimension.si_unit() + ", found a " +
                    (v.IsMap() ? "map" : "list"));
    try {
      value = parse_quantity_as(scalar_text(v), dimension);
    } catch (const UnitError& e) {
      fail(key, e.what());
    }
  }
  if (!range.contains(value))
    fail(key, "value " + readable_number(value, 12) + unit_suffix(dimension) + " is out of range; allowed: " +
                  range.to_string() + unit_suffix(dimension) +
                  (dimension == dim::angle ? " (write angles with a unit, e.g. '35 deg')" : ""));
  // Shortest round-trip text, so scene.resolved.yaml shows 0.95, not 0.94999999999999996.
  record(key, YAML::Node(shortest_number(value)));
  return value;
}

std::vector<double> ConfigNode::quantity_list(const std::string& key, const Dimension& dimension,
                                              std::optional<std::vector<double>> fallback,
                                              Range range) {
  YAML::Node v = lookup(key);
  std::vector<double> values;
  reject_empty(v, key);
  if (!v.IsDefined()) {
    if (!fallback) fail_required(key, "a list of quantities in " + dimension.si_unit());
    values = *fallback;
  } else if (v.IsScalar()) {
    try {
      values.push_back(parse_quantity_as(v.Scalar(), dimension));
    } catch (const UnitError& e) {
      fail(key, e.what());
    }
  } else if (v.IsSequence()) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].IsScalar()) fail(key, "element " + std::to_string(i) + " is not a quantity");
      try {
        values.push_back(parse_quantity_as(v[i].Scalar(), dimension));
      } catch (const UnitError& e) {
        fail(key, "element " + std::to_string(i) + ": " + e.what());
      }
    }
  } else {
    fail(key, "expected a list of quantities in " + dimension.si_unit());
  }
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!range.contains(values[i]))
      fail(key, "element " + std::to_string(i) + " = " + readable_number(values[i], 12) + unit_suffix(dimension) +
                    " is out of range; allowed: " + range.to_string() + unit_suffix(dimension));
  YAML::Node out(YAML::NodeType::Sequence);
  for (double x : values) out.push_back(shortest_number(x));
  record(key, out);
  return values;
}

long long ConfigNode::integer(const std::string& key, std::optional<long long> fallback,
                              long long min, long long max) {
  YAML::Node v = lookup(key);
  long long value;
  reject_empty(v, key);
  if (!v.IsDefined()) {
    if (!fallback) fail_required(key, "an integer");
    value = *fallback;
  } else {
    if (!v.IsScalar()) fail(key, "expected an integer");
    const std::string text = v.Scalar();
    char* end = nullptr;
    double d = std::strtod(text.c_str(), &end);
    bool trailing = false;
    for (const char* c = end; c && *c; ++c)
      if (!std::isspace(static_cast<unsigned char>(*c))) trailing = true;
    if (end == text.c_str() || trailing || d != std::floor(d) || std::abs(d) > 9e18)
      fail(key, "expected an integer, found \"" + text + "\"");
    value = static_cast<long long>(d);
  }
  if (value < min || value > max)
    fail(key, "value " + std::to_string(value) + " is out of range; allowed: [" +
                  std::to_string(min) + ", " + std::to_string(max) + "]");
  record(key, YAML::Node(value));
  return value;
}

bool ConfigNode::boolean(const std::string& key, std::optional<bool> fallback) {
  YAML::Node v = lookup(key);
  bool value;
  reject_empty(v, key);
  if (!v.IsDefined()) {
    if (!fallback) fail_required(key, "true or false");
    value = *fallback;
  } else {
    try {
      value = v.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "expected true or false, found \"" + scalar_text(v) + "\"");
    }
  }
  record(key, YAML::Node(value));
  return value;
}

std::string ConfigNode::string(const std::string& key, std::optional<std::string> fallback,
                               const std::vector<std::string>& allowed) {
  YAML::Node v = lookup(key);
  std::string value;
  reject_empty(v, key);
  if (!v.IsDefined()) {
    if (!fallback) fail_required(key, "a string" + (allowed.empty() ? std::string() : ": one of " + join(allowed)));
    value = *fallback;
  } else {
    if (!v.IsScalar()) fail(key, "expected a string");
    value = v.Scalar();
  }
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    std::string hint = did_you_mean(value, allowed);
    fail(key, "\"" + value + "\" is not allowed; allowed: " + join(allowed) +
                  (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  }
  record(key, YAML::Node(value));
  return value;
}

std::vector<std::string> ConfigNode::string_list(const std::string& key,
                                                 std::optional<std::vector<std::string>> fallback,
                                                 const std::vector<std::string>& allowed) {
  YAML::Node v = lookup(key);
  std::vector<std::string> values;
  reject_empty(v, key);
  if (!v.IsDefined()) {
    if (!fallback) fail_required(key, "a list of names");
    values = *fallback;
  } else if (v.IsScalar()) {
    values.push_back(v.Scalar());
  } else if (v.IsSequence()) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].IsScalar()) fail(key, "element " + std::to_string(i) + " is not a name");
      values.push_back(v[i].Scalar());
    }
  } else {
    fail(key, "expected a list of names");
  }
  for (const auto& value : values) {
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
      std::string hint = did_you_mean(value, allowed);
      fail(key, "\"" + value + "\" is not known here; allowed: " + join(allowed) +
                    (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
  }
  YAML::Node out(YAML::NodeType::Sequence);
  for (const auto& s : values) out.push_back(s);
  record(key, out);
  return values;
}

ConfigNode ConfigNode::child(const std::string& key) {
  YAML::Node v = lookup(key);
  if (v.IsDefined() && !v.IsNull() && !v.IsMap())
    fail(key, "expected a map of keys (a section), found a " +
                  std::string(v.IsSequence() ? "list" : "value"));
  YAML::Node resolved_child = nodes_->resolved[key];
  if (!resolved_child.IsMap()) {
    resolved_child = YAML::Node(YAML::NodeType::Map);
    nodes_->resolved[key] = resolved_child;
  }
  YAML::Node section = (v.IsDefined() && !v.IsNull()) ? v : YAML::Node(YAML::NodeType::Undefined);
  return ConfigNode(state_, section, resolved_child, key_path(key));
}

std::vector<ConfigNode> ConfigNode::child_list(const std::string& key) {
  YAML::Node v = lookup(key);
  std::vector<ConfigNode> out;
  if (!v.IsDefined() || v.IsNull()) return out;
  if (!v.IsSequence()) fail(key, "expected a list of sections");
  YAML::Node resolved_list(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].IsMap())
      fail(key, "element " + std::to_string(i) + " must be a map of keys");
    YAML::Node r(YAML::NodeType::Map);
    resolved_list.push_back(r);
  }
  nodes_->resolved[key] = resolved_list;
  for (std::size_t i = 0; i < v.size(); ++i)
    out.push_back(ConfigNode(state_, v[i], nodes_->resolved[key][i], key_path(key) + "[" + std::to_string(i) + "]"));
  return out;
}

void ConfigNode::check_all_used() const {
  for (const auto& [path, entry] : state_->maps) {
    if (!entry.node.IsMap()) continue;
    std::vector<std::string> known(entry.asked.begin(), entry.asked.end());
    for (auto it = entry.node.begin(); it != entry.node.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (entry.asked.count(key)) continue;
      std::string hint = did_you_mean(key, known);
      YAML::Mark mark = it->first.Mark();
      std::string message = "unknown key";
      if (!hint.empty()) message += " (did you mean '" + hint + "'?)";
      else if (!known.empty()) message += "; keys known here: " + join(known);
      throw error_at(path.empty() ? key : path + "." + key, mark.line + 1, mark.column + 1, message);
    }
  }
}

std::string ConfigNode::resolved_yaml() const {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << nodes_->resolved;
  return out.c_str();
}

std::string ConfigNode::resolved_sections_yaml(const std::vector<std::string>& sections,
                                               const std::vector<std::string>& dropped) const {
  // yaml-cpp keeps insertion order, which is the order the stage read its keys: stable.
  YAML::Node subset(YAML::NodeType::Map);
  for (const auto& key : sections) {
    YAML::Node v = nodes_->resolved[key];
    if (v.IsDefined()) subset[key] = YAML::Clone(v);
  }
  for (const auto& dotted : dropped) {
    const auto dot = dotted.find('.');
    if (dot == std::string::npos) continue;
    YAML::Node section = subset[dotted.substr(0, dot)];
    if (section.IsMap()) section.remove(dotted.substr(dot + 1));
  }
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << subset;
  return out.c_str();
}

std::optional<ConfigNode> effect_section(ConfigNode& node, const std::string& key, bool effect_on,
                                         const std::string& effects_key) {
  if (effect_on) return node.child(key);
  if (node.has(key))
    node.fail(key, "is given, but the effect '" + key + "' is not in " + effects_key + "; add it there or remove " +
                       "the section");
  return std::nullopt;
}

}  // namespace tidalfrag
