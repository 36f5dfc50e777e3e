#include "core/number_format.hpp"
#include "core/scene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/constants.hpp"

namespace tidalfrag {

double HostStar::luminosity() const {
  return 4.0 * constants::pi * constants::AU * constants::AU * flux_1AU;
}

KeplerOrbit SceneHeader::kepler() const {
  return KeplerOrbit(constants::G * star.mass, orbit.periastron_distance, orbit.eccentricity);
}

HostStar read_host_star(ConfigNode node) {
  if (!node.defined()) node.fail("", "section is required (the host star: mass, radius, ...)");
  HostStar star;
  star.kind = node.choice<StarKind>("kind", StarKind::main_sequence);
  // From a tenth of the Earth's mass (a planet as the tidal host) to 1000 M_sun: the
  // bound keeps the derived radius and flux finite, so an absurd mass is blamed here.
  star.mass = node.quantity("mass", dim::mass, std::nullopt,
                            Range::closed(1e-7 * constants::M_sun, 1e3 * constants::M_sun));
  const bool white_dwarf = star.kind == StarKind::white_dwarf;
  if (white_dwarf) {
    // A white dwarf's radius and luminosity do not follow the main-sequence laws.
    star.radius = node.quantity("radius", dim::length, std::nullopt, Range::positive());
  } else {
    // R_s ∝ M_s on the lower main sequence (paper, "Tidal disruption limiting distance").
    star.radius = node.quantity("radius", dim::length, constants::R_sun * star.mass / constants::M_sun,
                                Range::positive());
  }
  const bool has_luminosity = node.has("luminosity");
  const bool has_flux = node.has("flux_1AU");
  if (has_luminosity && has_flux) node.fail("flux_1AU", "give either luminosity or flux_1AU, not both");
  if (has_luminosity) {
    double L = node.quantity("luminosity", dim::power, std::nullopt, Range::positive());
    star.flux_1AU = L / (4.0 * constants::pi * constants::AU * constants::AU);
  } else if (has_flux) {
    star.flux_1AU = node.quantity("flux_1AU", dim::flux, std::nullopt, Range::positive());
  } else {
    if (white_dwarf) node.fail("luminosity", "is required for a white dwarf (e.g. '1e-3 L_sun')");
    star.flux_1AU = constants::main_sequence_flux_1AU(star.mass);
  }
  return star;
}

OrbitSpec read_orbit(ConfigNode node, const HostStar& star) {
  if (!node.defined()) node.fail("", "section is required (periastron_distance, eccentricity)");
  OrbitSpec orbit;
  orbit.periastron_distance = node.quantity("periastron_distance", dim::length, std::nullopt, Range::positive());
  orbit.eccentricity = node.quantity("eccentricity", dim::dimensionless, 1.0, Range::at_least(0.0));
  orbit.impact_allowed = node.boolean("impact_allowed", false);
  if (!orbit.impact_allowed && orbit.periastron_distance <= star.radius) {
    node.fail("periastron_distance",
              "periastron " + readable_number(orbit.periastron_distance) +
                  " m is inside the star (radius " + readable_number(star.radius) +
                  " m); set 'impact_allowed: true' if the body is meant to hit it");
  }
  return orbit;
}

bool is_safe_name(const std::string& name) {
  if (name.empty() || name.size() > kMaxNameLength) return false;
  const unsigned char first = static_cast<unsigned char>(name[0]);
  if (!(std::isalnum(first) || first == '_')) return false;
  for (unsigned char c : name)
    if (!(std::isalnum(c) || c == '.' || c == '_' || c == '-' || c == '+' || c == '=')) return false;
  return true;
}

std::string safe_name_from(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (out.size() == kMaxNameLength) break;
    const bool ok = std::isalnum(c) || c == '.' || c == '_' || c == '-' || c == '+' || c == '=';
    out += ok ? static_cast<char>(c) : '_';
  }
  if (out.empty()) return "scene";
  if (!(std::isalnum(static_cast<unsigned char>(out[0])) || out[0] == '_')) out[0] = '_';
  return out;
}

SceneHeader read_scene_header(ConfigNode& root, const std::vector<std::string>& known_stages) {
  SceneHeader header;
  header.file = root.file();
  std::string stem = header.file;
  auto slash = stem.find_last_of('/');
  if (slash != std::string::npos) stem = stem.substr(slash + 1);
  auto dot = stem.find_last_of('.');
  if (dot != std::string::npos) stem = stem.substr(0, dot);
  const bool named = root.has("name");
  header.name = root.string("name", safe_name_from(stem));
  // The name becomes a directory (out/<name>) and file names: one plain path component.
  if (named && !is_safe_name(header.name))
    root.fail("name", "\"" + header.name + "\" is not a plain name; allowed: 1 to " +
                          std::to_string(kMaxNameLength) +
                          " characters from A-Z a-z 0-9 . _ - + =, starting with a letter, digit or _ "
                          "(no '/', quotes, spaces or shell characters; choose a directory with output_dir)");
  header.stages = root.string_list("stages", std::nullopt, known_stages);
  if (header.stages.empty()) root.fail("stages", "names no stage; allowed: at least one of the known stages");
  header.output_dir = root.string("output_dir", "out/" + header.name);
  header.seed = root.integer("seed", 1, 0, (1LL << 62));
  header.threads = static_cast<int>(root.integer("threads", 0, 0, 1024));
  {
    ConfigNode limits = root.child("limits");
    header.memory_limit = limits.quantity("memory_gib", dim::dimensionless, 0.0, Range::closed(0.0, 1e6)) *
                          1073741824.0;
    header.cpu_hours_limit =
        limits.quantity("max_cpu_hours", dim::dimensionless, 1000.0, Range::open(0.0, 1e9));
  }
  header.star = read_host_star(root.child("star"));
  header.orbit = read_orbit(root.child("orbit"), header.star);
  return header;
}

}  // namespace tidalfrag
