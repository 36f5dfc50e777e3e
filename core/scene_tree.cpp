#include "core/scene_tree.hpp"

#include "core/config.hpp"
#include "core/yaml_path.hpp"

namespace tidalfrag {

struct SceneTree::Impl {
  YAML::Node node;
};

SceneTree::SceneTree(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

SceneTree SceneTree::load_file(const std::string& path) {
  // The checks of every scene read first (a regular file of bounded size, one document,
  // no repeated key, no alias cycle: a cyclic tree would make clone() recurse forever).
  ConfigNode::load_file(path);
  try {
    return SceneTree(std::make_shared<Impl>(Impl{YAML::LoadFile(path)}));
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path, e.mark.line + 1, e.mark.column + 1, "", e.msg);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path, 0, 0, "", "cannot read the file");
  }
}

SceneTree SceneTree::clone() const { return SceneTree(std::make_shared<Impl>(Impl{YAML::Clone(impl_->node)})); }

bool SceneTree::is_scalar() const { return impl_->node.IsScalar(); }

std::string SceneTree::scalar() const { return impl_->node.IsScalar() ? impl_->node.Scalar() : ""; }

std::string SceneTree::scalar(const std::string& key, const std::string& fallback) const {
  const YAML::Node& root = impl_->node;
  if (!root.IsMap()) return fallback;
  const YAML::Node v = root[key];
  return v.IsDefined() && v.IsScalar() ? v.Scalar() : fallback;
}

void SceneTree::set(const std::string& dotted_key, const SceneTree& value) {
  detail::set_yaml_path(impl_->node, dotted_key, YAML::Clone(value.impl_->node));
}

void SceneTree::set_scalar(const std::string& key, const std::string& value) { impl_->node[key] = value; }

std::pair<int, int> SceneTree::position_of(const std::string& dotted_key) const {
  // push_back, never reassign: assigning one YAML::Node to another writes through.
  std::vector<YAML::Node> chain{impl_->node};
  std::string rest = dotted_key;
  // An absent key gives an invalid node, whose IsMap() throws: test IsDefined() first.
  while (!rest.empty() && chain.back().IsDefined() && chain.back().IsMap()) {
    const auto dot = rest.find('.');
    const YAML::Node& map = chain.back();
    chain.push_back(map[rest.substr(0, dot)]);
    rest = dot == std::string::npos ? "" : rest.substr(dot + 1);
  }
  const YAML::Node& last = chain.back();
  if (!rest.empty() || chain.size() < 2 || !last.IsDefined() || last.Mark().is_null()) return {0, 0};
  return {last.Mark().line + 1, last.Mark().column + 1};
}

std::vector<SceneTree::Entry> SceneTree::map_entries(const std::string& key) const {
  std::vector<Entry> entries;
  const YAML::Node& root = impl_->node;
  if (!root.IsMap()) return entries;
  const YAML::Node map = root[key];
  if (!map.IsDefined() || !map.IsMap()) return entries;
  for (auto it = map.begin(); it != map.end(); ++it) {
    Entry e;
    e.key = it->first.Scalar();
    e.line = it->first.Mark().line + 1;
    e.column = it->first.Mark().column + 1;
    // A copy: it-> yields a temporary proxy, and a range-for over its member would
    // iterate a destroyed node (AddressSanitizer: stack-use-after-scope).
    const YAML::Node values = it->second;
    if (values.IsSequence())
      for (const auto& v : values) e.values.push_back(SceneTree(std::make_shared<Impl>(Impl{v})));
    else
      e.values.push_back(SceneTree(std::make_shared<Impl>(Impl{values})));
    entries.push_back(std::move(e));
  }
  return entries;
}

std::string SceneTree::dump() const { return YAML::Dump(impl_->node); }

std::string SceneTree::flow_text() const {
  YAML::Emitter out;
  out << YAML::Flow << impl_->node;
  return out.c_str();
}

}  // namespace tidalfrag
