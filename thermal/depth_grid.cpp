#include "thermal/depth_grid.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tidalfrag::thermal {
namespace {

DepthGrid from_widths(std::vector<double> widths) {
  DepthGrid g;
  g.width = std::move(widths);
  g.face.assign(g.width.size() + 1, 0.0);
  g.centre.resize(g.width.size());
  for (std::size_t i = 0; i < g.width.size(); ++i) {
    g.face[i + 1] = g.face[i] + g.width[i];
    g.centre[i] = g.face[i] + 0.5 * g.width[i];
  }
  return g;
}

// Sum of n geometric widths w0 g^i.
double geometric_span(double w0, double g, std::size_t n) {
  if (std::abs(g - 1.0) < 1e-14) return w0 * static_cast<double>(n);
  return w0 * (std::pow(g, static_cast<double>(n)) - 1.0) / (g - 1.0);
}

// Widths w0 g^i until the column reaches `depth`; the last cell is trimmed, and a
// sliver shorter than half its predecessor is merged into it so no cell is tiny.
std::vector<double> widths_to_depth(double depth, double w0, double g, std::size_t max_cells) {
  std::vector<double> w;
  double z = 0.0, width = w0;
  while (z < depth * (1.0 - 1e-12)) {
    if (w.size() >= max_cells) break;
    double take = std::min(width, depth - z);
    if (!w.empty() && take < 0.5 * w.back()) {
      w.back() += take;
    } else {
      w.push_back(take);
    }
    z += take;
    width *= g;
  }
  return w;
}

}  // namespace

DepthGrid make_depth_grid(const DepthGridSpec& spec) {
  std::ostringstream msg;
  if (!(spec.depth > 0.0) || !std::isfinite(spec.depth)) {
    msg << "thermal grid: depth must be a positive length, got " << spec.depth << " m";
    throw std::invalid_argument(msg.str());
  }
  if (!(spec.first_cell > 0.0) || spec.first_cell > spec.depth) {
    msg << "thermal grid: first_cell must be in (0, depth = " << spec.depth << " m], got "
        << spec.first_cell << " m";
    throw std::invalid_argument(msg.str());
  }
  if (spec.growth && !(*spec.growth >= 1.0 && *spec.growth <= 2.0)) {
    msg << "thermal grid: growth must be in [1, 2], got " << *spec.growth;
    throw std::invalid_argument(msg.str());
  }
  constexpr std::size_t kMaxCells = 200000;

  if (spec.growth && spec.cells) {
    const double span = geometric_span(spec.first_cell, *spec.growth, *spec.cells);
    if (span < spec.depth * (1.0 - 1e-12)) {
      msg << "thermal grid: " << *spec.cells << " cells from first_cell " << spec.first_cell
          << " m with growth " << *spec.growth << " reach only " << span
          << " m, short of the depth L = " << spec.depth
          << " m; raise cells or growth, or give only one of them";
      throw std::invalid_argument(msg.str());
    }
    return from_widths(widths_to_depth(spec.depth, spec.first_cell, *spec.growth, *spec.cells));
  }
  if (spec.cells) {
    const std::size_t n = *spec.cells;
    if (n < 2 || n > kMaxCells) {
      msg << "thermal grid: cells must be in [2, " << kMaxCells << "], got " << n;
      throw std::invalid_argument(msg.str());
    }
    if (geometric_span(spec.first_cell, 1.0, n) > spec.depth) {
      msg << "thermal grid: " << n << " cells of at least first_cell " << spec.first_cell
          << " m overshoot the depth L = " << spec.depth << " m; use fewer cells";
      throw std::invalid_argument(msg.str());
    }
    // Bisection on the growth factor: span(g) is increasing in g.
    double lo = 1.0, hi = 2.0;
    if (geometric_span(spec.first_cell, hi, n) < spec.depth) {
      msg << "thermal grid: " << n << " cells from first_cell " << spec.first_cell
          << " m cannot reach L = " << spec.depth << " m even with growth 2; use more cells";
      throw std::invalid_argument(msg.str());
    }
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (geometric_span(spec.first_cell, mid, n) < spec.depth ? lo : hi) = mid;
    }
    std::vector<double> w(n);
    double width = spec.first_cell, z = 0.0;
    for (std::size_t i = 0; i < n; ++i, width *= hi) {
      w[i] = width;
      z += width;
    }
    w.back() -= z - spec.depth;  // absorb the bisection residual
    return from_widths(std::move(w));
  }
  const double g = spec.growth.value_or(1.05);
  auto w = widths_to_depth(spec.depth, spec.first_cell, g, kMaxCells);
  double z = 0.0;
  for (double x : w) z += x;
  if (z < spec.depth * (1.0 - 1e-12)) {
    msg << "thermal grid: first_cell " << spec.first_cell << " m with growth " << g
        << " needs more than " << kMaxCells << " cells to reach L = " << spec.depth
        << " m; raise growth or first_cell";
    throw std::invalid_argument(msg.str());
  }
  return from_widths(std::move(w));
}

DepthGrid make_uniform_grid(double depth, std::size_t cells) {
  if (!(depth > 0.0) || cells < 1) {
    throw std::invalid_argument("thermal grid: uniform grid needs depth > 0 and cells >= 1");
  }
  return from_widths(std::vector<double>(cells, depth / static_cast<double>(cells)));
}

}  // namespace tidalfrag::thermal
