// Line-by-line reading of text formats with "file:line" in every error.
// Every text reader (GOCAD, OFF, OBJ, STL, PLY header, complex, Medit) uses it.
#pragma once

#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geotet/error.hpp"
#include "geotet/model.hpp"
#include "geotet/progress.hpp"

namespace geotet {

class TextReader {
 public:
  TextReader(std::istream& in, std::string file_label);

  // Reads the next line (without its end of line, '\r' stripped). False at end of file.
  bool next_line();
  std::string_view line() const { return line_; }
  std::uint32_t line_number() const { return line_number_; }
  const std::string& file() const { return file_; }
  std::string where() const;  // "file:line"

  [[noreturn]] void fail(const std::string& message) const;

  // Reports `phase` as the share of `total_bytes` read (0: unknown, nothing reported).
  void show_progress(const ProgressCallback& callback, std::string phase, std::uint64_t total_bytes);

 private:
  std::istream& in_;
  std::string file_;
  std::string line_;
  std::uint32_t line_number_ = 0;
  std::uint64_t bytes_read_ = 0, total_bytes_ = 0;
  std::optional<ThrottledProgress> progress_;
};

// A word as it may be shown in a message: quoted, cut to 40 characters, control bytes as '?'.
std::string printable(std::string_view word);

// Splits on blanks (space, tab); views into `text`.
std::vector<std::string_view> split_words(std::string_view text);

// Strict number parsing; these throw ParseError at reader.where() naming the
// offending word and what was expected.
double parse_double(const TextReader& reader, std::string_view word, const char* what);
long long parse_integer(const TextReader& reader, std::string_view word, const char* what);
// A finite coordinate triple from words[first..first+2].
Point parse_point(const TextReader& reader, const std::vector<std::string_view>& words, std::size_t first);

// Names in our formats are written in double quotes, with \" and \\ escaped.
std::string quote(std::string_view name);
// Text for XML (element text or attribute values): & < > " escaped, tab and
// line ends as character references; bytes XML cannot carry (other control
// characters, invalid UTF-8) become '_', and then it returns false.
bool xml_escape(std::string_view text, std::string& out);
std::string xml_escape(std::string_view text);
// Reads a quoted name starting at text[pos] (after blanks); advances pos past it.
std::string parse_quoted(const TextReader& reader, std::string_view text, std::size_t& pos);

// "X,Y,Z" or "NAME=X,Y,Z" (commas or blanks between coordinates), as given to
// `option`; throws Error naming the option and the expected form.
NamedPoint parse_named_point(const std::string& text, const std::string& option);

// Lower-cases ASCII.
std::string to_lower(std::string_view text);
// Trims blanks at both ends.
std::string_view trim(std::string_view text);

}  // namespace geotet
