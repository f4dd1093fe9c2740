#include "geotet/medit.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <string_view>

#include "../buffered_writer.hpp"
#include "geotet/error.hpp"
#include "geotet/text_reader.hpp"

namespace geotet {

namespace {

// Medit is free-form: keywords and numbers may share lines or not. This walks
// the words of the file while keeping the line for messages, and collects the
// name comments GeoTet writes.
class MeditTokens {
 public:
  MeditTokens(std::istream& in, const std::string& label, TetMesh& mesh) : reader_(in, label), mesh_(mesh) {}

  // The next word, or empty at end of file. A view into the reader's line
  // (valid until the next line is read), found without copying the line or
  // splitting it into a vector: those allocations took a third of reading.
  std::string_view next() {
    for (;;) {
      std::size_t i = 0;
      while (i < rest_.size() && (rest_[i] == ' ' || rest_[i] == '\t')) ++i;
      if (i < rest_.size()) {
        std::size_t j = i;
        while (j < rest_.size() && rest_[j] != ' ' && rest_[j] != '\t') ++j;
        const std::string_view word = rest_.substr(i, j - i);
        rest_.remove_prefix(j);
        return word;
      }
      if (!reader_.next_line()) return rest_ = {};
      rest_ = reader_.line();
      const auto hash = rest_.find('#');
      if (hash != std::string_view::npos) {
        read_name_comment(rest_.substr(hash + 1));
        rest_ = rest_.substr(0, hash);
      }
    }
  }

  std::string_view require(const char* what) {
    std::string_view w = next();
    if (w.empty())
      throw ParseError(reader_.where(),
                       std::string("unexpected end of file; expected ") + what + " (is the file truncated?)");
    return w;
  }
  long long integer(const char* what) { return parse_integer(reader_, require(what), what); }
  double number(const char* what) { return parse_double(reader_, require(what), what); }
  // A vertex or element reference: an int.
  int reference() {
    const long long ref = integer("a reference");
    if (ref < std::numeric_limits<int>::min() || ref > std::numeric_limits<int>::max())
      reader_.fail("reference " + std::to_string(ref) + " is out of range");
    return static_cast<int>(ref);
  }
  const TextReader& reader() const { return reader_; }
  TextReader& reader() { return reader_; }

 private:
  void read_name_comment(std::string_view text) {
    // "# subdomain 3 sandstone" / "# surface 7 fault_1" (name may have spaces)
    std::vector<std::string_view> w = split_words(text);
    if (w.size() < 3 || (w[0] != "subdomain" && w[0] != "surface")) return;
    long long id = 0;
    auto [ptr, ec] = std::from_chars(w[1].data(), w[1].data() + w[1].size(), id);
    if (ec != std::errc() || ptr != w[1].data() + w[1].size()) return;
    const std::string name(trim(text.substr(static_cast<std::size_t>(w[2].data() - text.data()))));
    (w[0] == "subdomain" ? mesh_.subdomain_names : mesh_.surface_names)[static_cast<int>(id)] = name;
  }

