// Numbers as the mesher's messages write them. Private to the mesher.
#pragma once

#include <ios>
#include <sstream>
#include <string>

namespace geotet::detail {

// Four significant digits: sizes and thicknesses in messages.
inline std::string format_number(double v) {
  std::ostringstream out;
  out.precision(4);
  out << v;
  return out.str();
}

// `digits` after the point: angles, seconds, gigabytes.
inline std::string format_fixed(double v, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << v;
  return out.str();
}

}  // namespace geotet::detail
