#pragma once
// A scene: one YAML file naming the stages to run and the physics of a scenario.
// core parses only the sections every stage shares (star, orbit, body, solar_system);
// each stage parses its own section through the same ConfigNode.
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/constants.hpp"
#include "core/kepler.hpp"

namespace tidalfrag {

// star.kind: a white dwarf's radius and luminosity must be given.
enum class StarKind { main_sequence, white_dwarf };

struct HostStar {
  StarKind kind = StarKind::main_sequence;
  double mass = 0.0;                   // kg
  double radius = 0.0;                 // m
  double flux_1AU = 0.0;               // W/m^2 (from luminosity or the M^3.5 law)
  double luminosity() const;           // W
  double flux_at(double distance) const { return flux_1AU * (constants::AU / distance) * (constants::AU / distance); }
};

struct OrbitSpec {
  double periastron_distance = 0.0;  // m
  double eccentricity = 1.0;
  bool impact_allowed = false;       // periastron inside the star is an error unless set
};

// The shared, validated top-level sections.
struct SceneHeader {
  std::string file;
  std::string name;
  std::vector<std::string> stages;
  std::string output_dir;
  long long seed = 1;
  int threads = 0;  // 0: all cores
  // limits.memory: the most memory one stage may be estimated to need, bytes; 0 takes
  // 80% of this machine's physical memory (docs/limits.md "Resource estimates").
  double memory_limit = 0.0;
  double cpu_hours_limit = 1000.0;  // limits.max_cpu_hours: refuse a stage estimated above it
  HostStar star;
  OrbitSpec orbit;
  KeplerOrbit kepler() const;
};

// Reads `star:` (mass, radius, kind, luminosity or flux_1AU) from a node.
HostStar read_host_star(ConfigNode node);
// Reads `orbit:` and checks it against the star it goes around.
OrbitSpec read_orbit(ConfigNode node, const HostStar& star);
// Scene names become a directory and file names: at most this long, from
// [A-Za-z0-9._+=-], starting with a letter, digit or '_' (so never "", ".", "..", a
// path, an option-like "-x", or anything a shell would interpret).
inline constexpr std::size_t kMaxNameLength = 200;
bool is_safe_name(const std::string& name);
// `text` with every other character replaced by '_' (the default name from a file stem).
std::string safe_name_from(const std::string& text);

// Reads name, stages, output_dir, seed, threads, star, orbit from the scene root.
// `known_stages` validates the stage names.
SceneHeader read_scene_header(ConfigNode& root, const std::vector<std::string>& known_stages);

}  // namespace tidalfrag

template <>
struct tidalfrag::ChoiceTable<tidalfrag::StarKind> {
  using K = StarKind;
  static constexpr std::pair<K, const char*> entries[] = {{K::main_sequence, "main_sequence"},
                                                          {K::white_dwarf, "white_dwarf"}};
};
