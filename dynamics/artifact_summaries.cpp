#include "dynamics/artifact_summaries.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/constants.hpp"
#include "core/finite_extremes.hpp"
#include "core/number_format.hpp"
#include "dynamics/schema/drift_artifact.hpp"

namespace tidalfrag::dynamics {

namespace {
// Range "lo .. hi" of a per-body column, scaled.
std::string range_of(const std::vector<double>& v, double scale, const char* unit) {
  if (v.empty()) return "";
  double lo = v[0], hi = v[0];
  for (double x : v) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  std::string out = printf_number(lo / scale, "%.3g");
  if (hi > lo * (1 + 1e-3)) out += " .. " + printf_number(hi / scale, "%.3g");
  return out + " " + unit;
}
}  // namespace

std::string drift_summary(const ArtifactReader& r) {
  namespace d = drift_artifact;
  std::ostringstream out;
  const auto final_speed = read_if_present(r, d::final_speed);
  out << "bodies: " << final_speed.size();
  if (r.has(d::age.name)) out << ", age " << printf_number(r.read_scalar(d::age.name) / constants::Gyr, "%.3g") << " Gyr";
  out << "\n";
  if (!final_speed.empty()) out << "final speed: " << range_of(final_speed, 1e3, "km/s");
  if (r.has(d::stellar_dispersion_at_age.name))
    out << " (stars of that age: " << printf_number(r.read_scalar(d::stellar_dispersion_at_age.name) / 1e3, "%.3g")
        << " km/s)";
  out << "\n";
  const auto drag = read_if_present(r, d::terminal_speed_gas_drag), alfven = read_if_present(r, d::terminal_speed_alfven);
  if (!drag.empty()) out << "terminal speed, gas drag: " << range_of(drag, 1e3, "km/s") << "\n";
  if (!alfven.empty()) out << "terminal speed, Alfven wing: " << range_of(alfven, 1e3, "km/s") << "\n";
  const auto harris = read_if_present(r, d::harris_damping_time);
  if (!harris.empty()) out << "tumbling damping (Harris): " << range_of(harris, constants::Gyr, "Gyr") << "\n";
  return out.str();
}

std::string outgassing_summary(const ArtifactReader& r) {
  std::ostringstream out;
  if (!r.has(outgassing_artifact::verdict.name)) return "";
  const auto verdicts = r.read_strings(outgassing_artifact::verdict.name);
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
    const bool model = v.find("(ice_retreat)") != std::string::npos;
    const bool rate = v.find("[rate too low]") != std::string::npos;
    const bool inventory = v.find("[inventory too small]") != std::string::npos;
    out << "paper: sufficient (Q_max ~1.37 kg/s over pi a b against Q_req ~0.70 kg/s at 1 AU, and the ice "
           "below the formation-dried layer covers the ~1.2e6 kg outgassed); this run differs because "
        << (model ? "the receding ice tables of the thermal model (ice_retreat) release water through the dry "
                    "mantle far slower than the surface could sublimate it (Q/Q_req in the verdict)"
            : rate && inventory ? "both the sublimation rate and the ice inventory fall short"
            : rate            ? "the sublimation-limited rate falls short of the required one"
            : inventory       ? "the ice within reach holds less than the outgassed mass (see the layer, area and "
                                "ice-fraction choices in the verdict)"
                              : "of the choices stated in the verdict")
        << "\n";
  }
  return out.str();
}

std::vector<Headline> drift_headlines(const ArtifactReader& r) {
  namespace d = drift_artifact;
  const auto speed = finite_extremes(read_if_present(r, d::final_speed));
  const auto harris = finite_extremes(read_if_present(r, d::harris_damping_time));
  return {{"bodies", static_cast<double>(read_if_present(r, d::final_speed).size()), "1", "bodies drifted"},
          {"min_final_speed", speed.first, "m/s", "the slowest body's speed relative to the LSR at the age"},
          {"max_final_speed", speed.second, "m/s", "the fastest body's speed relative to the LSR at the age"},
          {"min_harris_damping_time", harris.first, "s", "the shortest tumbling damping time (Harris)"}};
}

std::vector<Headline> outgassing_headlines(const ArtifactReader& r) {
  namespace o = outgassing_artifact;
  const std::vector<std::string> verdicts =
      r.has(o::verdict.name) ? r.read_strings(o::verdict.name) : std::vector<std::string>{};
  const auto sufficient = std::count_if(verdicts.begin(), verdicts.end(),
                                        [](const std::string& v) { return v.rfind("sufficient", 0) == 0; });
  std::vector<Headline> out = {
      {"bodies", static_cast<double>(verdicts.size()), "1", "bodies checked"},
      {"sufficient_bodies", static_cast<double>(sufficient), "1", "bodies whose verdict is sufficient"},
      {"min_rate_margin", finite_extremes(read_if_present(r, o::minimum_rate_margin_span)).first, "1",
       "the smallest min Q_max/Q_req over the observation span"},
      {"min_inventory_margin", finite_extremes(read_if_present(r, o::inventory_margin)).first, "1",
       "the smallest inventory / required mass"}};
  if (r.has(o::model_minimum_rate_margin.name))  // thermal effect ice_retreat
    out.push_back({"min_model_rate_margin", finite_extremes(read_if_present(r, o::model_minimum_rate_margin)).first, "1",
                   "the smallest min Q/Q_req of the receding ice table (ice_retreat)"});
  return out;
}

}  // namespace tidalfrag::dynamics
