// Numbers as the mesher's messages write them, through the library's one
// formatter (text_format.hpp). Private to the mesher.
#pragma once

#include <string>

#include "../text_format.hpp"

namespace geotet::detail {

// Four significant digits: sizes and thicknesses in messages.
inline std::string format_number(double v) { return text_format::format_number(v, 4, text_format::NonFinite::c_style); }

// `digits` after the point: angles, seconds, gigabytes.
inline std::string format_fixed(double v, int digits) {
  return text_format::format_fixed(v, digits, text_format::NonFinite::c_style);
}

}  // namespace geotet::detail
