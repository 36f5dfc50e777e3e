#pragma once
// The contract of lightcurve.h5 (schema tidalfrag.lightcurve), written by the
// light-curve stage (lightcurve/lightcurve_stage.cpp) and read by the pipeline
// (docs/artifacts.md). Every dataset the file holds is named here once; datasets()
// lists them for the reference's test. Header-only, core only.
#include <vector>

#include "core/schema.hpp"

namespace tidalfrag::lightcurve_artifact {

// Scalars: the comparison's settings.
inline const DatasetSpec lambert_weight{"lambert_weight", "1", "w in S = (1 - w) mu0 mu / (mu0 + mu) + w mu0 mu"};
inline const DatasetSpec amplitude_threshold{"amplitude_threshold", "mag", "peak-to-peak amplitude a draw must reach"};
inline const DatasetSpec period_min{"period_min", "s", "dominant-period band, low end"};
inline const DatasetSpec period_max{"period_max", "s", "dominant-period band, high end"};

// The observing geometry, one row per sample.
inline const DatasetSpec geometry_time{"geometry/time", "s", "since the span start"};
inline const DatasetSpec geometry_julian_date{"geometry/julian_date", "d", "Julian date (0 for a fixed geometry)"};
inline const DatasetSpec geometry_heliocentric_distance{"geometry/heliocentric_distance", "m", "body-Sun distance"};
inline const DatasetSpec geometry_geocentric_distance{"geometry/geocentric_distance", "m", "body-Earth distance"};
inline const DatasetSpec geometry_phase_angle{"geometry/phase_angle", "rad", "Sun-body-observer angle"};
inline const DatasetSpec geometry_sun_direction{"geometry/sun_direction", "1",
                                                "unit vector body -> Sun, ecliptic J2000 (n_time x 3)"};
inline const DatasetSpec geometry_observer_direction{"geometry/observer_direction", "1",
                                                     "unit vector body -> Earth, ecliptic J2000 (n_time x 3)"};

// The bodies, one row per body (fragments first, then the ideal cases).
inline const DatasetSpec name{"bodies/name", "1", "fragment_<row> or the ideal case's name"};
inline const DatasetSpec source{"bodies/source", "1", "dem or ideal"};
inline const DatasetSpec fragment_index{"bodies/fragment_index", "1", "row in dem.h5 fragments/, -1 for ideal bodies"};
inline const DatasetSpec a{"bodies/a", "m", "semi-axes along the principal axes (ideal bodies: a = 1)"};
inline const DatasetSpec b{"bodies/b", "m", "intermediate semi-axis"};
inline const DatasetSpec c{"bodies/c", "m", "shortest semi-axis"};
inline const DatasetSpec rotation_mode{"bodies/rotation_mode", "1", "principal, short_axis, long_axis or isotropic"};
inline const DatasetSpec rotation_index{"bodies/rotation_index", "1", "Scheeres lambda of the rotation used"};
inline const DatasetSpec rotation_period{"bodies/rotation_period", "s", "P_psi = 4 K(k) / lambda_rate"};
inline const DatasetSpec precession_period{"bodies/precession_period", "s", "P_phi = 2 pi / <dphi/dt>"};
inline const DatasetSpec fraction_amplitude{"bodies/fraction_amplitude", "1", "draws with amplitude >= threshold"};
inline const DatasetSpec fraction_period{"bodies/fraction_period", "1", "draws with dominant period in the band"};
inline const DatasetSpec fraction_match{"bodies/fraction_match", "1", "draws with both"};
inline const DatasetSpec amplitude_p16{"bodies/amplitude_p16", "mag", "16th percentile of the amplitude over the draws"};
inline const DatasetSpec amplitude_p50{"bodies/amplitude_p50", "mag", "median amplitude over the draws"};
inline const DatasetSpec amplitude_p84{"bodies/amplitude_p84", "mag", "84th percentile of the amplitude over the draws"};
inline const DatasetSpec amplitude_max{"bodies/amplitude_max", "mag", "largest amplitude over the draws"};
// Per body and draw, and per body and sample.
inline const DatasetSpec draw_amplitude{"draws/amplitude", "mag", "peak-to-peak amplitude, n_bodies x n_draws"};
inline const DatasetSpec draw_dominant_period{"draws/dominant_period", "s",
                                              "2 / f of the highest periodogram peak, n_bodies x n_draws"};
inline const DatasetSpec curve_example{"curves/example", "mag", "reduced magnitude of draw 0, n_bodies x n_time"};
inline const DatasetSpec curve_deepest{"curves/deepest", "mag",
                                       "reduced magnitude of the draw of largest amplitude, n_bodies x n_time"};

namespace attr {
inline const AttributeSpec effects{"effects", "", "the active effects, comma-separated (lightcurve.effects)"};
inline const AttributeSpec geometry_kind{"geometry_kind", "",
                                         "oumuamua_2017: the 2017 orbit geometry; fixed: Sun along +x, the observer at geometry.phase_angle"};
inline const AttributeSpec scattering_law{"scattering_law", "",
                                          "mixed: Lommel-Seeliger and Lambert by lambert_weight; geometric: S = mu (lit, seen projected area)"};
}  // namespace attr

inline const std::vector<AttributeSpec>& attributes() {
  static const std::vector<AttributeSpec> list = {attr::effects, attr::geometry_kind, attr::scattering_law};
  return list;
}

inline const std::vector<DatasetSpec>& datasets() {
  static const std::vector<DatasetSpec> all = {
      lambert_weight, amplitude_threshold, period_min, period_max, geometry_time, geometry_julian_date,
      geometry_heliocentric_distance, geometry_geocentric_distance, geometry_phase_angle, geometry_sun_direction,
      geometry_observer_direction, name, source, fragment_index, a, b, c, rotation_mode, rotation_index,
      rotation_period, precession_period, fraction_amplitude, fraction_period, fraction_match, amplitude_p16,
      amplitude_p50, amplitude_p84, amplitude_max, draw_amplitude, draw_dominant_period, curve_example,
      curve_deepest};
  return all;
}

inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.lightcurve", 1, {}, {}, {}};
  return s;
}

}  // namespace tidalfrag::lightcurve_artifact
