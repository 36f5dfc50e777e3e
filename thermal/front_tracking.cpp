#include "thermal/front_tracking.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace tidalfrag::thermal {

std::vector<Species> paper_species() {
  return {{"H2O", 144.0}, {"CO2", 80.0}, {"CO", 28.0}, {"silicate_melt", 1600.0}};
}

double front_depth(const DepthGrid& grid, double Ts, const double* T, double threshold) {
  const std::size_t n = grid.size();
  if (T[n - 1] >= threshold) return grid.depth();
  // Deepest node at or above the threshold, scanning upwards; node -1 is the surface.
  long j = static_cast<long>(n) - 2;
  while (j >= 0 && T[j] < threshold) --j;
  double z_hi, v_hi;
  if (j < 0) {
    if (Ts < threshold) return 0.0;
    z_hi = 0.0;
    v_hi = Ts;
  } else {
    z_hi = grid.centre[j];
    v_hi = T[j];
  }
  const double z_lo = grid.centre[j + 1], v_lo = T[j + 1];
  const double f = (v_hi - threshold) / (v_hi - v_lo);
  return z_hi + f * (z_lo - z_hi);
}

DepthProbe make_probe(const DepthGrid& grid, double depth) {
  if (!(depth >= 0.0) || depth > grid.depth()) {
    std::ostringstream m;
    m << "thermal: output depth " << depth << " m lies outside the column [0, " << grid.depth()
      << " m]";
    throw std::invalid_argument(m.str());
  }
  DepthProbe p;
  p.depth = depth;
  const auto& c = grid.centre;
  if (depth <= c.front()) {
    p.above = -1;
    p.below = 0;
    p.weight_above = 1.0 - depth / c.front();
  } else if (depth >= c.back()) {
    p.above = static_cast<long>(c.size()) - 1;
    p.below = p.above;
    p.weight_above = 1.0;
  } else {
    const auto it = std::upper_bound(c.begin(), c.end(), depth);
    p.below = static_cast<long>(it - c.begin());
    p.above = p.below - 1;
    p.weight_above = (c[p.below] - depth) / (c[p.below] - c[p.above]);
  }
  return p;
}

double DepthProbe::temperature(double Ts, const double* T) const {
  const double up = above < 0 ? Ts : T[above];
  return weight_above * up + (1.0 - weight_above) * T[below];
}

void TemperatureEnvelope::update(double Ts, const double* T) {
  surface_max_ = std::max(surface_max_, Ts);
  for (std::size_t i = 0; i < cell_max_.size(); ++i) cell_max_[i] = std::max(cell_max_[i], T[i]);
}

}  // namespace tidalfrag::thermal
