#pragma once
// A few lines of physics from each file the dem stages write, for `tidalfrag info`, the
// run summary and the report (the `summary` of their stage descriptors, core/stage.hpp).
#include <string>

#include <vector>

#include "core/artifact.hpp"
#include "core/stage.hpp"

namespace tidalfrag::dem {

std::string aggregate_summary(const ArtifactReader& aggregate);
// Headline counts use the fragment rule recorded in dem.h5 (core/fragment_rule.hpp).
std::string dem_summary(const ArtifactReader& dem);
std::string fragments_summary(const ArtifactReader& fragments);  // `tidalfrag fragments` tables
std::string snapshot_summary(const ArtifactReader& snapshot);
// The fragment table of a `tidalfrag fragments` file or dem.h5, one row a fragment
// (spheres, mass, axes and their ratios, escaping, v_inf, spin period), for
// `tidalfrag fragments --print`.
std::string fragment_table_text(const ArtifactReader& fragments);

// The sweep table's columns (core/stage.hpp Headline): the pile's size and whether it
// settled; the flyby's fragment counts, escaping and largest mass fractions, the most
// elongated fragment's c/a and the largest f_E, all over fragments by the fragment rule.
std::vector<Headline> aggregate_headlines(const ArtifactReader& aggregate);
std::vector<Headline> dem_headlines(const ArtifactReader& dem);

}  // namespace tidalfrag::dem
