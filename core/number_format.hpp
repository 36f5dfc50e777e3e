#pragma once
// Numbers in text a person reads (log lines, errors) and in files a person edits
// (scene.resolved.yaml): no "0.000000" for 3e-11, no "0.94999999999999996" for 0.95.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

namespace tidalfrag {

// The shortest text that reads back as exactly `v` (0.95 -> "0.95", 1e-10 -> "1e-10").
inline std::string shortest_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return r.ec == std::errc() ? std::string(buf, r.ptr) : std::to_string(v);
}

// `significant` significant digits, trailing zeros dropped (3.2e-11 -> "3.2e-11",
// 100.000000 -> "100").
inline std::string readable_number(double v, int significant = 4) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

// printf-style, for fixed layouts in summaries ("%.1f" -> "12.3").
inline std::string printf_number(double v, const char* spec = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

}  // namespace tidalfrag
