// The one JSON writer of the reports (geo-validate, geo-conform, geo-quality):
// objects and arrays nest, strings are escaped, numbers go through
// text_format's formatter (non-finite ones are null). Each container is laid
// out one member a line, indented two spaces a level, or on one line; the
// reports mix the two so that a record stays on one line. Private to the library.
#pragma once

#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "geotet/model.hpp"
#include "text_format.hpp"

namespace geotet {

class JsonWriter {
 public:
  enum class Layout { one_per_line, one_line };

  // `digits`: significant digits of the doubles (text_format::kShortest: the fewest that read back exactly).
  JsonWriter(std::ostream& out, int digits) : out_(out), digits_(digits) {}

  void begin_object(Layout layout = Layout::one_per_line) { open('{', layout); }
  void end_object() { close('}'); }
  void begin_array(Layout layout = Layout::one_per_line) { open('[', layout); }
  void end_array() { close(']'); }
  // In a one-line container: the next member starts a new line, a level deeper.
  void wrap() { wrap_ = true; }

  void key(std::string_view k);
  void value(double v);
  template <typename T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  void value(T v) {
    item();
    out_ << v;
  }
  void value(bool v);
  void value(std::string_view s);
  void value(const char* s) { value(std::string_view(s)); }
  void value(const std::string& s) { value(std::string_view(s)); }
  void value(const Point& p);  // [x, y, z]
  void null();
  template <typename T>
  void field(std::string_view k, const T& v) {
    key(k);
    value(v);
  }

  // `text` as a JSON string literal, control characters escaped.
  static std::string quoted(std::string_view text);

 private:
  struct Level {
    Layout layout;
    bool has_items = false;
  };
  void open(char bracket, Layout layout);
  void close(char bracket);
  void item();  // the separator and line break before a value or key
  void newline(std::size_t level);
  std::size_t lines_open() const;  // open containers laid out one member a line

  std::ostream& out_;
  int digits_;
  std::vector<Level> stack_;
  bool after_key_ = false;
  bool wrap_ = false;
};

}  // namespace geotet
