#include "dynamics/fragment_table.hpp"

#include <sstream>
#include <stdexcept>

#include "core/artifact.hpp"
#include "core/fragment_rule.hpp"
#include "dem/schema/dem_artifact.hpp"
#include "dynamics/schema/drift_artifact.hpp"

namespace tidalfrag::dynamics {

std::vector<FragmentRow> read_fragments(const std::filesystem::path& dem,
                                        const FragmentSelection& selection) {
  const ArtifactSchema& schema = dem_artifact::schema();
  ArtifactReader in(dem, schema.name, schema.version);
  const dem_artifact::FragmentTable t =
      dem_artifact::read_fragment_table(
      in, dem_artifact::shape_columns | dem_artifact::density_column | dem_artifact::motion_columns);
  std::vector<FragmentRow> rows;
  for (const std::size_t i : dem_artifact::select_rows(t, selection))
    rows.push_back({static_cast<long long>(i), t.mass[i], t.a[i], t.b[i], t.c[i], t.bulk_density[i],
                    t.v_infinity[i], t.escaping[i] != 0, t.effective_spin_period[i]});
  if (rows.empty()) {
    std::ostringstream m;
    m << dem.string() << ": no fragment of " << t.rows() << " rows has >= " << t.min_spheres
      << " spheres (flyby.fragments.min_spheres) and mass >= " << selection.minimum_mass
      << " kg" << (selection.escaping_only ? " and escapes" : "")
      << "; lower fragments.minimum_mass or set fragments.escaping_only: false";
    throw std::runtime_error(m.str());
  }
  return rows;
}

void write_body_columns(ArtifactWriter& out, const std::vector<FragmentRow>& bodies) {
  std::vector<std::int64_t> index;
  std::vector<double> a, b, c, density;
  for (const auto& f : bodies) {
    index.push_back(f.index);
    a.push_back(f.a);
    b.push_back(f.b);
    c.push_back(f.c);
    density.push_back(f.density);
  }
  write(out, body_columns::fragment_index, index);
  write(out, body_columns::a, a);
  write(out, body_columns::b, b);
  write(out, body_columns::c, c);
  write(out, body_columns::density, density);
}

}  // namespace tidalfrag::dynamics
