#include "pipeline/content_checks.hpp"

#include "core/artifact.hpp"
#include "core/schema.hpp"
#include "pipeline/registry.hpp"

namespace tidalfrag::pipeline {

void check_artifact_content(const std::filesystem::path& path) {
  ArtifactReader r(path);
  if (!r.has_attribute("/", "schema_name")) return;
  const KnownSchema known = find_schema(r.schema_name());
  if (known.contract && known.contract->schema) check_values(r, *known.contract->schema);
}

}  // namespace tidalfrag::pipeline
