#include "pipeline/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "core/artifact.hpp"
#include "core/constants.hpp"
#include "core/fragment_rule.hpp"
#include "core/json.hpp"

namespace tidalfrag::pipeline {

namespace {

std::string fmt(double v, const char* spec = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

bool is_dataset(const ArtifactReader& r, const std::string& name) {
  try {
    r.shape(name);
    return true;
  } catch (const ArtifactError&) {
    return false;
  }
}

void walk(const ArtifactReader& r, const std::string& group, std::ostringstream& out) {
  for (const auto& child : r.list(group)) {
    std::string name = group == "/" ? child : group + "/" + child;
    if (!is_dataset(r, name)) {
      out << "  " << name << "/\n";
      walk(r, name, out);
      continue;
    }
    auto shape = r.shape(name);
    std::string dims;
    for (auto d : shape) dims += (dims.empty() ? "" : " x ") + std::to_string(d);
    if (dims.empty()) dims = "scalar";
    std::string units = r.has_attribute(name, "units") ? r.attribute(name, "units") : "?";
    out << "  " << name << "  [" << dims << "]  " << units;
    std::size_t count = 1;
    for (auto d : shape) count *= d;
    if (count <= 6) {
      try {
        auto values = r.read_doubles(name);
        out << "  =";
        for (double v : values) out << " " << fmt(v);
      } catch (const ArtifactError&) {
        try {
          auto strings = r.read_strings(name);
          out << "  =";
          for (const auto& s : strings) out << " " << s;
        } catch (const ArtifactError&) {
        }
      }
    }
    out << "\n";
  }
}

std::vector<double> maybe(const ArtifactReader& r, const std::string& name) {
  return r.has(name) ? r.read_doubles(name) : std::vector<double>{};
}

// Headline counts use the fragment rule recorded in dem.h5 (core/fragment_rule.hpp):
// groups below flyby.fragments.min_spheres are counted apart, not as fragments.
std::string dem_summary(const ArtifactReader& r) {
  std::ostringstream out;
  auto mass = maybe(r, "fragments/mass");
  auto ca = maybe(r, "fragments/c_over_a");
  auto esc = maybe(r, "fragments/escaping");
  auto period = maybe(r, "fragments/effective_spin_period");
  const std::int64_t min_spheres = fragment_min_spheres(r);
  std::vector<char> is_frag(mass.size(), 1);
  if (r.has("fragments/count")) is_frag = fragment_rows(r);
  double total = 0;
  for (double m : mass) total += m;
  std::size_t counted = 0, below = 0, big = 0, escaping = 0, elongated = 0;
  double ca_min = 1, ca_max = 0;
  for (std::size_t i = 0; i < mass.size(); ++i) {
    if (i < is_frag.size() && !is_frag[i]) {
      ++below;
      continue;
    }
    ++counted;
    if (mass[i] < 1e6) continue;
    ++big;
    if (i < esc.size() && esc[i] > 0.5) ++escaping;
    if (i < ca.size()) {
      ca_min = std::min(ca_min, ca[i]);
      ca_max = std::max(ca_max, ca[i]);
      if (ca[i] < 0.3) ++elongated;
    }
  }
  out << "fragments (>= " << min_spheres << " spheres): " << counted << ", " << big << " with mass >= 1e6 kg";
  if (big) out << " (" << escaping << " escaping, " << elongated << " with c/a < 0.3, c/a " << fmt(ca_min, "%.2f")
               << " .. " << fmt(ca_max, "%.2f") << ")";
  out << "; " << below << " smaller groups in dem.h5\n";
  if (!mass.empty() && total > 0) out << "largest fragment: " << fmt(100 * mass[0] / total, "%.1f") << "% of the mass";
  if (!period.empty() && std::isfinite(period[0])) out << ", spin period " << fmt(period[0] / 3600, "%.1f") << " h";
  out << "\n";
  return out.str();
}

std::string thermal_summary(const ArtifactReader& r) {
  std::ostringstream out;
  for (const std::string phase : {"formation", "passage"}) {
    if (!r.has(phase)) continue;
    for (const auto& run : r.list(phase)) {
      std::string g = phase + "/" + run;
      if (!r.has(g + "/species_names")) continue;
      auto names = r.read_strings(g + "/species_names");
      auto deepest = maybe(r, g + "/deepest_front_depth");
      auto obs = maybe(r, g + "/observation_front_depth");
      out << phase << " " << run;
      if (r.has(g + "/peak_surface_temperature"))
        out << ": peak surface " << fmt(r.read_doubles(g + "/peak_surface_temperature")[0], "%.0f") << " K";
      out << "; deepest fronts:";
      for (std::size_t i = 0; i < names.size() && i < deepest.size(); ++i)
        out << " " << names[i] << " " << fmt(deepest[i], "%.3g") << " m";
      if (!obs.empty()) {
        out << "; during observation:";
        for (std::size_t i = 0; i < names.size() && i < obs.size(); ++i)
          out << " " << names[i] << " " << fmt(obs[i], "%.3g") << " m";
      }
      out << "\n";
    }
  }
  return out.str();
}

// Range "lo .. hi" of a per-body column, scaled.
std::string range_of(const std::vector<double>& v, double scale, const char* unit) {
  if (v.empty()) return "";
  double lo = v[0], hi = v[0];
  for (double x : v) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  std::string out = fmt(lo / scale, "%.3g");
  if (hi > lo * (1 + 1e-3)) out += " .. " + fmt(hi / scale, "%.3g");
  return out + " " + unit;
}

std::string drift_summary(const ArtifactReader& r) {
  std::ostringstream out;
  auto final_speed = maybe(r, "bodies/final_speed");
  out << "bodies: " << final_speed.size();
  if (r.has("age")) out << ", age " << fmt(r.read_scalar("age") / constants::Gyr, "%.3g") << " Gyr";
  out << "\n";
  if (!final_speed.empty()) out << "final speed: " << range_of(final_speed, 1e3, "km/s");
  if (r.has("stellar_dispersion_at_age"))
    out << " (stars of that age: " << fmt(r.read_scalar("stellar_dispersion_at_age") / 1e3, "%.3g") << " km/s)";
  out << "\n";
  auto drag = maybe(r, "bodies/terminal_speed_gas_drag"), alfven = maybe(r, "bodies/terminal_speed_alfven");
  if (!drag.empty()) out << "terminal speed, gas drag: " << range_of(drag, 1e3, "km/s") << "\n";
  if (!alfven.empty()) out << "terminal speed, Alfven wing: " << range_of(alfven, 1e3, "km/s") << "\n";
  auto harris = maybe(r, "bodies/harris_damping_time");
  if (!harris.empty()) out << "tumbling damping (Harris): " << range_of(harris, constants::Gyr, "Gyr") << "\n";
  return out.str();
}

std::string outgassing_summary(const ArtifactReader& r) {
  std::ostringstream out;
  if (!r.has("bodies/verdict")) return "";
  auto verdicts = r.read_strings("bodies/verdict");
  std::size_t sufficient = 0;
  for (const auto& v : verdicts)
    if (v.rfind("sufficient", 0) == 0) ++sufficient;
  if (verdicts.size() == 1) {
    out << "verdict: " << verdicts[0] << "\n";
  } else {
    out << "verdict: " << sufficient << " of " << verdicts.size() << " bodies sufficient; first: "
        << (verdicts.empty() ? "" : verdicts[0]) << "\n";
  }
  // The paper concludes that sublimating water ice can drive 'Oumuamua's
  // non-gravitational acceleration (docs/model.md section 10); say so, and why this run
  // disagrees, whenever a body comes out insufficient.
  if (sufficient < verdicts.size()) {
    const std::string& v = *std::find_if(verdicts.begin(), verdicts.end(),
                                         [](const std::string& x) { return x.rfind("sufficient", 0) != 0; });
    const bool rate = v.find("[rate too low]") != std::string::npos;
    const bool inventory = v.find("[inventory too small]") != std::string::npos;
    out << "paper: sufficient (Q_max ~1.37 kg/s over pi a b against Q_req ~0.70 kg/s at 1 AU, and the ice "
           "below the formation-dried layer covers the ~1.2e6 kg outgassed); this run differs because "
        << (rate && inventory ? "both the sublimation rate and the ice inventory fall short"
            : rate            ? "the sublimation-limited rate falls short of the required one"
            : inventory       ? "the ice within reach holds less than the outgassed mass (see the layer, area and "
                                "ice-fraction choices in the verdict)"
                              : "of the choices stated in the verdict")
        << "\n";
  }
  return out.str();
}

// A flyby snapshot (dem_snapshots/, docs/artifacts.md): the time and the touching groups.
std::string snapshot_summary(const ArtifactReader& r) {
  if (!r.has("particles/fragment") || !r.has_attribute("/", "time")) return "";
  const auto group = r.read_ints("particles/fragment");
  const auto mass = maybe(r, "particles/mass");
  std::vector<double> group_mass;
  std::vector<std::size_t> group_count;
  double total = 0;
  for (std::size_t i = 0; i < group.size(); ++i) {
    if (group[i] < 0) continue;
    const auto g = static_cast<std::size_t>(group[i]);
    if (g >= group_mass.size()) group_mass.resize(g + 1, 0.0), group_count.resize(g + 1, 0);
    const double m = i < mass.size() ? mass[i] : 1.0;
    group_mass[g] += m;
    ++group_count[g];
    total += m;
  }
  std::size_t largest = 0, multi = 0;
  for (std::size_t g = 0; g < group_mass.size(); ++g) {
    if (group_mass[g] > group_mass[largest]) largest = g;
    if (group_count[g] >= 2) ++multi;
  }
  std::ostringstream out;
  out << "snapshot at t = " << fmt(r.attribute_double("/", "time") / 3600.0, "%.4g") << " h since periastron: "
      << group.size() << " spheres in " << group_mass.size() << " touching groups (" << multi
      << " of >= 2 spheres)";
  if (!group_mass.empty() && total > 0)
    out << "; largest group " << group_count[largest] << " spheres, " << fmt(100 * group_mass[largest] / total, "%.1f")
        << "% of the mass";
  out << "\n";
  return out.str();
}

std::string lightcurve_summary(const ArtifactReader& r) {
  std::ostringstream out;
  if (!r.has("bodies/fraction_match")) return "";
  const auto names = r.read_strings("bodies/name");
  const auto amp = r.read_doubles("bodies/fraction_amplitude");
  const auto match = r.read_doubles("bodies/fraction_match");
  const auto p50 = r.read_doubles("bodies/amplitude_p50");
  std::size_t best = 0;
  for (std::size_t i = 1; i < match.size(); ++i)
    if (match[i] > match[best] || (match[i] == match[best] && amp[i] > amp[best])) best = i;
  out.precision(3);
  out << names.size() << " bodies; most 'Oumuamua-like: " << (names.empty() ? "" : names[best])
      << " with P(amplitude) = " << (amp.empty() ? 0.0 : amp[best])
      << ", P(amplitude and period) = " << (match.empty() ? 0.0 : match[best])
      << ", median amplitude " << (p50.empty() ? 0.0 : p50[best]) << " mag\n";
  return out.str();
}

}  // namespace

std::string describe_artifact(const std::filesystem::path& path) {
  ArtifactReader r(path);
  std::ostringstream out;
  out << path.string() << "\n";
  for (const std::string key : {"schema_name", "schema_version", "software_name", "software_version", "git_commit",
                                "created", "config_hash", "input_hashes", "artifact_hash"})
    if (r.has_attribute("/", key)) out << "  " << key << ": " << r.attribute("/", key) << "\n";
  std::string phys = physics_summary(path);
  if (!phys.empty()) {
    out << "summary:\n";
    std::istringstream lines(phys);
    for (std::string line; std::getline(lines, line);) out << "  " << line << "\n";
  }
  out << "datasets:\n";
  walk(r, "/", out);
  return out.str();
}

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// An object's attributes: strings as strings, numbers as {"value", "units"}; the
// `<name>_units` companions are folded into the number they belong to.
Json attributes_json(const ArtifactReader& r, const std::string& object, bool with_scene) {
  Json out = Json::object();
  for (const auto& name : r.attribute_names(object)) {
    if (!with_scene && (name == "resolved_scene" || name == "stage_config")) continue;
    if (ends_with(name, kAttributeUnitsSuffix) &&
        r.attribute_is_numeric(object, name.substr(0, name.size() - std::string(kAttributeUnitsSuffix).size())))
      continue;
    if (!r.attribute_is_numeric(object, name)) {
      out[name] = r.attribute(object, name);
      continue;
    }
    Json number = Json::object();
    number["value"] = r.attribute_double(object, name);
    const std::string units = r.attribute_units(object, name);
    number["units"] = units.empty() ? Json() : Json(units);
    out[name] = number;
  }
  return out;
}

void datasets_json(const ArtifactReader& r, const std::string& group, Json& list) {
  for (const auto& child : r.list(group)) {
    const std::string name = group == "/" ? child : group + "/" + child;
    if (!is_dataset(r, name)) {
      datasets_json(r, name, list);
      continue;
    }
    Json d = Json::object();
    d["name"] = name;
    Json shape = Json::array();
    std::size_t count = 1;
    for (auto n : r.shape(name)) shape.push_back(n), count *= n;
    d["shape"] = shape;
    d["units"] = r.has_attribute(name, "units") ? Json(r.attribute(name, "units")) : Json();
    d["description"] = r.has_attribute(name, "description") ? Json(r.attribute(name, "description")) : Json();
    if (count <= 6) {
      try {
        d["values"] = Json(r.read_doubles(name));
      } catch (const ArtifactError&) {
        try {
          d["values"] = Json(r.read_strings(name));
        } catch (const ArtifactError&) {
        }
      }
    }
    list.push_back(d);
  }
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace

Json artifact_json(const std::filesystem::path& path, bool with_datasets, bool with_scene) {
  ArtifactReader r(path);
  Json out = Json::object();
  out["path"] = path.string();
  out["attributes"] = attributes_json(r, "/", with_scene);
  out["summary"] = Json(lines_of(physics_summary(path)));
  if (with_datasets) {
    Json list = Json::array();
    datasets_json(r, "/", list);
    out["datasets"] = list;
  }
  return out;
}

std::string physics_summary(const std::filesystem::path& path) {
  ArtifactReader r(path);
  std::string schema = r.has_attribute("/", "schema_name") ? r.schema_name() : "";
  try {
    if (schema == "tidalfrag.dem") return dem_summary(r);
    if (schema == "tidalfrag.dem_fragments")
      return "fragments of " + r.attribute("/", "source") + " at t = " +
             fmt(r.attribute_double("/", "time") / 3600.0, "%.4g") + " h since periastron\n" + dem_summary(r);
    if (schema == "tidalfrag.thermal") return thermal_summary(r);
    if (schema == "tidalfrag.drift") return drift_summary(r);
    if (schema == "tidalfrag.outgassing") return outgassing_summary(r);
    if (schema == "tidalfrag.lightcurve") return lightcurve_summary(r);
    if (schema == "tidalfrag.dem_snapshot") return snapshot_summary(r);
    if (schema == "tidalfrag.aggregate" && r.has("particles/radius"))
      return "aggregate of " + std::to_string(r.shape("particles/radius")[0]) + " particles\n";
  } catch (const ArtifactError& e) {
    return std::string("(summary unavailable: ") + e.what() + ")\n";
  }
  return "";
}

}  // namespace tidalfrag::pipeline
