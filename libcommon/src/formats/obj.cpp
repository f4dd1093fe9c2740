// Wavefront OBJ: vertices and polygonal faces. `o NAME` and `g NAME` start a
// surface of that name (faces before any go to one named after the file); a
// name used again continues its surface. Texture coordinates, normals,
// materials, smoothing groups, lines and free-form geometry are ignored.
#include <array>

#include "geotet/model_io.hpp"
#include "reader_support.hpp"

namespace geotet {

using namespace formats;

namespace {

bool is_ignored_statement(std::string_view keyword) {
  static constexpr std::array<std::string_view, 36> kIgnored = {
      "vt",     "vn",     "vp",   "l",     "p",        "s",        "mg",         "usemtl",    "mtllib",
      "usemap", "maplib", "lod",  "bevel", "c_interp", "d_interp", "shadow_obj", "trace_obj", "ctech",
      "stech",  "cstype", "deg",  "bmat",  "step",     "curv",     "curv2",      "surf",      "parm",
      "trim",   "hole",   "scrv", "sp",    "end",      "con",      "call",       "csh",       "res"};
  return std::find(kIgnored.begin(), kIgnored.end(), keyword) != kIgnored.end();
}

// The vertex a face corner ("a", "a/b", "a//c", "a/b/c") refers to; negative
// indices count back from the last vertex read so far.
std::uint32_t corner_vertex(const TextReader& reader, std::string_view corner, const FileVertices& vertices) {
  const long long index = parse_integer(reader, corner.substr(0, corner.find('/')), "a vertex index");
  if (index == 0)
    reader.fail("vertex index 0 is not valid (OBJ indices start at 1; negative ones count back from the last vertex)");
  if (index > 0) return vertices.id(reader, index, " before this line");
  const long long absolute = static_cast<long long>(vertices.size()) + 1 + index;
  if (absolute < 1)
    reader.fail("face refers to vertex " + std::to_string(index) + " (counting back from the last), the file has " +
                std::to_string(vertices.size()) + " before this line");
  return vertices.id(reader, absolute);
}

}  // namespace

void read_obj(std::istream& in, const std::string& label, const std::string& stem, SurfaceComplex& complex,
              const ReadOptions& options) {
  TextReader reader(in, label);
  ComplexBuilder builder(complex);
  FileVertices vertices(builder, options.max_elements, 1);
  SurfaceFaces faces(builder, label, options.max_elements);
  faces.select(stem);
  std::vector<std::uint32_t> corners;
  std::string_view line;
  while (next_content_line(reader, line, '#')) {
    const std::vector<std::string_view> words = split_words(line);
    const std::string_view keyword = words.front();
    if (keyword == "v") {
      vertices.add(reader, parse_point(reader, words, 1));  // a w or a vertex color may follow
    } else if (keyword == "f") {
      corners.clear();
      for (std::size_t k = 1; k < words.size(); ++k) corners.push_back(corner_vertex(reader, words[k], vertices));
      faces.add_polygon(reader, corners.data(), corners.size(), reader.line_number());
    } else if (keyword == "o" || keyword == "g") {
      const std::string_view name = trim(line.substr(keyword.size()));
      faces.select(name.empty() ? stem : std::string(name));
    } else if (!is_ignored_statement(keyword)) {
      reader.fail("unknown OBJ statement " + printable(keyword) + " (is this an OBJ file?)");
    }
  }
  if (reader.line_number() == 0) fail_empty_file(label, "an OBJ file");
  faces.finish(reader);
}

}  // namespace geotet
