#include "dem/flyby/fragments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "dem/schema/dem_artifact.hpp"

namespace tidalfrag::dem {
namespace {

// Union-find with path halving and union by index (the smaller root wins), so the
// partition and the root of every set do not depend on the order of the unions.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  bool unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (b < a) std::swap(a, b);
    parent_[b] = a;
    return true;
  }

 private:
  std::vector<std::size_t> parent_;
};

// Labels 0 .. n-1 numbered by the first particle of each set.
std::vector<std::int64_t> compact_labels(DisjointSets& sets, std::size_t n, std::size_t* count) {
  std::vector<std::int64_t> root_label(n, -1), labels(n);
  std::int64_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = sets.find(i);
    if (root_label[r] < 0) root_label[r] = next++;
    labels[i] = root_label[r];
  }
  *count = static_cast<std::size_t>(next);
  return labels;
}

// 21 bits per axis; distant cells may share a key, which only adds candidates that
// the distance test then rejects.
std::uint64_t cell_key(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  const std::uint64_t m = (1u << 21) - 1u;
  return (static_cast<std::uint64_t>(ix) & m) | ((static_cast<std::uint64_t>(iy) & m) << 21) |
         ((static_cast<std::uint64_t>(iz) & m) << 42);
}

struct GroupMoments {
  std::vector<double> mass;
  std::vector<Eigen::Vector3d> position, velocity;  // mass-weighted means
};

GroupMoments group_moments(const ParticleArrays& p, const std::vector<std::int64_t>& labels,
                           std::size_t n_groups) {
  GroupMoments g;
  g.mass.assign(n_groups, 0.0);
  g.position.assign(n_groups, Eigen::Vector3d::Zero());
  g.velocity.assign(n_groups, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = static_cast<std::size_t>(labels[i]);
    g.mass[k] += p.mass[i];
    g.position[k] += p.mass[i] * Eigen::Vector3d(p.x[i], p.y[i], p.z[i]);
    g.velocity[k] += p.mass[i] * Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]);
  }
  for (std::size_t k = 0; k < n_groups; ++k) {
    g.position[k] /= g.mass[k];
    g.velocity[k] /= g.mass[k];
  }
  return g;
}

}  // namespace

std::vector<std::int64_t> touching_groups(const ParticleArrays& p, double link_fraction) {
  if (!(link_fraction >= 0.0))
    throw std::invalid_argument("touching_groups: link_fraction must be >= 0, got " +
                                std::to_string(link_fraction));
  const std::size_t n = p.size();
  if (n == 0) return {};
  const double r_max = *std::max_element(p.radius.begin(), p.radius.end());
  const double factor = 1.0 + link_fraction;
  const double h = 2.0 * r_max * factor;  // no linked pair spans more than one cell

  std::vector<std::int64_t> ix(n), iy(n), iz(n);
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  cells.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    ix[i] = static_cast<std::int64_t>(std::floor(p.x[i] / h));
    iy[i] = static_cast<std::int64_t>(std::floor(p.y[i] / h));
    iz[i] = static_cast<std::int64_t>(std::floor(p.z[i] / h));
    cells[cell_key(ix[i], iy[i], iz[i])].push_back(i);
  }

  DisjointSets sets(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(cell_key(ix[i] + dx, iy[i] + dy, iz[i] + dz));
          if (it == cells.end()) continue;
          for (std::size_t j : it->second) {
            if (j <= i) continue;
            const double ex = p.x[j] - p.x[i], ey = p.y[j] - p.y[i], ez = p.z[j] - p.z[i];
            const double link = factor * (p.radius[i] + p.radius[j]);
            if (ex * ex + ey * ey + ez * ez <= link * link) sets.unite(i, j);
          }
        }
  }
  std::size_t count = 0;
  return compact_labels(sets, n, &count);
}

