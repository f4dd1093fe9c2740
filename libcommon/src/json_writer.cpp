#include "json_writer.hpp"

#include <algorithm>
#include <cstdio>

namespace geotet {

void JsonWriter::key(std::string_view k) {
  item();
  out_ << quoted(k) << ": ";
  after_key_ = true;
}

void JsonWriter::value(double v) {
  item();
  out_ << text_format::format_number(v, digits_, text_format::NonFinite::json_null);
}

void JsonWriter::value(bool v) {
  item();
  out_ << (v ? "true" : "false");
}

void JsonWriter::value(std::string_view s) {
  item();
  out_ << quoted(s);
}

void JsonWriter::value(const Point& p) {
  begin_array(Layout::one_line);
  for (double x : p) value(x);
  end_array();
}

void JsonWriter::null() {
  item();
  out_ << "null";
}

std::string JsonWriter::quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

void JsonWriter::open(char bracket, Layout layout) {
  item();
  out_ << bracket;
  stack_.push_back({layout});
}

void JsonWriter::close(char bracket) {
  const Level level = stack_.back();
  stack_.pop_back();
  if (level.has_items && level.layout == Layout::one_per_line) newline(lines_open());
  out_ << bracket;
  if (stack_.empty()) out_ << '\n';
}

void JsonWriter::item() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (stack_.empty()) return;
  Level& level = stack_.back();
  const bool first = !level.has_items;
  level.has_items = true;
  if (level.layout == Layout::one_per_line) {
    out_ << (first ? "" : ",");
    newline(lines_open());
  } else if (!first) {
    out_ << ',';
    if (wrap_)
      newline(lines_open() + 1);
    else
      out_ << ' ';
  }
  wrap_ = false;
}

void JsonWriter::newline(std::size_t level) { out_ << '\n' << std::string(2 * level, ' '); }

std::size_t JsonWriter::lines_open() const {
  return static_cast<std::size_t>(
      std::count_if(stack_.begin(), stack_.end(), [](const Level& l) { return l.layout == Layout::one_per_line; }));
}

}  // namespace geotet
