#include "geotet/model_io.hpp"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <limits>
#include <sstream>

#include "geotet/error.hpp"
#include "geotet/text_reader.hpp"

namespace geotet {

const char* to_string(ModelFormat format) {
  switch (format) {
    case ModelFormat::complex: return "geotet-complex";
    case ModelFormat::gocad_tsurf: return "gocad-tsurf";
    case ModelFormat::gocad_model3d: return "gocad-model3d";
    case ModelFormat::off: return "off";
    case ModelFormat::obj: return "obj";
    case ModelFormat::stl: return "stl";
    case ModelFormat::ply: return "ply";
    case ModelFormat::vtp: return "vtp";
    case ModelFormat::vtk_legacy: return "vtk";
    case ModelFormat::automatic: break;
  }
  return "auto";
}

ModelFormat model_format_from_name(const std::string& name) {
  const std::string n = to_lower(name);
  if (n == "auto" || n.empty()) return ModelFormat::automatic;
  if (n == "gtc" || n == "complex" || n == "geotet-complex") return ModelFormat::complex;
  if (n == "ts" || n == "tsurf" || n == "gocad-tsurf") return ModelFormat::gocad_tsurf;
  if (n == "ml" || n == "model3d" || n == "gocad-model3d") return ModelFormat::gocad_model3d;
  if (n == "off") return ModelFormat::off;
  if (n == "obj") return ModelFormat::obj;
  if (n == "stl") return ModelFormat::stl;
  if (n == "ply") return ModelFormat::ply;
  if (n == "vtp") return ModelFormat::vtp;
  if (n == "vtk") return ModelFormat::vtk_legacy;
  throw Error("", "unknown input format '" + name + "'; use one of gtc, ts, ml, off, obj, stl, ply, vtp, vtk");
}

ModelFormat model_format_from_path(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return ModelFormat::automatic;
  const std::string ext = to_lower(path.substr(dot + 1));
  if (ext == "gtc") return ModelFormat::complex;
  if (ext == "ts") return ModelFormat::gocad_tsurf;
  if (ext == "ml") return ModelFormat::gocad_model3d;
  if (ext == "off") return ModelFormat::off;
  if (ext == "obj") return ModelFormat::obj;
  if (ext == "stl") return ModelFormat::stl;
  if (ext == "ply") return ModelFormat::ply;
  if (ext == "vtp") return ModelFormat::vtp;
  if (ext == "vtk") return ModelFormat::vtk_legacy;
  return ModelFormat::automatic;
}

ModelFormat model_format_from_content(std::string_view head) {
  auto starts = [&](std::string_view prefix) { return head.substr(0, prefix.size()) == prefix; };
  // Skip a UTF-8 byte order mark and leading blank lines.
  if (starts("\xEF\xBB\xBF")) head.remove_prefix(3);
  while (!head.empty() && (head.front() == '\n' || head.front() == '\r' || head.front() == ' ')) head.remove_prefix(1);
  if (starts("GEOTET-COMPLEX")) return ModelFormat::complex;
  if (starts("GOCAD Model3d")) return ModelFormat::gocad_model3d;
  if (starts("GOCAD TSurf") || starts("GOCAD ")) return ModelFormat::gocad_tsurf;
  if (starts("ply")) return ModelFormat::ply;
  if (starts("OFF") || starts("COFF") || starts("NOFF") || starts("CNOFF")) return ModelFormat::off;
  if (starts("<?xml") || starts("<VTKFile")) return ModelFormat::vtp;
  if (starts("# vtk DataFile")) return ModelFormat::vtk_legacy;
  if (starts("solid")) return ModelFormat::stl;  // ASCII STL (a binary one may start so too; read_stl checks)
  if (starts("v ") || starts("o ") || starts("g ") || starts("# ") || starts("mtllib")) return ModelFormat::obj;
  return ModelFormat::automatic;
}

namespace {

std::string file_stem(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = base.find_last_of('.');
  if (dot != std::string::npos && dot > 0) base.resize(dot);
  return base;
}

}  // namespace

void read_model_stream(std::istream& in, const std::string& label, const std::string& stem, ModelFormat format,
                       SurfaceComplex& complex, const ReadOptions& options) {
  // Formats are told apart by content where the name does not say, so read
  // everything first: a pipe cannot be rewound.
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(label, "read error");
  if (format == ModelFormat::automatic) format = model_format_from_content(content.substr(0, 512));
  check_pipe_input(label, content.empty());
  if (content.empty()) throw ParseError(label, "the file is empty; expected a surface model");
  if (format == ModelFormat::automatic)
    throw ParseError(label + ":1",
                     "cannot tell the file's format from its content; name it with a known extension "
                     "(.gtc .ts .ml .off .obj .stl .ply .vtp .vtk) or give --input-format");
  std::istringstream stream(std::move(content));
  switch (format) {
    case ModelFormat::complex: read_complex(stream, label, complex, options); break;
    case ModelFormat::gocad_tsurf:
    case ModelFormat::gocad_model3d: read_gocad(stream, label, complex, options); break;
    case ModelFormat::off: read_off(stream, label, stem, complex, options); break;
    case ModelFormat::obj: read_obj(stream, label, stem, complex, options); break;
    case ModelFormat::stl: read_stl(stream, label, stem, complex, options); break;
    case ModelFormat::ply: read_ply(stream, label, stem, complex, options); break;
    case ModelFormat::vtp:
    case ModelFormat::vtk_legacy:
      read_vtk_polydata(stream.str(), format == ModelFormat::vtp, label, stem, complex, options);
      break;
    case ModelFormat::automatic: break;
  }
}

void read_model(const std::string& path, SurfaceComplex& complex, const ReadOptions& options) {
  ModelFormat format = options.format;
  if (path == "-") {
    read_model_stream(std::cin, "<stdin>", "stdin", format, complex, options);
    return;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open the file (does it exist, and may you read it?)");
  if (format == ModelFormat::automatic) format = model_format_from_path(path);
  read_model_stream(in, path, file_stem(path), format, complex, options);
}

SurfaceComplex read_models(const std::vector<std::string>& paths, const ReadOptions& options) {
  SurfaceComplex complex;
  int stdin_count = 0;
  for (const std::string& path : paths) {
    if (path == "-" && ++stdin_count > 1) throw Error("", "standard input ('-') can be given only once");
    read_model(path, complex, options);
  }
  return complex;
}

// ---------------------------------------------------------------------------
// The GeoTet complex format, version 1 (man/geotet-complex.5).

namespace {
constexpr const char* kMagic = "GEOTET-COMPLEX";
constexpr int kVersion = 1;
}  // namespace

void write_complex(std::ostream& out, const SurfaceComplex& complex) {
  out << kMagic << ' ' << kVersion << '\n';
  out << "# " << complex.surfaces.size() << " surfaces, " << complex.part_count() << " parts, "
      << complex.triangle_count() << " triangles, " << complex.vertices.size() << " vertices\n";
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  out << "VERTICES " << complex.vertices.size() << '\n';
  for (const Point& p : complex.vertices) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  out << "SUBDOMAINS " << complex.subdomains.size() << '\n';
  for (const Subdomain& s : complex.subdomains) {
    out << "SUBDOMAIN " << s.id << ' ' << quote(s.name);
    if (s.seed) out << " SEED " << (*s.seed)[0] << ' ' << (*s.seed)[1] << ' ' << (*s.seed)[2];
    if (s.size) out << " SIZE " << *s.size;
    out << '\n';
  }
  out << "SURFACES " << complex.surfaces.size() << '\n';
  for (const Surface& s : complex.surfaces) {
    out << "SURFACE " << quote(s.name) << " KIND " << to_string(s.kind) << " PARTS " << s.parts.size();
    if (!s.source.empty()) out << " SOURCE " << quote(s.source);
    out << '\n';
    for (const Part& part : s.parts) {
      out << "PART " << part.triangles.size() << " FRONT " << part.sides.front << " BACK " << part.sides.back << '\n';
      for (const Triangle& t : part.triangles) out << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    }
  }
  out << "END\n";
}

namespace {

class ComplexParser {
 public:
  ComplexParser(std::istream& in, const std::string& label, SurfaceComplex& complex, const ReadOptions& options)
      : reader_(in, label), complex_(complex), options_(options) {}

  void parse() {
    std::vector<std::string_view> words = next("the header 'GEOTET-COMPLEX 1'");
    if (words.size() != 2 || words[0] != kMagic)
      reader_.fail("not a GeoTet complex: the first line must be 'GEOTET-COMPLEX 1'");
    const long long version = parse_integer(reader_, words[1], "the format version");
    if (version != kVersion)
      reader_.fail("format version " + std::to_string(version) + " is not supported (this GeoTet reads version 1)");

    // Vertices are welded with those already in the complex (several inputs).
    ComplexBuilder builder(complex_);
    const std::size_t vertex_count = count(next("VERTICES"), "VERTICES");
    std::vector<std::uint32_t> ids;
    ids.reserve(std::min<std::size_t>(vertex_count, 1u << 20));
    for (std::size_t i = 0; i < vertex_count; ++i)
      ids.push_back(builder.add_vertex(parse_point(reader_, next("a vertex"), 0)));

    const std::size_t subdomain_count = count(next("SUBDOMAINS"), "SUBDOMAINS");
    for (std::size_t i = 0; i < subdomain_count; ++i) parse_subdomain();

    const std::size_t surface_count = count(next("SURFACES"), "SURFACES");
    for (std::size_t i = 0; i < surface_count; ++i) parse_surface(builder, ids);
    words = next("END");
    if (words.size() != 1 || words[0] != "END") reader_.fail("expected END after the last surface");
  }

 private:
  // The next line that is neither blank nor a comment, split into words.
  std::vector<std::string_view> next(const char* expected) {
    while (reader_.next_line()) {
      std::string_view line = trim(reader_.line());
      if (line.empty() || line.front() == '#') continue;
      return split_words(line);
    }
    throw ParseError(reader_.file() + ":" + std::to_string(reader_.line_number()),
                     std::string("unexpected end of file; expected ") + expected + " (is the file truncated?)");
  }

  std::size_t count(const std::vector<std::string_view>& words, const char* keyword) {
    if (words.size() != 2 || words[0] != keyword) reader_.fail(std::string("expected '") + keyword + " <count>'");
    const long long n = parse_integer(reader_, words[1], "the count");
    if (n < 0) reader_.fail(std::string(keyword) + " count is negative");
    if (static_cast<unsigned long long>(n) > options_.max_elements)
      reader_.fail(std::string(keyword) + " count " + std::to_string(n) + " exceeds the limit of " +
                   std::to_string(options_.max_elements) + " (--max-elements)");
    return static_cast<std::size_t>(n);
  }

  void parse_subdomain() {
    std::vector<std::string_view> words = next("SUBDOMAIN");
    if (words.size() < 3 || words[0] != "SUBDOMAIN") reader_.fail("expected 'SUBDOMAIN <id> \"<name>\"'");
    Subdomain s;
    const long long id = parse_integer(reader_, words[1], "the subdomain id");
    if (id < 1 || id > 1'000'000) reader_.fail("subdomain id must be 1 or more (0 is the outside)");
    s.id = static_cast<int>(id);
    const std::string_view line = trim(reader_.line());
    std::size_t pos = static_cast<std::size_t>(words[2].data() - line.data());
    s.name = parse_quoted(reader_, line, pos);
    // Several inputs may repeat a subdomain; they must agree on its name.
    const Subdomain* known = complex_.find_subdomain(s.id);
    if (known && known->name != s.name)
      reader_.fail("subdomain " + std::to_string(id) + " is named '" + s.name + "' here but '" + known->name +
                   "' before; give every stratum one id");
    std::vector<std::string_view> rest = split_words(line.substr(pos));
    for (std::size_t i = 0; i < rest.size();) {
      if (rest[i] == "SEED" && i + 3 < rest.size() + 1) {
        s.seed = parse_point(reader_, rest, i + 1);
        i += 4;
      } else if (rest[i] == "SIZE" && i + 1 < rest.size()) {
        const double size = parse_double(reader_, rest[i + 1], "the size");
        if (size <= 0) reader_.fail("subdomain size must be positive");
        s.size = size;
        i += 2;
      } else {
        reader_.fail("unexpected " + printable(rest[i]) + " in SUBDOMAIN; expected SEED x y z or SIZE s");
      }
    }
    if (!known) complex_.subdomains.push_back(std::move(s));
  }

  int side(std::string_view word) {
    const long long v = parse_integer(reader_, word, "a subdomain id");
    if (v < -1 || v > 1'000'000)
      reader_.fail("subdomain id " + std::string(word) + " is out of range (-1 unknown, 0 outside)");
    return static_cast<int>(v);
  }

  void parse_surface(ComplexBuilder& builder, const std::vector<std::uint32_t>& ids) {
    std::vector<std::string_view> words = next("SURFACE");
    if (words.empty() || words[0] != "SURFACE") reader_.fail("expected 'SURFACE \"<name>\" KIND <kind> PARTS <n>'");
    const std::string_view line = trim(reader_.line());
    std::size_t pos = 7;
    std::string name = parse_quoted(reader_, line, pos);
    std::vector<std::string_view> rest = split_words(line.substr(pos));
    SurfaceKind kind = SurfaceKind::unknown;
    long long parts = -1;
    std::string source;
    for (std::size_t i = 0; i < rest.size();) {
      if (rest[i] == "KIND" && i + 1 < rest.size()) {
        auto k = surface_kind_from_string(std::string(rest[i + 1]));
        if (!k)
          reader_.fail("unknown surface kind " + printable(rest[i + 1]) +
                       "; expected horizon, fault, boundary or unknown");
        kind = *k;
        i += 2;
      } else if (rest[i] == "PARTS" && i + 1 < rest.size()) {
        parts = parse_integer(reader_, rest[i + 1], "the part count");
        i += 2;
      } else if (rest[i] == "SOURCE") {
        std::size_t p = static_cast<std::size_t>(rest[i].data() - line.data()) + 6;
        source = parse_quoted(reader_, line, p);
        rest = split_words(line.substr(p));
        i = 0;
      } else {
        reader_.fail("unexpected " + printable(rest[i]) + " in SURFACE");
      }
    }
    if (parts < 1 || parts > 1'000'000) reader_.fail("surface '" + name + "' needs PARTS <n> with n >= 1");
    builder.begin_surface(std::move(name), kind, std::move(source));
    for (long long p = 0; p < parts; ++p) {
      words = next("PART");
      if (words.size() != 6 || words[0] != "PART" || words[2] != "FRONT" || words[4] != "BACK")
        reader_.fail("expected 'PART <triangles> FRONT <id> BACK <id>'");
      const std::size_t triangles = count({words[0], words[1]}, "PART");
      Part& part = builder.begin_part();
      part.sides.front = side(words[3]);
      part.sides.back = side(words[5]);
      part.triangles.reserve(std::min<std::size_t>(triangles, 1u << 20));
      for (std::size_t t = 0; t < triangles; ++t) {
        words = next("a triangle");
        if (words.size() != 3) reader_.fail("expected a triangle: three vertex indices");
        Triangle tri{};
        for (int k = 0; k < 3; ++k) {
          const long long v = parse_integer(reader_, words[k], "a vertex index");
          if (v < 0 || static_cast<std::size_t>(v) >= ids.size())
            reader_.fail("triangle refers to vertex " + std::to_string(v) + ", the file has " +
                         std::to_string(ids.size()) + " (indices start at 0)");
          tri[k] = ids[static_cast<std::size_t>(v)];
        }
        builder.add_triangle(tri, reader_.line_number());
      }
    }
  }

  TextReader reader_;
  SurfaceComplex& complex_;
  const ReadOptions& options_;
};

}  // namespace

void read_complex(std::istream& in, const std::string& label, SurfaceComplex& complex, const ReadOptions& options) {
  ComplexParser(in, label, complex, options).parse();
}

}  // namespace geotet
