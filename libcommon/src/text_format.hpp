// Numbers as the reports and messages write them: one formatter, the digits a
// parameter and the values that are no number spelled for the target. Private
// to the library (report_format.hpp and quality_format.hpp fix the digits and
// the spelling of their reports; json_writer.hpp writes JSON with it).
#pragma once

#include <string>

#include "geotet/model.hpp"

namespace geotet::text_format {

// How NaN and the infinities read.
enum class NonFinite {
  json_null,  // "null": JSON has no such numbers (and geo-validate's, geo-conform's text)
  dash,       // "-" for NaN, "inf" and "-inf" (geo-quality's tables)
  c_style,    // as printf writes them: "nan", "inf", "-inf" (messages)
};

// As `digits`, the text that reads back as the same double, in the fewest digits.
constexpr int kShortest = 0;

// "%.*g" with `digits` significant digits, or the shortest exact text.
std::string format_number(double v, int digits, NonFinite spelling);
// "%.*f": `decimals` digits after the point (angles, seconds, gigabytes in messages).
std::string format_fixed(double v, int decimals, NonFinite spelling);
// The three coordinates, `separator` between them.
std::string format_coordinates(const Point& p, int digits, NonFinite spelling, const char* separator);

}  // namespace geotet::text_format