std::size_t merge_bound_groups(const ParticleArrays& p, std::vector<std::int64_t>& labels,
                               double G, double star_gm, double distance) {
  std::size_t merges = 0;
  std::size_t n_groups =
      labels.empty() ? 0 : static_cast<std::size_t>(*std::max_element(labels.begin(), labels.end()) + 1);
  const double star_mass = star_gm / G;
  // A merge changes the pair energies of the merged group, so repeat to a fixed point.
  for (;;) {
    const GroupMoments g = group_moments(p, labels, n_groups);
    DisjointSets sets(n_groups);
    std::size_t round = 0;
    for (std::size_t a = 0; a < n_groups; ++a)
      for (std::size_t b = a + 1; b < n_groups; ++b) {
        const double d = (g.position[b] - g.position[a]).norm();
        const double m = g.mass[a] + g.mass[b];
        // Two-body energy per reduced mass: v^2/2 - G (m_a + m_b)/d.
        const double e = 0.5 * (g.velocity[b] - g.velocity[a]).squaredNorm() - G * m / d;
        if (e >= 0.0) continue;
        // A pair outside its Hill sphere is torn apart by the star whatever e says.
        if (star_gm > 0.0 && d > distance * std::cbrt(m / (3.0 * star_mass))) continue;
        if (sets.unite(a, b)) ++round;
      }
    if (round == 0) break;
    merges += round;
    std::size_t count = 0;
    const std::vector<std::int64_t> group_of = compact_labels(sets, n_groups, &count);
    for (auto& l : labels) l = group_of[static_cast<std::size_t>(l)];
    n_groups = count;
  }
  return merges;
}

OsculatingOrbit osculating_orbit(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double mu) {
  OsculatingOrbit o;
  const double rn = r.norm();
  o.energy = 0.5 * v.squaredNorm() - mu / rn;
  const Eigen::Vector3d h = r.cross(v);
  const Eigen::Vector3d e = v.cross(h) / mu - r / rn;
  o.eccentricity = e.norm();
  o.periastron_distance = h.squaredNorm() / (mu * (1.0 + o.eccentricity));
  return o;
}

std::vector<Fragment> analyse_fragments(const ParticleArrays& p,
                                        const std::vector<std::int64_t>& labels,
                                        std::size_t n_groups, const OrbitalFrame& frame) {
  std::vector<std::vector<SphereSample>> members(n_groups);
  for (std::size_t i = 0; i < p.size(); ++i) {
    SphereSample s;
    s.mass = p.mass[i];
    s.radius = p.radius[i];
    s.position = {p.x[i], p.y[i], p.z[i]};
    s.velocity = {p.vx[i], p.vy[i], p.vz[i]};
    s.spin = {p.wx[i], p.wy[i], p.wz[i]};
    members[static_cast<std::size_t>(labels[i])].push_back(s);
  }
  const double mu = frame.gravitational_parameter;
  const Eigen::Vector3d& R0 = frame.reference.position;
  const Eigen::Vector3d& V0 = frame.reference.velocity;
  const double R0n = R0.norm();
  const double escape = frame.planet.escape_energy();

  std::vector<Fragment> out(n_groups);
  for (std::size_t k = 0; k < n_groups; ++k) {
    Fragment& f = out[k];
    f.body = analyse_rigid_body(members[k]);
    const Eigen::Vector3d& x = f.body.centre_of_mass;
    const Eigen::Vector3d& u = f.body.velocity;
    // E' - E_0 from the offsets, so the ~1e11 J/kg kinetic and potential terms of the
    // reference orbit never cancel: V0.u + u^2/2 + mu (1/|R0| - 1/|R0 + x|), with
    // 1/|R0| - 1/|R0+x| = q / ((1 + s) s |R0|), s = sqrt(1 + q) (as in tidal_field).
    const double q = x.dot(2.0 * R0 + x) / (R0n * R0n);
    const double s = std::sqrt(1.0 + q);
    const double delta_e = V0.dot(u) + 0.5 * u.squaredNorm() + mu / R0n * q / ((1.0 + s) * s);
    f.orbital_energy = frame.reference_energy + delta_e;
    f.energy_change_fraction = frame.reference_energy != 0.0
                                   ? delta_e / std::abs(frame.reference_energy)
                                   : std::numeric_limits<double>::quiet_NaN();
    f.escaping = f.orbital_energy > escape;
    f.v_infinity = f.escaping ? std::sqrt(2.0 * (f.orbital_energy - escape)) : 0.0;
    const OsculatingOrbit o = osculating_orbit(R0 + x, V0 + u, mu);
    f.periastron_distance = o.periastron_distance;
    f.eccentricity = o.eccentricity;
  }
  return out;
}

