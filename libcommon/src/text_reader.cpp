#include "geotet/text_reader.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace geotet {

TextReader::TextReader(std::istream& in, std::string file_label) : in_(in), file_(std::move(file_label)) {}

bool TextReader::next_line() {
  if (!std::getline(in_, line_)) return false;
  ++line_number_;
  if (progress_) progress_->update(bytes_read_ += line_.size() + 1, total_bytes_);
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  return true;
}

void TextReader::show_progress(const ProgressCallback& callback, std::string phase, std::uint64_t total_bytes) {
  if (!callback || total_bytes == 0) return;
  total_bytes_ = total_bytes;
  progress_.emplace(callback, std::move(phase));
}

std::string TextReader::where() const { return file_ + ":" + std::to_string(line_number_); }

void TextReader::fail(const std::string& message) const { throw ParseError(where(), message); }

std::vector<std::string_view> split_words(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) words.push_back(text.substr(start, i - start));
  }
  return words;
}

namespace {
std::string printable_impl(std::string_view word) {
  std::string shown(word.substr(0, 40));
  if (word.size() > 40) shown += "...";
  // Binary garbage would garble the terminal.
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + shown + "'";
}
}  // namespace

std::string printable(std::string_view word) { return printable_impl(word); }

double parse_double(const TextReader& reader, std::string_view word, const char* what) {
  double value = 0;
  const char* first = word.data();
  const char* last = word.data() + word.size();
  if (first != last && *first == '+') ++first;  // from_chars rejects a leading '+'
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || word.empty())
    reader.fail(std::string("expected a number for ") + what + ", found " + printable(word));
  if (!std::isfinite(value))
    reader.fail(std::string(what) + " is " + printable(word) + "; coordinates must be finite numbers");
  return value;
}

long long parse_integer(const TextReader& reader, std::string_view word, const char* what) {
  long long value = 0;
  const char* first = word.data();
  const char* last = word.data() + word.size();
  if (first != last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) reader.fail(std::string(what) + " " + printable(word) + " is out of range");
  if (ec != std::errc() || ptr != last || word.empty())
    reader.fail(std::string("expected an integer for ") + what + ", found " + printable(word));
  return value;
}

Point parse_point(const TextReader& reader, const std::vector<std::string_view>& words, std::size_t first) {
  if (words.size() < first + 3) reader.fail("expected three coordinates x y z");
  return {parse_double(reader, words[first], "x"), parse_double(reader, words[first + 1], "y"),
          parse_double(reader, words[first + 2], "z")};
}

std::string quote(std::string_view name) {
  std::string out = "\"";
  for (char c : name) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

bool xml_escape(std::string_view name, std::string& out) {
  bool exact = true;
  out.clear();
  const auto* s = reinterpret_cast<const unsigned char*>(name.data());
  const std::size_t n = name.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\t': out += "&#9;"; break;
        case '\n': out += "&#10;"; break;
        case '\r': out += "&#13;"; break;
        default:
          if (c < 0x20 || c == 0x7f)
            out += '_', exact = false;
          else
            out += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    // A well-formed UTF-8 sequence is copied; anything else is one '_' per byte.
    const std::size_t length = (c & 0xe0) == 0xc0 ? 2 : (c & 0xf0) == 0xe0 ? 3 : (c & 0xf8) == 0xf0 ? 4 : 0;
    bool ok = length != 0 && i + length <= n && !(c == 0xc0 || c == 0xc1 || c > 0xf4);
    for (std::size_t k = 1; ok && k < length; ++k) ok = (s[i + k] & 0xc0) == 0x80;
    if (ok) {
      out.append(name.substr(i, length));
      i += length;
    } else {
      out += '_', exact = false;
      ++i;
    }
  }
  return exact;
}

std::string xml_escape(std::string_view text) {
  std::string out;
  xml_escape(text, out);
  return out;
}

std::string parse_quoted(const TextReader& reader, std::string_view text, std::size_t& pos) {
  while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
  if (pos >= text.size() || text[pos] != '"') reader.fail("expected a name in double quotes");
  std::string out;
  for (++pos; pos < text.size(); ++pos) {
    char c = text[pos];
    if (c == '"') {
      ++pos;
      return out;
    }
    if (c == '\\' && pos + 1 < text.size()) {
      char e = text[++pos];
      out += e == 'n' ? '\n' : e;
      continue;
    }
    out += c;
  }
  reader.fail("name has no closing double quote");
}

NamedPoint parse_named_point(const std::string& text, const std::string& option) {
  NamedPoint np;
  std::string coords = text;
  const auto eq = text.rfind('=');
  if (eq != std::string::npos) {
    np.name = text.substr(0, eq);
    coords = text.substr(eq + 1);
  }
  for (char& c : coords)
    if (c == ',') c = ' ';
  std::istringstream in(coords);
  TextReader reader(in, option);
  std::vector<std::string_view> words;
  if (reader.next_line()) words = split_words(reader.line());
  if (words.size() != 3 || (eq != std::string::npos && np.name.empty()))
    throw Error(option + " " + text, "expected X,Y,Z or NAME=X,Y,Z");
  try {
    np.point = parse_point(reader, words, 0);
  } catch (const ParseError& e) {
    throw Error(option + " " + text, e.what());
  }
  return np;
}

std::string to_lower(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::string_view trim(std::string_view text) {
  std::size_t b = 0, e = text.size();
  while (b < e && (text[b] == ' ' || text[b] == '\t' || text[b] == '\r' || text[b] == '\n')) ++b;
  while (e > b && (text[e - 1] == ' ' || text[e - 1] == '\t' || text[e - 1] == '\r' || text[e - 1] == '\n')) --e;
  return text.substr(b, e - b);
}

}  // namespace geotet
