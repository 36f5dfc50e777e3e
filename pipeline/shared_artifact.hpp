#pragma once
// Sweep points that differ only downstream (a thermal key swept over one flyby) make
// the very same upstream artifacts: a point takes a sibling's artifact that carries the
// cache key it would write, instead of recomputing it (docs/scenes.md, "Sweeps").
#include <filesystem>

namespace tidalfrag::pipeline {

// Puts `source` at `target` as a hard link made under a fresh temporary name beside
// `target` and renamed over it, so a link or file planted at `target` is replaced, never
// written through, and `target` is never half there. Where no hard link can be made
// (another file system, a file system without them) it copies. Throws
// ArtifactWriteError naming both files when neither works.
void link_artifact(const std::filesystem::path& source, const std::filesystem::path& target);

}  // namespace tidalfrag::pipeline