FragmentCatalogue find_fragments(const ParticleArrays& p, const FragmentOptions& options,
                                 const OrbitalFrame& frame, double star_gm) {
  FragmentCatalogue cat;
  std::vector<std::int64_t> labels = touching_groups(p, options.link_fraction);
  if (options.merge_bound)
    merge_bound_groups(p, labels, options.G, star_gm, frame.reference.position.norm());
  const std::size_t n_groups =
      labels.empty() ? 0 : static_cast<std::size_t>(*std::max_element(labels.begin(), labels.end()) + 1);
  std::vector<Fragment> unsorted = analyse_fragments(p, labels, n_groups, frame);

  // Labels are numbered by first particle, so a stable sort on mass breaks ties by
  // the lowest particle index.
  std::vector<std::size_t> order(n_groups);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return unsorted[a].body.mass > unsorted[b].body.mass;
  });
  std::vector<std::int64_t> rank(n_groups);
  cat.fragments.reserve(n_groups);
  for (std::size_t r = 0; r < n_groups; ++r) {
    rank[order[r]] = static_cast<std::int64_t>(r);
    cat.fragments.push_back(unsorted[order[r]]);
  }
  cat.particle_fragment.resize(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    cat.particle_fragment[i] = rank[static_cast<std::size_t>(labels[i])];
  return cat;
}