  TextReader reader_;
  TetMesh& mesh_;
  std::string_view rest_;  // what is left of the current line
};

// How many of `declared` entries of `words` numbers each to reserve room for:
// all that the input can hold (each number takes two bytes or more), so that
// a real file's vectors never grow, while a false count in a small or piped
// input cannot make us allocate much.
std::size_t reservation(std::size_t declared, std::size_t words, std::uint64_t input_bytes) {
  const std::uint64_t cap = input_bytes > 0 ? input_bytes / (2 * words) : std::uint64_t{1} << 20;
  return static_cast<std::size_t>(std::min<std::uint64_t>(declared, cap));
}

template <std::size_t N>
void read_elements(MeditTokens& tokens, const char* section, std::size_t vertex_count, const MeshReadOptions& options,
                   std::vector<std::array<std::uint32_t, N>>& elements, std::vector<int>& refs) {
  const std::size_t max_elements = options.max_elements;
  const long long count = tokens.integer("the element count");
  if (count < 0) tokens.reader().fail(std::string(section) + " count is negative");
  if (static_cast<unsigned long long>(count) > max_elements)
    tokens.reader().fail(std::string(section) + " count " + std::to_string(count) + " exceeds the limit of " +
                         std::to_string(max_elements) + " (--max-elements)");
  const std::size_t n = static_cast<std::size_t>(count);
  elements.reserve(elements.size() + reservation(n, N + 1, options.input_bytes));
  refs.reserve(refs.size() + reservation(n, N + 1, options.input_bytes));
  for (std::size_t i = 0; i < n; ++i) {
    std::array<std::uint32_t, N> e{};
    for (std::size_t k = 0; k < N; ++k) {
      const long long v = tokens.integer("a vertex index");
      if (v < 1 || static_cast<std::size_t>(v) > vertex_count)
        tokens.reader().fail(std::string(section) + " element " + std::to_string(i + 1) + " refers to vertex " +
                             std::to_string(v) + ", the file has " + std::to_string(vertex_count) +
                             " (Medit indices start at 1)");
      e[k] = static_cast<std::uint32_t>(v - 1);
    }
    refs.push_back(tokens.reference());
    elements.push_back(e);
  }
}

// Sections we do not use, with the number of integers or reals per entry, so
// they can be skipped in files from other tools.
int skipped_section_width(std::string_view keyword) {
  static const std::pair<const char*, int> widths[] = {
      {"Corners", 1},   {"RequiredVertices", 1}, {"Ridges", 1},   {"RequiredEdges", 1},     {"RequiredTriangles", 1},
      {"Normals", 3},   {"NormalAtVertices", 2}, {"Tangents", 3}, {"TangentAtVertices", 2}, {"Quadrilaterals", 5},
      {"Hexahedra", 9}, {"Prisms", 7},           {"Pyramids", 6}, {"Identifier", 0}};
  for (const auto& [name, width] : widths)
    if (keyword == name) return width;
  return -1;
}

}  // namespace

TetMesh read_medit(std::istream& in, const std::string& label, const MeshReadOptions& options) {
  TetMesh mesh;
  MeditTokens tokens(in, label, mesh);
  tokens.reader().show_progress(options.progress, "reading", options.input_bytes);
  std::string_view word = tokens.next();
  if (word.empty()) {
    check_pipe_input(label, true);
    throw ParseError(label, "the file is empty; expected a Medit mesh ('MeshVersionFormatted 1')");
  }
  if (word != "MeshVersionFormatted")
    tokens.reader().fail("not a Medit ASCII mesh: expected 'MeshVersionFormatted', found " + printable(word) +
                         " (binary .meshb files are not supported)");
  const long long version = tokens.integer("the format version");
  if (version < 1 || version > 3) tokens.reader().fail("unsupported MeshVersionFormatted " + std::to_string(version));
  bool seen_end = false;
  while (!(word = tokens.next()).empty()) {
    if (word == "End") {
      seen_end = true;
      break;
    }
    if (word == "Dimension") {
      const long long dim = tokens.integer("the dimension");
      if (dim != 3) tokens.reader().fail("only 3D meshes are supported (Dimension " + std::to_string(dim) + ")");
    } else if (word == "Vertices") {
      const long long count = tokens.integer("the vertex count");
      if (count < 0) tokens.reader().fail("Vertices count is negative");
      if (static_cast<unsigned long long>(count) > options.max_elements)
        tokens.reader().fail("Vertices count " + std::to_string(count) + " exceeds the limit of " +
                             std::to_string(options.max_elements) + " (--max-elements)");
      if (!mesh.vertices.empty()) tokens.reader().fail("a second Vertices section");
      const std::size_t n = static_cast<std::size_t>(count);
      mesh.vertices.reserve(reservation(n, 4, options.input_bytes));
      mesh.vertex_refs.reserve(reservation(n, 4, options.input_bytes));
      for (std::size_t i = 0; i < n; ++i) {
        Point p{tokens.number("x"), tokens.number("y"), tokens.number("z")};
        mesh.vertices.push_back(p);
        mesh.vertex_refs.push_back(tokens.reference());
      }
    } else if (word == "Triangles") {
      read_elements<3>(tokens, "Triangles", mesh.vertices.size(), options, mesh.triangles, mesh.triangle_refs);
    } else if (word == "Tetrahedra") {
      read_elements<4>(tokens, "Tetrahedra", mesh.vertices.size(), options, mesh.tetrahedra, mesh.tetrahedron_refs);
    } else if (word == "Edges") {
      read_elements<2>(tokens, "Edges", mesh.vertices.size(), options, mesh.edges, mesh.edge_refs);
    } else if (const int width = skipped_section_width(word); width >= 0) {
      if (width == 0) continue;
      const std::string section(word);  // `word` views a line that reading the count may replace
      const long long count = tokens.integer("the entry count");
      if (count < 0 || static_cast<unsigned long long>(count) > options.max_elements)
        tokens.reader().fail("bad entry count " + std::to_string(count) + " in section " + section);
      for (long long i = 0; i < count * width; ++i) tokens.require("an entry");
    } else {
      tokens.reader().fail("unknown Medit section " + printable(word) +
                           "; GeoTet reads Vertices, Edges, Triangles and Tetrahedra (and skips the usual others)");
    }
  }
  if (!seen_end && mesh.vertices.empty())
    throw ParseError(tokens.reader().where(), "no Vertices section; the file is truncated or not a mesh");
  return mesh;
}

TetMesh read_medit_file(const std::string& path, const MeshReadOptions& options) {
  if (path == "-") return read_medit(std::cin, "<stdin>", options);
  std::ifstream in(path);
  if (!in) throw Error(path, "cannot open the file (does it exist, and may you read it?)");
  MeshReadOptions sized = options;
  std::error_code ignored;  // no size: no fraction to show
  if (const auto bytes = std::filesystem::file_size(path, ignored); !ignored) sized.input_bytes = bytes;
  return read_medit(in, path, sized);
}

void write_medit(std::ostream& out, const TetMesh& mesh, const ProgressCallback& progress) {
  BufferedWriter w(out);
  ThrottledProgress shown(progress, "writing");
  const std::size_t lines = mesh.vertices.size() + mesh.edges.size() + mesh.triangles.size() + mesh.tetrahedra.size();
  std::size_t written = 0;
  w << "MeshVersionFormatted 2\n# written by GeoTet " << GEOTET_VERSION << '\n';
  for (const auto& [id, name] : mesh.subdomain_names) (w << "# subdomain ").integer(id) << ' ' << name << '\n';
  for (const auto& [id, name] : mesh.surface_names) (w << "# surface ").integer(id) << ' ' << name << '\n';
  w << "Dimension 3\nVertices\n";
  w.number(mesh.vertices.size()) << '\n';
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Point& p = mesh.vertices[i];
    // Doubles as an ostream with precision 17 writes them (the files of earlier versions, byte for byte).
    w.real_17g(p[0]) << ' ';
    w.real_17g(p[1]) << ' ';
    w.real_17g(p[2]) << ' ';
    w.integer(i < mesh.vertex_refs.size() ? mesh.vertex_refs[i] : 0) << '\n';
    shown.update(++written, lines);
  }
  auto write_section = [&](const char* name, const auto& elements, const std::vector<int>& refs) {
    if (elements.empty()) return;
    w << name << '\n';
    w.number(elements.size()) << '\n';
    for (std::size_t i = 0; i < elements.size(); ++i) {
      for (std::uint32_t v : elements[i]) w.number(static_cast<std::uint64_t>(v) + 1) << ' ';
      w.integer(i < refs.size() ? refs[i] : 0) << '\n';
      shown.update(++written, lines);
    }
  };
  write_section("Edges", mesh.edges, mesh.edge_refs);
  write_section("Triangles", mesh.triangles, mesh.triangle_refs);
  write_section("Tetrahedra", mesh.tetrahedra, mesh.tetrahedron_refs);
  w << "End\n";
}

}  // namespace geotet
