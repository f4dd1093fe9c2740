// Numbers and names as geo-quality writes them, shared by its files
// (quality.cpp, quality_requirements.cpp, fidelity.cpp, quality_report.cpp,
// quality_svg.cpp). Private to the library.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "geotet/quality.hpp"
#include "text_format.hpp"

namespace geotet::quality_format {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kCountNames[3] = {"tetrahedra", "negative_volumes", "zero_volumes"};

inline std::size_t count_of(const GroupQuality& g, Count c) {
  switch (c) {
    case Count::tetrahedra: return g.tetrahedra;
    case Count::negative_volumes: return g.negative_volumes;
    case Count::zero_volumes: return g.zero_volumes;
  }
  return 0;
}

// "%.6g", with "-" for NaN and "inf" for infinities.
inline std::string num(double v, int digits = 6) {
  return text_format::format_number(v, digits, text_format::NonFinite::dash);
}

// The shortest text that reads back as the same double (for numbers the user wrote).
inline std::string shortest(double v) {
  return text_format::format_number(v, text_format::kShortest, text_format::NonFinite::dash);
}

inline std::string percent(double share) {
  if (std::isnan(share)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f%%", 100.0 * share);
  return buf;
}

inline std::string quoted_name(const std::string& name) { return name.empty() ? std::string() : " '" + name + "'"; }

// The smallest of 1, 2, 2.5, 5 times a power of ten that is >= x (x > 0).
inline double nice_ceiling(double x) {
  if (!(x > 0) || !std::isfinite(x)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= x * (1 - 1e-12)) return m * p;
  return 10 * p;
}

}  // namespace geotet::quality_format
