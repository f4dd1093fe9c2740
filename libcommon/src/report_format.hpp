// Numbers and points as geo-validate's and geo-conform's text reports write
// them: 10 significant digits, "null" for what is no number (their JSON, by
// json_writer.hpp, spells it the same).
#pragma once

#include <string>

#include "geotet/model.hpp"
#include "text_format.hpp"

namespace geotet::report_format {

inline std::string num(double x, int digits = 10) {
  return text_format::format_number(x, digits, text_format::NonFinite::json_null);
}

inline std::string point_text(const Point& p) {
  return "(" + text_format::format_coordinates(p, 10, text_format::NonFinite::json_null, ", ") + ")";
}

}  // namespace geotet::report_format
