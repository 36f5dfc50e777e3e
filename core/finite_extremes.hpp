#pragma once
// The smallest and largest finite value of a column, NaN and NaN when it has none: the
// headline figures of a sweep's table (core/stage.hpp Headline) skip NaN and inf rows.
#include <cmath>
#include <utility>
#include <vector>

namespace tidalfrag {

inline std::pair<double, double> finite_extremes(const std::vector<double>& v) {
  double lo = std::nan(""), hi = std::nan("");
  for (const double x : v) {
    if (!std::isfinite(x)) continue;
    if (!(lo <= x)) lo = x;
    if (!(hi >= x)) hi = x;
  }
  return {lo, hi};
}

}  // namespace tidalfrag