std::vector<char> surface_particles(const ParticleArrays& p, const std::vector<std::int64_t>& labels,
                                    std::size_t n_groups) {
  const std::size_t n = p.size();
  std::vector<char> surface(n, 1);
  const GroupMoments g = group_moments(p, labels, n_groups);
  std::vector<std::size_t> count(n_groups, 0);
  for (std::size_t i = 0; i < n; ++i) ++count[static_cast<std::size_t>(labels[i])];
  std::vector<int> faces(n_groups, 0);
  std::vector<std::size_t> offset(n_groups + 1, 0);  // first bin of each group
  for (std::size_t k = 0; k < n_groups; ++k) {
    faces[k] = count[k] < 30 ? 0 : std::max(1, static_cast<int>(std::lround(0.63 * std::cbrt(double(count[k])))));
    offset[k + 1] = offset[k] + 6 * static_cast<std::size_t>(faces[k]) * faces[k];
  }
  // Cube-map bin of a direction: the dominant axis picks the face, the other two
  // components over it the cell.
  auto bin_of = [&](std::size_t i, double* extent) -> std::size_t {
    const auto k = static_cast<std::size_t>(labels[i]);
    const Eigen::Vector3d d = Eigen::Vector3d(p.x[i], p.y[i], p.z[i]) - g.position[k];
    *extent = d.norm() + p.radius[i];
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(d[a]) > std::abs(d[axis])) axis = a;
    const double m = std::abs(d[axis]) > 0 ? std::abs(d[axis]) : 1.0;
    const int face = 2 * axis + (d[axis] < 0 ? 1 : 0);
    const int f = faces[k];
    auto cell = [&](double u) { return std::min(f - 1, static_cast<int>((u / m + 1.0) * 0.5 * f)); };
    const int cu = cell(d[(axis + 1) % 3]), cv = cell(d[(axis + 2) % 3]);
    return offset[k] + (static_cast<std::size_t>(face) * f + cu) * f + cv;
  };
  std::vector<double> farthest(offset[n_groups], 0.0);
  std::vector<std::size_t> bin(n, 0);
  std::vector<double> extent(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (faces[static_cast<std::size_t>(labels[i])] == 0) continue;
    bin[i] = bin_of(i, &extent[i]);
    farthest[bin[i]] = std::max(farthest[bin[i]], extent[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (faces[static_cast<std::size_t>(labels[i])] == 0) continue;
    surface[i] = extent[i] >= farthest[bin[i]] - 2.0 * p.radius[i] ? 1 : 0;
  }
  return surface;
}

void write_fragment_table(ArtifactWriter& out, const std::vector<Fragment>& fragments, ExposureColumn exposure) {
  const std::size_t n = fragments.size();
  auto column = [&](auto get) {
    std::vector<double> v(n);
    for (std::size_t k = 0; k < n; ++k) v[k] = get(fragments[k]);
    return v;
  };
  auto vectors = [&](auto get) {
    Matrix m;
    m.rows = n;
    m.cols = 3;
    m.data.resize(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector3d v = get(fragments[k]);
      for (int c = 0; c < 3; ++c) m.data[3 * k + c] = v[c];
    }
    return m;
  };
  using F = const Fragment&;
  namespace d = dem_artifact;  // the dem.h5 contract: names, units, descriptions
  write(out, d::mass, column([](F f) { return f.body.mass; }));
  std::vector<std::int64_t> count(n), escaping(n);
  for (std::size_t k = 0; k < n; ++k) {
    count[k] = static_cast<std::int64_t>(fragments[k].body.count);
    escaping[k] = fragments[k].escaping ? 1 : 0;
  }
  write(out, d::count, count);
  write(out, d::a, column([](F f) { return f.body.a; }));
  write(out, d::b, column([](F f) { return f.body.b; }));
  write(out, d::c, column([](F f) { return f.body.c; }));
  write(out, d::b_over_a, column([](F f) { return f.body.b / f.body.a; }));
  write(out, d::c_over_a, column([](F f) { return f.body.c / f.body.a; }));
  write(out, d::bulk_density, column([](F f) { return f.body.bulk_density; }));
  write(out, d::spin, vectors([](F f) { return f.body.angular_velocity; }));
  write(out, d::effective_spin_period, column([](F f) { return f.body.effective_spin_period; }));
  write(out, d::dynamic_inertia, column([](F f) { return f.body.dynamic_inertia; }));
  write(out, d::rotation_index, column([](F f) { return f.body.rotation_index; }));
  write(out, d::orbital_energy, column([](F f) { return f.orbital_energy; }));
  write(out, d::energy_change_fraction, column([](F f) { return f.energy_change_fraction; }));
  write(out, d::escaping, escaping);
  write(out, d::v_infinity, column([](F f) { return f.v_infinity; }));
  write(out, d::periastron_distance, column([](F f) { return f.periastron_distance; }));
  write(out, d::eccentricity, column([](F f) { return f.eccentricity; }));
  if (exposure == ExposureColumn::written) write(out, d::exposure_time, column([](F f) { return f.exposure_time; }));
  write(out, d::centre_of_mass, vectors([](F f) { return f.body.centre_of_mass; }));
  write(out, d::velocity, vectors([](F f) { return f.body.velocity; }));
  write(out, d::principal_moments, vectors([](F f) { return f.body.principal_moments; }));

  // Rotation state for the light-curve stage (docs/artifacts.md, dem.h5): the principal
  // axes as a rotation matrix and the angular momentum about the centre of mass.
  Matrix axes;
  axes.rows = n;
  axes.cols = 9;
  axes.data.resize(9 * n);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Matrix3d R = fragments[k].body.principal_axes;
    if (R.determinant() < 0) R.col(2) = -R.col(2);  // an axis's sign is free: keep det R = +1
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) axes.data[9 * k + 3 * r + c] = R(r, c);
  }
  write(out, d::principal_axes, axes);
  write(out, d::angular_momentum, vectors([](F f) { return f.body.angular_momentum; }));
}

}  // namespace tidalfrag::dem
