#pragma once
// Accuracy of an approximate gravity field against a reference (tests, benchmarks):
// per particle e_i = |a_i - a_ref,i| / |a_ref,i|, summarised as RMS and maximum.
// Particles whose reference acceleration is exactly zero are skipped.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace tidalfrag::dem {

struct ForceError {
  double rms = 0.0;
  double max = 0.0;
  std::size_t count = 0;  // particles compared
};

inline ForceError relative_force_error(const std::vector<double>& ax, const std::vector<double>& ay,
                                       const std::vector<double>& az, const std::vector<double>& ref_x,
                                       const std::vector<double>& ref_y, const std::vector<double>& ref_z) {
  ForceError e;
  double sum2 = 0.0;
  for (std::size_t i = 0; i < ref_x.size(); ++i) {
    const double ref = std::sqrt(ref_x[i] * ref_x[i] + ref_y[i] * ref_y[i] + ref_z[i] * ref_z[i]);
    if (ref == 0.0) continue;
    const double dx = ax[i] - ref_x[i], dy = ay[i] - ref_y[i], dz = az[i] - ref_z[i];
    const double rel = std::sqrt(dx * dx + dy * dy + dz * dz) / ref;
    sum2 += rel * rel;
    e.max = std::max(e.max, rel);
    ++e.count;
  }
  e.rms = e.count ? std::sqrt(sum2 / static_cast<double>(e.count)) : 0.0;
  return e;
}

}  // namespace tidalfrag::dem
