#pragma once
// The fragment columns of dem.h5 that the dynamics stages use (docs/artifacts.md).
#include <filesystem>
#include <vector>

#include "core/artifact.hpp"
#include "dynamics/drift_settings.hpp"

namespace tidalfrag::dynamics {

struct FragmentRow {
  long long index = -1;  // row in dem.h5 fragments/ (-1: the scene's body)
  double mass = 0.0;     // kg
  double a = 0.0, b = 0.0, c = 0.0;  // m
  double density = 0.0;              // kg/m^3
  double v_infinity = 0.0;           // m/s
  bool escaping = false;
  double spin_period = 0.0;          // s (effective spin period)
};

// Reads dem.h5 (schema tidalfrag.dem) and keeps the rows the selection asks for.
// Throws ArtifactError when columns are missing, std::runtime_error when nothing
// is selected.
std::vector<FragmentRow> read_fragments(const std::filesystem::path& dem,
                                        const FragmentSelection& selection);

// The columns drift.h5 and outgassing.h5 share, one row per body:
// bodies/fragment_index, a, b, c and density (docs/artifacts.md).
void write_body_columns(ArtifactWriter& out, const std::vector<FragmentRow>& bodies);

}  // namespace tidalfrag::dynamics
