#include "text_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace geotet::text_format {

std::string format_number(double v, int digits, NonFinite spelling) {
  if (!std::isfinite(v) && spelling != NonFinite::c_style) {
    if (spelling == NonFinite::json_null) return "null";
    if (std::isnan(v)) return "-";
    return v > 0 ? "inf" : "-inf";
  }
  char buffer[64];
  if (digits == kShortest) return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

std::string format_fixed(double v, int decimals, NonFinite spelling) {
  if (!std::isfinite(v) && spelling != NonFinite::c_style) return format_number(v, 1, spelling);
  const int length = std::snprintf(nullptr, 0, "%.*f", decimals, v);  // 1e300 has 301 digits
  std::string text(static_cast<std::size_t>(length) + 1, '\0');
  std::snprintf(text.data(), text.size(), "%.*f", decimals, v);
  text.pop_back();
  return text;
}

std::string format_coordinates(const Point& p, int digits, NonFinite spelling, const char* separator) {
  return format_number(p[0], digits, spelling) + separator + format_number(p[1], digits, spelling) + separator +
         format_number(p[2], digits, spelling);
}

}  // namespace geotet::text_format
