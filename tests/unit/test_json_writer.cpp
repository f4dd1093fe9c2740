// The reports' JSON writer and number formatter (libcommon/src/json_writer.hpp,
// text_format.hpp): escaping, the spellings of non-finite numbers, layouts.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "json_writer.hpp"
#include "text_format.hpp"

namespace {

using geotet::JsonWriter;
using geotet::text_format::format_coordinates;
using geotet::text_format::format_fixed;
using geotet::text_format::format_number;
using geotet::text_format::kShortest;
using geotet::text_format::NonFinite;
using Layout = JsonWriter::Layout;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(TextFormat, DigitsAndShortest) {
  EXPECT_EQ(format_number(0.1, 17, NonFinite::json_null), "0.10000000000000001");
  EXPECT_EQ(format_number(0.1, kShortest, NonFinite::json_null), "0.1");
  EXPECT_EQ(format_number(1.0 / 3, 6, NonFinite::dash), "0.333333");
  EXPECT_EQ(format_number(1e300 * 10, kShortest, NonFinite::json_null), "1e+301");
  EXPECT_EQ(format_number(-0.0, 10, NonFinite::json_null), "-0");
  EXPECT_EQ(format_coordinates({1, 2.5, -3}, 10, NonFinite::c_style, ", "), "1, 2.5, -3");
}

// The mesher's messages: digits after the point, at any magnitude.
TEST(TextFormat, Fixed) {
  EXPECT_EQ(format_fixed(12.3456, 2, NonFinite::c_style), "12.35");
  EXPECT_EQ(format_fixed(0.5, 0, NonFinite::c_style), "0");  // round half to even, as printf
  EXPECT_EQ(format_fixed(-1.25, 4, NonFinite::c_style), "-1.2500");
  EXPECT_EQ(format_fixed(1e300, 1, NonFinite::c_style).size(), 303u);  // 301 digits, the point, one decimal
  EXPECT_EQ(format_fixed(kInf, 2, NonFinite::c_style), "inf");
  EXPECT_EQ(format_fixed(kNaN, 2, NonFinite::dash), "-");
}

TEST(TextFormat, NonFiniteSpelledPerTarget) {
  for (int digits : {kShortest, 6, 17}) {
    EXPECT_EQ(format_number(kNaN, digits, NonFinite::json_null), "null");
    EXPECT_EQ(format_number(-kInf, digits, NonFinite::json_null), "null");
    EXPECT_EQ(format_number(kNaN, digits, NonFinite::dash), "-");
    EXPECT_EQ(format_number(kInf, digits, NonFinite::dash), "inf");
    EXPECT_EQ(format_number(-kInf, digits, NonFinite::dash), "-inf");
    EXPECT_EQ(format_number(kInf, digits, NonFinite::c_style), "inf");
    EXPECT_EQ(format_number(-kInf, digits, NonFinite::c_style), "-inf");
  }
  EXPECT_EQ(format_number(kNaN, 10, NonFinite::c_style), "nan");
}

TEST(JsonWriter, EscapesStrings) {
  EXPECT_EQ(JsonWriter::quoted("plain"), "\"plain\"");
  EXPECT_EQ(JsonWriter::quoted("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(JsonWriter::quoted("l1\nl2\tx\ry"), "\"l1\\nl2\\tx\\ry\"");
  EXPECT_EQ(JsonWriter::quoted(std::string("\x01\x1f", 2)), "\"\\u0001\\u001f\"");
  EXPECT_EQ(JsonWriter::quoted(std::string("nul\0end", 7)), "\"nul\\u0000end\"");
  EXPECT_EQ(JsonWriter::quoted("Sandstein \xc3\xa4 \x7f"), "\"Sandstein \xc3\xa4 \x7f\"");  // UTF-8 and DEL as they are
}

TEST(JsonWriter, NumbersAndNonFinite) {
  std::ostringstream out;
  JsonWriter j(out, kShortest);
  j.begin_array(Layout::one_line);
  j.value(0.1);
  j.value(kNaN);
  j.value(kInf);
  j.value(-kInf);
  j.value(std::size_t{18446744073709551615u});
  j.value(-7);
  j.value(true);
  j.null();
  j.value(geotet::Point{1, kNaN, 0.5});
  j.end_array();
  EXPECT_EQ(out.str(), "[0.1, null, null, null, 18446744073709551615, -7, true, null, [1, null, 0.5]]\n");
}

TEST(JsonWriter, NestsOneMemberALineAndOnOneLine) {
  std::ostringstream out;
  JsonWriter j(out, 17);
  j.begin_object();
  j.field("name", "a \"b\"");
  j.key("empty");
  j.begin_array();
  j.end_array();
  j.key("empty_object");
  j.begin_object(Layout::one_line);
  j.end_object();
  j.key("rows");
  j.begin_array();
  for (int i = 0; i < 2; ++i) {
    j.begin_object(Layout::one_line);
    j.field("i", i);
    j.key("list");
    j.begin_array();  // one member a line inside a one-line record: a level deeper
    j.value(0.5);
    j.end_array();
    j.end_object();
  }
  j.end_array();
  j.key("record");
  j.begin_object(Layout::one_line);
  j.field("first", 1);
  j.wrap();
  j.field("second", 2);
  j.end_object();
  j.end_object();
  EXPECT_EQ(out.str(),
            "{\n"
            "  \"name\": \"a \\\"b\\\"\",\n"
            "  \"empty\": [],\n"
            "  \"empty_object\": {},\n"
            "  \"rows\": [\n"
            "    {\"i\": 0, \"list\": [\n"
            "      0.5\n"
            "    ]},\n"
            "    {\"i\": 1, \"list\": [\n"
            "      0.5\n"
            "    ]}\n"
            "  ],\n"
            "  \"record\": {\"first\": 1,\n"
            "    \"second\": 2}\n"
            "}\n");
}

}  // namespace
