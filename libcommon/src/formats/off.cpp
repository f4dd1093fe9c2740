// OFF (Object File Format), ASCII: the OFF, COFF, NOFF and CNOFF headers.
// One vertex or face per line; normals and colors after the coordinates, and
// colors after a face's indices, are ignored. One surface named after the file.
#include "geotet/model_io.hpp"
#include "reader_support.hpp"

namespace geotet {

using namespace formats;

namespace {

std::vector<std::string_view> next_words(TextReader& reader, const std::string& expected) {
  std::string_view line;
  if (!next_content_line(reader, line, '#')) fail_truncated(reader, expected);
  return split_words(line);
}

}  // namespace

void read_off(std::istream& in, const std::string& label, const std::string& stem, SurfaceComplex& complex,
              const ReadOptions& options) {
  TextReader reader(in, label);
  std::string_view line;
  if (!next_content_line(reader, line, '#')) {
    if (reader.line_number() == 0) fail_empty_file(label, "an OFF file");
    fail_truncated(reader, "the header OFF");
  }
  std::vector<std::string_view> words = split_words(line);
  const std::string_view header = words.front();
  if (header != "OFF" && header != "COFF" && header != "NOFF" && header != "CNOFF")
    reader.fail("not an OFF file: expected the header OFF, COFF, NOFF or CNOFF, found " + printable(header));
  // The counts may follow the keyword on the same line.
  words.erase(words.begin());
  if (words.empty()) words = next_words(reader, "the counts 'vertices faces edges'");
  if (words.front() == "BINARY") reader.fail("binary OFF is not supported; convert the file to ASCII OFF");
  if (words.size() < 2 || words.size() > 3) reader.fail("expected the counts 'vertices faces edges'");
  const std::size_t vertex_count =
      checked_count(reader, parse_integer(reader, words[0], "the vertex count"), "vertex", options.max_elements);
  const std::size_t face_count =
      checked_count(reader, parse_integer(reader, words[1], "the face count"), "face", options.max_elements);

  ComplexBuilder builder(complex);
  FileVertices vertices(builder, options.max_elements, 0);
  vertices.reserve(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i) {
    words = next_words(reader, std::to_string(vertex_count) + " vertices, found " + std::to_string(i));
    vertices.add(reader, parse_point(reader, words, 0));
  }

  SurfaceFaces faces(builder, label, options.max_elements);
  faces.select(stem);
  std::vector<std::uint32_t> corners;
  for (std::size_t f = 0; f < face_count; ++f) {
    words = next_words(reader, std::to_string(face_count) + " faces, found " + std::to_string(f));
    const long long corner_count = parse_integer(reader, words[0], "the face's vertex count");
    check_polygon_size(reader, corner_count);
    if (static_cast<unsigned long long>(corner_count) > words.size() - 1)
      reader.fail("face declares " + std::to_string(corner_count) + " vertices but lists " +
                  std::to_string(words.size() - 1));
    corners.clear();
    for (long long k = 1; k <= corner_count; ++k)
      corners.push_back(vertices.id(reader, parse_integer(reader, words[k], "a vertex index")));
    faces.add_polygon(reader, corners.data(), corners.size(), reader.line_number());
  }
  faces.finish(reader);
}

}  // namespace geotet
