#pragma once
// Internal to core (core/config.cpp, core/scene_tree.cpp): the one place outside those
// two files that names yaml-cpp. Nothing above core includes it; its users see
// ConfigNode and SceneTree only.
#include <yaml-cpp/yaml.h>

#include <string>

namespace tidalfrag::detail {

// Sets a dotted key path ("flyby.material.preset") in a YAML tree, creating maps.
void set_yaml_path(YAML::Node root, const std::string& dotted_key, const YAML::Node& value);
// Removes the value at a dotted key path; false when the path does not exist.
bool remove_yaml_path(YAML::Node root, const std::string& dotted_key);

}  // namespace tidalfrag::detail
