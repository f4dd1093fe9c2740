// What the mesh-format readers (OFF, OBJ, STL, PLY, VTK) share: counts and
// vertex indices checked before they are trusted, polygons fanned into
// triangles, faces gathered by surface name, and a cursor over binary data
// that knows its byte offset.
//
// Checks report through a Location: any type with
// `[[noreturn]] void fail(const std::string&) const` that throws a ParseError
// where the reader is (TextReader: "file:line", ByteCursor: "file: byte N",
// FixedLocation: whatever it was given).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "geotet/error.hpp"
#include "geotet/model.hpp"
#include "geotet/text_reader.hpp"

namespace geotet::formats {

class FixedLocation {
 public:
  explicit FixedLocation(std::string where) : where_(std::move(where)) {}
  [[noreturn]] void fail(const std::string& message) const { throw ParseError(where_, message); }

 private:
  std::string where_;
};

// Reserving for a count read from a file: never more than a modest number up
// front, so a hostile count cannot make a huge allocation.
inline std::size_t reserve_hint(std::size_t declared) { return std::min<std::size_t>(declared, std::size_t{1} << 20); }

// A count read from a file (`what` is e.g. "vertex"): not negative, not above the limit.
template <class Location>
std::size_t checked_count(const Location& at, long long count, const std::string& what, std::size_t max_elements) {
  if (count < 0) at.fail(what + " count " + std::to_string(count) + " is negative");
  if (static_cast<unsigned long long>(count) > max_elements)
    at.fail(what + " count " + std::to_string(count) + " exceeds the limit of " + std::to_string(max_elements) +
            " (--max-elements; is the file corrupt?)");
  return static_cast<std::size_t>(count);
}

// A vertex index as the file writes it (counted from `first_index`, 0 or 1)
// checked against `count`, the vertices the file has; returns it counted from 0.
// `count_note` qualifies the count where the format only sees earlier vertices.
template <class Location>
std::size_t checked_vertex_index(const Location& at, long long index, std::size_t count, int first_index,
                                 const char* count_note = "") {
  const long long from_zero = index - first_index;
  if (from_zero < 0 || static_cast<unsigned long long>(from_zero) >= count)
    at.fail("face refers to vertex " + std::to_string(index) + ", the file has " + std::to_string(count) + count_note +
            " (indices start at " + std::to_string(first_index) + ")");
  return static_cast<std::size_t>(from_zero);
}

template <class Location>
void check_polygon_size(const Location& at, long long corner_count) {
  if (corner_count < 3) at.fail("a face needs at least 3 vertices, this one has " + std::to_string(corner_count));
}

[[noreturn]] inline void fail_empty_file(const std::string& label, const char* format) {
  throw ParseError(label, std::string("the file is empty; expected ") + format);
}

[[noreturn]] inline void fail_truncated(const TextReader& reader, const std::string& expected) {
  reader.fail("unexpected end of file; expected " + expected + " (is the file truncated?)");
}

// The next line with content, trimmed, with any `comment` character and what
// follows it removed (pass '\0' for formats without comments). False at end of file.
inline bool next_content_line(TextReader& reader, std::string_view& content, char comment) {
  while (reader.next_line()) {
    std::string_view line = reader.line();
    if (comment != '\0') line = line.substr(0, line.find(comment));
    line = trim(line);
    if (!line.empty()) {
      content = line;
      return true;
    }
  }
  return false;
}

// The vertices of one file, in file order, as ids in the complex. Every vertex
// goes through the builder (welded, and kept even when no face uses it).
class FileVertices {
 public:
  FileVertices(ComplexBuilder& builder, std::size_t max_elements, int first_index)
      : builder_(builder), max_elements_(max_elements), first_index_(first_index) {}

  void reserve(std::size_t declared) { ids_.reserve(reserve_hint(declared)); }
  std::size_t size() const { return ids_.size(); }

  template <class Location>
  std::uint32_t add(const Location& at, const Point& p) {
    if (ids_.size() >= max_elements_)
      at.fail("more than " + std::to_string(max_elements_) + " vertices, the limit (is the file corrupt?)");
    ids_.push_back(builder_.add_vertex(p));
    return ids_.back();
  }

  // The complex id of the vertex the file calls `index`.
  template <class Location>
  std::uint32_t id(const Location& at, long long index, const char* count_note = "") const {
    return ids_[checked_vertex_index(at, index, ids_.size(), first_index_, count_note)];
  }

 private:
  ComplexBuilder& builder_;
  std::vector<std::uint32_t> ids_;
  std::size_t max_elements_;
  int first_index_;
};

// Faces gathered by surface name: selecting a name used before continues its
// surface. finish() adds the surfaces that got faces to the complex, in the
// order their names were first selected, so an empty group makes no surface.
class SurfaceFaces {
 public:
  SurfaceFaces(ComplexBuilder& builder, std::string source, std::size_t max_elements)
      : builder_(builder), source_(std::move(source)), max_elements_(max_elements) {}

