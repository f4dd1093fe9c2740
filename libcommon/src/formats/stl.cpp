// STL, ASCII and binary. The stored normal is ignored: the winding of the
// vertices decides the orientation. ASCII: one surface per solid, named by
// the solid (solids of the same name make one surface). Binary: one surface
// named after the file.
#include <cmath>
#include <iterator>
#include <sstream>

#include "geotet/model_io.hpp"
#include "reader_support.hpp"

namespace geotet {

using namespace formats;

namespace {

constexpr std::size_t kBinaryHeaderSize = 84;  // 80 bytes of text, then a uint32 triangle count
constexpr std::size_t kBinaryTriangleSize = 50;

std::uint64_t binary_size_for(std::uint64_t triangle_count) {
  return kBinaryHeaderSize + kBinaryTriangleSize * triangle_count;
}

std::uint32_t declared_triangle_count(std::string_view data) {
  return static_cast<std::uint32_t>(ByteCursor(data.substr(80, 4), "").read_bits(4, false, "the triangle count"));
}

// A binary STL may start with "solid" too; only a size that fits the binary
// layout exactly, or bytes that are not text, tell them apart.
bool is_binary(std::string_view data) {
  if (data.size() >= kBinaryHeaderSize && binary_size_for(declared_triangle_count(data)) == data.size()) return true;
  const std::string_view start = trim(data.substr(0, 512));
  if (to_lower(start.substr(0, 5)) != "solid") return true;
  return std::any_of(start.begin(), start.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return byte < 32 && byte != '\n' && byte != '\r' && byte != '\t' && byte != '\f' && byte != '\v';
  });
}

void read_binary(std::string_view data, const std::string& label, const std::string& stem, SurfaceComplex& complex,
                 const ReadOptions& options) {
  ByteCursor cursor(data, label);
  cursor.need(kBinaryHeaderSize,
              "a binary STL's header (80 bytes and a triangle count; the file does not start with 'solid' as an ASCII "
              "STL does)");
  cursor.skip(80, "the header");
  const std::uint64_t triangle_count = cursor.read_bits(4, false, "the triangle count");
  if (binary_size_for(triangle_count) != data.size())
    cursor.fail_at(80, "binary STL header says " + std::to_string(triangle_count) +
                           " triangles, which need 84 + 50 x " + std::to_string(triangle_count) + " = " +
                           std::to_string(binary_size_for(triangle_count)) + " bytes, but the file has " +
                           std::to_string(data.size()) + " bytes (truncated, or not an STL file?)");
  checked_count(FixedLocation(label + ": byte 80"), static_cast<long long>(triangle_count), "triangle",
                options.max_elements);

  ComplexBuilder builder(complex);
  FileVertices vertices(builder, options.max_elements, 0);
  vertices.reserve(triangle_count);
  SurfaceFaces faces(builder, label, options.max_elements);
  faces.select(stem);
  for (std::uint64_t t = 0; t < triangle_count; ++t) {
    cursor.skip(12, "a triangle's normal");
    std::array<std::uint32_t, 3> corners{};
    for (std::uint32_t& corner : corners) {
      Point p{};
      for (double& coordinate : p) {
        const std::size_t at = cursor.offset();
        coordinate = ByteCursor::float_from_bits(cursor.read_bits(4, false, "a vertex coordinate"));
        if (!std::isfinite(coordinate))
          cursor.fail_at(at, "a vertex coordinate is not a finite number (NaN or infinite)");
      }
      corner = vertices.add(cursor, p);
    }
    faces.add_polygon(cursor, corners.data(), corners.size(), 0);
    cursor.skip(2, "a triangle's attribute");
  }
  faces.finish(FixedLocation(label));
}

void read_ascii(std::string text, const std::string& label, const std::string& stem, SurfaceComplex& complex,
                const ReadOptions& options) {
  std::istringstream in(std::move(text));
  TextReader reader(in, label);
  ComplexBuilder builder(complex);
  FileVertices vertices(builder, options.max_elements, 0);
  SurfaceFaces faces(builder, label, options.max_elements);
  // Where we are in solid / facet normal / outer loop / vertex x3 / endloop / endfacet / endsolid.
  enum class State { outside, in_solid, in_facet, in_loop, after_loop };
  State state = State::outside;
  std::uint32_t facet_line = 0;
  std::vector<std::uint32_t> corners;
  std::string_view line;
  while (next_content_line(reader, line, '\0')) {
    const std::vector<std::string_view> words = split_words(line);
    const std::string keyword = to_lower(words.front());
    switch (state) {
      case State::outside:
        if (keyword != "solid") reader.fail("expected 'solid <name>', found " + printable(words.front()));
        {
          const std::string_view name = trim(line.substr(5));
          faces.select(name.empty() ? stem : std::string(name));
        }
        state = State::in_solid;
        break;
      case State::in_solid:
        if (keyword == "endsolid") {
          state = State::outside;
        } else if (keyword == "facet") {
          facet_line = reader.line_number();
          state = State::in_facet;
        } else {
          reader.fail("expected 'facet normal nx ny nz' or 'endsolid', found " + printable(words.front()));
        }
        break;
      case State::in_facet:
        if (keyword != "outer" || words.size() != 2 || to_lower(words[1]) != "loop")
          reader.fail("expected 'outer loop', found " + printable(line));
        corners.clear();
        state = State::in_loop;
        break;
      case State::in_loop:
        if (keyword == "vertex") {
          corners.push_back(vertices.add(reader, parse_point(reader, words, 1)));
        } else if (keyword == "endloop") {
          faces.add_polygon(reader, corners.data(), corners.size(), facet_line);
          state = State::after_loop;
        } else {
          reader.fail("expected 'vertex x y z' or 'endloop', found " + printable(words.front()));
        }
        break;
      case State::after_loop:
        if (keyword != "endfacet") reader.fail("expected 'endfacet', found " + printable(words.front()));
        state = State::in_solid;
        break;
    }
  }
  if (state != State::outside) fail_truncated(reader, "'endsolid'");
  faces.finish(reader);
}

}  // namespace

void read_stl(std::istream& in, const std::string& label, const std::string& stem, SurfaceComplex& complex,
              const ReadOptions& options) {
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(label, "read error");
  if (data.empty()) fail_empty_file(label, "an STL file");
  if (is_binary(data))
    read_binary(data, label, stem, complex, options);
  else
    read_ascii(std::move(data), label, stem, complex, options);
}

}  // namespace geotet
