#pragma once
// The contract of lightcurve.h5 (schema tidalfrag.lightcurve), written by the
// light-curve stage (lightcurve/lightcurve_stage.cpp) and read by the pipeline
// (docs/artifacts.md). Header-only, core only.
#include "core/schema.hpp"

namespace tidalfrag::lightcurve_artifact {

inline const DatasetSpec name{"bodies/name", "1", "fragment_<row> or the ideal case's name"};
inline const DatasetSpec fraction_amplitude{"bodies/fraction_amplitude", "1", "draws with amplitude >= threshold"};
inline const DatasetSpec fraction_match{"bodies/fraction_match", "1", "draws with both"};
inline const DatasetSpec amplitude_p50{"bodies/amplitude_p50", "mag", "median amplitude over the draws"};

inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.lightcurve", 1, {}, {}, {}};
  return s;
}

}  // namespace tidalfrag::lightcurve_artifact