  void select(const std::string& name) {
    auto [it, inserted] = by_name_.emplace(name, pending_.size());
    if (inserted) pending_.push_back({name, {}, {}});
    current_ = it->second;
  }

  // A face by complex vertex ids: a triangle as it is, a larger polygon as a
  // fan from its first corner (counted in fanned_polygons()). `source_line`
  // is the face's line in a text file, 0 for binary formats.
  template <class Location>
  void add_polygon(const Location& at, const std::uint32_t* corners, std::size_t corner_count,
                   std::uint32_t source_line) {
    check_polygon_size(at, static_cast<long long>(corner_count));
    if (corner_count - 2 > max_elements_ - std::min(max_elements_, triangle_count_))
      at.fail("more than " + std::to_string(max_elements_) + " triangles, the limit (is the file corrupt?)");
    if (pending_.empty()) select("surface");
    PendingSurface& surface = pending_[current_];
    for (std::size_t k = 1; k + 1 < corner_count; ++k) {
      surface.triangles.push_back({corners[0], corners[k], corners[k + 1]});
      if (source_line != 0) {
        surface.source_lines.resize(surface.triangles.size() - 1, 0);
        surface.source_lines.push_back(source_line);
      }
    }
    triangle_count_ += corner_count - 2;
    if (corner_count > 3) ++fanned_polygons_;
  }

  std::size_t triangle_count() const { return triangle_count_; }
  std::size_t fanned_polygons() const { return fanned_polygons_; }

  // Moves the gathered faces into the complex; a file without any face fails at `at`.
  template <class Location>
  void finish(const Location& at) {
    if (triangle_count_ == 0) at.fail("the file has no faces; expected a triangulated surface");
    for (PendingSurface& pending : pending_) {
      if (pending.triangles.empty()) continue;
      builder_.begin_surface(pending.name, SurfaceKind::unknown, source_);
      Part& part = builder_.begin_part();
      if (!pending.source_lines.empty()) pending.source_lines.resize(pending.triangles.size(), 0);
      part.triangles = std::move(pending.triangles);
      part.source_lines = std::move(pending.source_lines);
    }
    pending_.clear();
    by_name_.clear();
  }

 private:
  struct PendingSurface {
    std::string name;
    std::vector<Triangle> triangles;
    std::vector<std::uint32_t> source_lines;
  };
  ComplexBuilder& builder_;
  std::string source_;
  std::size_t max_elements_;
  std::vector<PendingSurface> pending_;
  std::unordered_map<std::string, std::size_t> by_name_;
  std::size_t current_ = 0;
  std::size_t triangle_count_ = 0;
  std::size_t fanned_polygons_ = 0;
};

// Reads binary data; every failure names the byte offset in the file
// ("model.stl: byte 684"). `data_offset` is where `data` starts in the file.
class ByteCursor {
 public:
  ByteCursor(std::string_view data, std::string label, std::size_t data_offset = 0)
      : data_(data), label_(std::move(label)), data_offset_(data_offset) {}

  std::size_t offset() const { return data_offset_ + pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }

  [[noreturn]] void fail(const std::string& message) const { fail_at(offset(), message); }
  [[noreturn]] void fail_at(std::size_t file_offset, const std::string& message) const {
    throw ParseError(label_ + ": byte " + std::to_string(file_offset), message);
  }

  // A Location at an offset already read past, e.g. where a value started.
  struct At {
    const ByteCursor& cursor;
    std::size_t file_offset;
    [[noreturn]] void fail(const std::string& message) const { cursor.fail_at(file_offset, message); }
  };
  At at(std::size_t file_offset) const { return {*this, file_offset}; }

  // Fails unless `size` more bytes are there; `what` names what they hold.
  void need(std::size_t size, const std::string& what) const {
    if (size > remaining())
      fail("unexpected end of data: " + what + " needs " + std::to_string(size) + " bytes, " +
           std::to_string(remaining()) + " remain (is the file truncated?)");
  }

  void skip(std::size_t size, const std::string& what) {
    need(size, what);
    pos_ += size;
  }

  // An unsigned integer of `size` bytes (1 to 8) in the given byte order; the
  // callers reinterpret the bits as the declared type.
  std::uint64_t read_bits(std::size_t size, bool big_endian, const std::string& what) {
    need(size, what);
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < size; ++i) {
      const auto byte = static_cast<std::uint64_t>(static_cast<unsigned char>(data_[pos_ + i]));
      bits |= byte << (8 * (big_endian ? size - 1 - i : i));
    }
    pos_ += size;
    return bits;
  }

  static float float_from_bits(std::uint64_t bits) {
    const auto narrow = static_cast<std::uint32_t>(bits);
    float value;
    std::memcpy(&value, &narrow, sizeof value);
    return value;
  }
  static double double_from_bits(std::uint64_t bits) {
    double value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }

 private:
  std::string_view data_;
  std::string label_;
  std::size_t data_offset_;
  std::size_t pos_ = 0;
};

}  // namespace geotet::formats
