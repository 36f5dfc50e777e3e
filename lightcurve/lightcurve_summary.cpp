#include "lightcurve/lightcurve_summary.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "core/finite_extremes.hpp"
#include "lightcurve/schema/lightcurve_artifact.hpp"

namespace tidalfrag::lightcurve {

std::string lightcurve_summary(const ArtifactReader& r) {
  namespace l = lightcurve_artifact;
  std::ostringstream out;
  if (!r.has(l::fraction_match.name)) return "";
  const auto names = r.read_strings(l::name.name);
  const auto amp = r.read_doubles(l::fraction_amplitude.name);
  const auto match = r.read_doubles(l::fraction_match.name);
  const auto p50 = r.read_doubles(l::amplitude_p50.name);
  // One row per body in every column, checked before any is indexed.
  for (const auto& [name, size] : {std::pair{l::fraction_amplitude.name, amp.size()},
                                   std::pair{l::fraction_match.name, match.size()},
                                   std::pair{l::amplitude_p50.name, p50.size()}})
    if (size != names.size())
      throw ArtifactError(r.path().string() + ": dataset '" + name + "' holds " + std::to_string(size) +
                          " values for " + std::to_string(names.size()) + " bodies in '" + l::name.name +
                          "' (the file is damaged or was not written by tidalfrag; rerun the lightcurve stage)");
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

std::vector<Headline> lightcurve_headlines(const ArtifactReader& r) {
  namespace l = lightcurve_artifact;
  const auto largest = [](const std::vector<double>& v) { return finite_extremes(v).second; };
  return {{"bodies", static_cast<double>(read_if_present(r, l::fraction_match).size()), "1", "bodies observed"},
          {"max_fraction_amplitude", largest(read_if_present(r, l::fraction_amplitude)), "1",
           "the best P(amplitude like 'Oumuamua's) over the bodies"},
          {"max_fraction_match", largest(read_if_present(r, l::fraction_match)), "1",
           "the best P(amplitude and period like 'Oumuamua's) over the bodies"},
          {"max_median_amplitude", largest(read_if_present(r, l::amplitude_p50)), "mag",
           "the largest median peak-to-peak amplitude"}};
}

}  // namespace tidalfrag::lightcurve
