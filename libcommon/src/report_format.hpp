// Numbers, points and strings as the reports write them (geo-validate's and
// geo-conform's text and JSON): one spelling for both.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "geotet/model.hpp"

namespace geotet::report_format {

// "%.*g"; "null" for NaN and infinities (JSON has no such numbers).
inline std::string num(double x, int digits = 10) {
  if (!std::isfinite(x)) return "null";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

inline std::string point_text(const Point& p) { return "(" + num(p[0]) + ", " + num(p[1]) + ", " + num(p[2]) + ")"; }
inline std::string json_point(const Point& p) {
  return "[" + num(p[0], 17) + ", " + num(p[1], 17) + ", " + num(p[2], 17) + "]";
}

// A JSON string literal, control characters escaped.
inline std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (unsigned char ch : text) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (ch < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", ch);
          out += buffer;
        } else {
          out += static_cast<char>(ch);
        }
    }
  }
  return out + "\"";
}

}  // namespace geotet::report_format
