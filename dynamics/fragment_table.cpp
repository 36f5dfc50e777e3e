#include "dynamics/fragment_table.hpp"

#include <sstream>
#include <stdexcept>

#include "core/artifact.hpp"
#include "core/fragment_rule.hpp"

namespace tidalfrag::dynamics {

std::vector<FragmentRow> read_fragments(const std::filesystem::path& dem,
                                        const FragmentSelection& selection) {
  ArtifactReader in(dem, "tidalfrag.dem", 1);
  const auto mass = in.read_doubles("fragments/mass");
  const auto a = in.read_doubles("fragments/a");
  const auto b = in.read_doubles("fragments/b");
  const auto c = in.read_doubles("fragments/c");
  const auto rho = in.read_doubles("fragments/bulk_density");
  const auto vinf = in.read_doubles("fragments/v_infinity");
  const auto esc = in.read_ints("fragments/escaping");
  const auto period = in.read_doubles("fragments/effective_spin_period");
  const std::size_t n = mass.size();
  for (const auto* col : {&a, &b, &c, &rho, &vinf, &period})
    if (col->size() != n)
      throw ArtifactError(dem.string() + ": fragments/ columns differ in length (mass has " +
                          std::to_string(n) + " rows)");
  if (esc.size() != n)
    throw ArtifactError(dem.string() + ": fragments/escaping has the wrong length");
  std::vector<FragmentRow> rows;
  for (const std::size_t i : select_fragment_rows(in, selection))  // core/fragment_rule.hpp
    rows.push_back({static_cast<long long>(i), mass[i], a[i], b[i], c[i], rho[i], vinf[i], esc[i] != 0, period[i]});
  if (rows.empty()) {
    std::ostringstream m;
    m << dem.string() << ": no fragment of " << n << " rows has >= " << fragment_min_spheres(in)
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
  out.write("bodies/fragment_index", index, "1", "row in dem.h5 fragments/, -1: scene body");
  out.write("bodies/a", a, "m", "longest semi-axis");
  out.write("bodies/b", b, "m", "intermediate semi-axis");
  out.write("bodies/c", c, "m", "shortest semi-axis");
  out.write("bodies/density", density, "kg/m^3", "bulk density");
}

}  // namespace tidalfrag::dynamics
