#pragma once
// The contracts of drift.h5 (schema tidalfrag.drift) and outgassing.h5 (schema
// tidalfrag.outgassing), written by the drift and outgassing stages
// (dynamics/drift_stage.cpp, dynamics/outgassing_stage.cpp) and read by the pipeline
// (docs/artifacts.md). Header-only, core only.
#include "core/schema.hpp"

// The body columns drift.h5 and outgassing.h5 share, one row per body.
namespace tidalfrag::body_columns {

inline const DatasetSpec fragment_index{"bodies/fragment_index", "1", "row in dem.h5 fragments/, -1: scene body"};
inline const DatasetSpec a{"bodies/a", "m", "longest semi-axis"};
inline const DatasetSpec b{"bodies/b", "m", "intermediate semi-axis"};
inline const DatasetSpec c{"bodies/c", "m", "shortest semi-axis"};
inline const DatasetSpec density{"bodies/density", "kg/m^3", "bulk density"};

}  // namespace tidalfrag::body_columns

namespace tidalfrag::drift_artifact {

inline const DatasetSpec time{"time", "s", "output times since ejection"};
inline const DatasetSpec speed{"bodies/speed", "m/s", "speed relative to the LSR, n_bodies x n_time"};
inline const DatasetSpec final_speed{"bodies/final_speed", "m/s", "speed relative to the LSR at the age"};
inline const DatasetSpec terminal_speed_gas_drag{"bodies/terminal_speed_gas_drag", "m/s",
                                                 "closed form, averaged medium"};
inline const DatasetSpec terminal_speed_alfven{"bodies/terminal_speed_alfven", "m/s", "closed form, averaged medium"};
inline const DatasetSpec harris_damping_time{"bodies/harris_damping_time", "s", "Harris (1994) tumbling damping"};
inline const DatasetSpec age{"age", "s", "time integrated since ejection"};
inline const DatasetSpec stellar_dispersion_at_age{"stellar_dispersion_at_age", "m/s",
                                                   "v_d(age) = v_d0 (age/tau_d0)^(1/2)"};

inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.drift", 1, {time, speed}, {}, {}};
  return s;
}

}  // namespace tidalfrag::drift_artifact

namespace tidalfrag::outgassing_artifact {

inline const DatasetSpec verdict{"bodies/verdict", "1", "verdict with the numbers that decided it"};

inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.outgassing", 1, {verdict}, {}, {}};
  return s;
}

}  // namespace tidalfrag::outgassing_artifact
