// The GOCAD TSurf / Model3d reader: hand-made files in tests/data/gocad, the
// malformed cases inline, and the real RING / Claudius files when present.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "geotet/error.hpp"
#include "geotet/model_io.hpp"

using namespace geotet;

namespace {

const std::string kDataDir = std::string(GEOTET_SOURCE_DIR) + "/tests/data/gocad/";
const std::string kSharedData = GEOTET_SHARED_DATA;

bool exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

SurfaceComplex read_text(const std::string& text, const std::string& label = "bad.ts",
                         const ReadOptions& options = {}) {
  std::istringstream in(text);
  SurfaceComplex complex;
  read_gocad(in, label, complex, options);
  return complex;
}

SurfaceComplex read_data_file(const std::string& name) {
  SurfaceComplex complex;
  read_model(kDataDir + name, complex);
  return complex;
}

// "where: what" of the ParseError the text raises, or a failure.
std::string parse_error(const std::string& text, const std::string& label = "bad.ts", const ReadOptions& options = {}) {
  try {
    read_text(text, label, options);
  } catch (const ParseError& e) {
    return e.where() + ": " + e.what();
  }
  ADD_FAILURE() << "no ParseError for:\n" << text;
  return {};
}

#define EXPECT_PARSE_ERROR(message, where, word)                             \
  do {                                                                       \
    const std::string message_ = (message);                                  \
    EXPECT_EQ(message_.rfind(std::string(where) + ": ", 0), 0u) << message_; \
    EXPECT_NE(message_.find(word), std::string::npos) << message_;           \
  } while (0)

// 1-based number of the first line containing needle.
std::uint32_t line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return static_cast<std::uint32_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n') + 1);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

int vertex_at(const SurfaceComplex& c, const Point& p) {
  const auto it = std::find(c.vertices.begin(), c.vertices.end(), p);
  return it == c.vertices.end() ? -1 : static_cast<int>(it - c.vertices.begin());
}

Triangle triangle_at(const SurfaceComplex& c, const Point& a, const Point& b, const Point& d) {
  return {static_cast<std::uint32_t>(vertex_at(c, a)), static_cast<std::uint32_t>(vertex_at(c, b)),
          static_cast<std::uint32_t>(vertex_at(c, d))};
}

Point normal(const SurfaceComplex& c, const Triangle& t) {
  const Point &a = c.vertices[t[0]], &b = c.vertices[t[1]], &d = c.vertices[t[2]];
  const Point u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}

// Volume of every subdomain by the divergence theorem: a part's normal points
// to its front, so it points out of its back region.
std::map<int, double> region_volumes(const SurfaceComplex& c) {
  std::map<int, double> volume;
  for (const Surface& s : c.surfaces)
    for (const Part& part : s.parts) {
      double six_v = 0;
      for (const Triangle& t : part.triangles) {
        const Point &a = c.vertices[t[0]], &b = c.vertices[t[1]], &d = c.vertices[t[2]];
        six_v += a[0] * (b[1] * d[2] - b[2] * d[1]) + a[1] * (b[2] * d[0] - b[0] * d[2]) +
                 a[2] * (b[0] * d[1] - b[1] * d[0]);
      }
      volume[part.sides.back] += six_v / 6;
      volume[part.sides.front] -= six_v / 6;
    }
  volume.erase(0);  // the outside
  return volume;
}

struct Box {
  Point min, max;
  double volume() const { return (max[0] - min[0]) * (max[1] - min[1]) * (max[2] - min[2]); }
};

Box bounding_box(const SurfaceComplex& c) {
  Box box{c.vertices.front(), c.vertices.front()};
  for (const Point& p : c.vertices)
    for (int k = 0; k < 3; ++k) {
      box.min[k] = std::min(box.min[k], p[k]);
      box.max[k] = std::max(box.max[k], p[k]);
    }
  return box;
}

const char* const kSmallTsurf =
    "GOCAD TSurf 1\n"  // 1
    "HEADER {\n"       // 2
    "name: small\n"    // 3
    "}\n"              // 4
    "TFACE\n"          // 5
    "VRTX 1 0 0 0\n"   // 6
    "VRTX 2 1 0 0\n"   // 7
    "VRTX 3 0 1 0\n"   // 8
    "TRGL 1 2 3\n"     // 9
    "END\n";           // 10

}  // namespace

// ---------------------------------------------------------------------------
// TSurf

TEST(GocadTsurf, TwoSurfacesShareWeldedBorder) {
  const SurfaceComplex c = read_data_file("two_surfaces.ts");
  ASSERT_EQ(c.surfaces.size(), 2u);  // the PLine in between is skipped
  EXPECT_EQ(c.surfaces[0].name, "floor");
  EXPECT_EQ(c.surfaces[1].name, "wall");  // from a one-line HEADER {name:wall}
  EXPECT_EQ(c.surfaces[0].source, kDataDir + "two_surfaces.ts");
  // 4 floor corners + 2 wall corners not on the shared edge + 1 isolated vertex; the PLine adds none.
  EXPECT_EQ(c.vertices.size(), 7u);
  EXPECT_EQ(vertex_at(c, {5, 5, 5}), -1);
  EXPECT_NE(vertex_at(c, {3, 3, 3}), -1);  // unreferenced VRTX kept for the validator
  const Triangle wall_first = triangle_at(c, {1, 0, 0}, {1, 1, 0}, {1, 1, 1});
  ASSERT_EQ(c.surfaces[1].parts.size(), 1u);
  EXPECT_EQ(c.surfaces[1].parts[0].triangles[0], wall_first);
  EXPECT_EQ(c.surfaces[0].parts[0].triangles[0][1], wall_first[0]);  // (1,0,0) is one vertex in both surfaces
  EXPECT_EQ(c.triangle_count(), 4u);
  for (const Surface& s : c.surfaces)
    for (const Part& part : s.parts) EXPECT_EQ(part.sides, SidePair{});  // no Model3d: sides unknown
}

TEST(GocadTsurf, TfacePartsAtomsAndPropertyVertices) {
  const SurfaceComplex c = read_data_file("two_surfaces.ts");
  const Surface& floor = c.surfaces.at(0);
  ASSERT_EQ(floor.parts.size(), 2u);
  // PVRTX properties are ignored: the coordinates are the three words after the id.
  EXPECT_EQ(floor.parts[0].triangles.at(0), triangle_at(c, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}));
  // PATOM 4 -> 1 and ATOM 5 -> 3 are the same vertices as in the first part.
  EXPECT_EQ(floor.parts[1].triangles.at(0), triangle_at(c, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}));
  const std::string text = file_text(kDataDir + "two_surfaces.ts");
  EXPECT_EQ(floor.parts[1].source_lines, std::vector<std::uint32_t>{line_of(text, "TRGL 4 5 6")});
}

TEST(GocadTsurf, GeologicalTypeGivesTheKind) {
  const SurfaceComplex c = read_data_file("two_surfaces.ts");
  EXPECT_EQ(c.surfaces.at(0).kind, SurfaceKind::horizon);  // "top"
  EXPECT_EQ(c.surfaces.at(1).kind, SurfaceKind::fault);
  const SurfaceComplex odd = read_text(replaced(kSmallTsurf, "TFACE\n", "GEOLOGICAL_TYPE Mystery_layer\nTFACE\n"));
  EXPECT_EQ(odd.surfaces.at(0).kind, SurfaceKind::unknown);  // not an error
}

TEST(GocadTsurf, NoNameNoTfaceAndSparseIds) {
  const SurfaceComplex c = read_text(
      "# no HEADER, no TFACE line, ids far apart\n"
      "GOCAD TSurf 1\n"
      "VRTX 7 0 0 0\n"
      "VRTX 100000 1 0 0\n"
      "VRTX 42 0 1 0\n"
      "TRGL 100000 42 7\n"
      "END\n"
      "\n");
  ASSERT_EQ(c.surfaces.size(), 1u);
  EXPECT_EQ(c.surfaces[0].name, "surface_1");
  ASSERT_EQ(c.surfaces[0].parts.size(), 1u);
  EXPECT_EQ(c.surfaces[0].parts[0].triangles[0], triangle_at(c, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}));
}

TEST(GocadTsurf, DepthNegatesZAndKeepsWinding) {
  const SurfaceComplex c = read_data_file("depth.ts");
  ASSERT_EQ(c.vertices.size(), 4u);
  EXPECT_NE(vertex_at(c, {0, 0, -100}), -1);
  EXPECT_NE(vertex_at(c, {0, 10, -120}), -1);
  const int origin = vertex_at(c, {0, 0, 0});
  ASSERT_NE(origin, -1);
  EXPECT_FALSE(std::signbit(c.vertices[static_cast<std::size_t>(origin)][2]));  // 0, not -0
  // GOCAD orients triangles by the right-hand rule on the physical points, so
  // TRGL 1 2 3 stays 1 2 3: its normal points up-slope and up, as GOCAD shows it.
  const Triangle t = c.surfaces.at(0).parts.at(0).triangles.at(0);
  EXPECT_EQ(t, triangle_at(c, {0, 0, -100}, {10, 0, -100}, {0, 10, -120}));
  EXPECT_EQ(normal(c, t), (Point{0, 200, 100}));
}

TEST(GocadTsurf, DepthAndElevationExportsReadTheSame) {
  std::string elevation = file_text(kDataDir + "depth.ts");
  elevation = replaced(elevation, "ZPOSITIVE Depth", "ZPOSITIVE Elevation");
  for (const char* z : {" 100\n", " 100\n", " 120\n"}) elevation = replaced(elevation, z, std::string(" -") + (z + 1));
  const SurfaceComplex from_depth = read_data_file("depth.ts");
  const SurfaceComplex from_elevation = read_text(elevation, "elevation.ts");
  EXPECT_EQ(from_depth.vertices, from_elevation.vertices);
  EXPECT_EQ(from_depth.surfaces.at(0).parts.at(0).triangles, from_elevation.surfaces.at(0).parts.at(0).triangles);
}

TEST(GocadTsurf, WeldsWithAnExistingComplex) {
  SurfaceComplex c;
  ComplexBuilder(c).add_vertex({1, 0, 0});
  std::istringstream in(kSmallTsurf);
  read_gocad(in, "small.ts", c, {});
  EXPECT_EQ(c.vertices.size(), 3u);
  EXPECT_EQ(c.surfaces.at(0).parts.at(0).triangles.at(0)[1], 0u);
}

// ---------------------------------------------------------------------------
// Model3d

TEST(GocadModel3d, TetrahedronSplitInTwoRegions) {
  const SurfaceComplex c = read_data_file("split_tetrahedron.ml");
  ASSERT_EQ(c.surfaces.size(), 2u);
  EXPECT_EQ(c.vertices.size(), 5u);
  EXPECT_EQ(c.triangle_count(), 7u);
  const Surface& box = c.surfaces[0];
  const Surface& cut = c.surfaces[1];
  EXPECT_EQ(box.kind, SurfaceKind::boundary);  // GEOLOGICAL_TYPE
  EXPECT_EQ(cut.kind, SurfaceKind::fault);     // from the header's TFACE type
  ASSERT_EQ(c.subdomains.size(), 2u);          // Universe is 0, not a subdomain
  EXPECT_EQ(c.subdomains[0].id, 1);
  EXPECT_EQ(c.subdomains[0].name, "East_block");
  EXPECT_EQ(c.subdomains[1].id, 2);
  EXPECT_EQ(c.subdomains[1].name, "West_block");
  ASSERT_EQ(box.parts.size(), 2u);
  ASSERT_EQ(cut.parts.size(), 1u);
  EXPECT_EQ(box.parts[0].sides, (SidePair{0, 1}));
  EXPECT_EQ(box.parts[1].sides, (SidePair{0, 2}));
  EXPECT_EQ(cut.parts[0].sides, (SidePair{1, 2}));
  // Depth: D=(0,0,-2) in the file is (0,0,2); the box TSurf inherits the model's axis.
  EXPECT_NE(vertex_at(c, {0, 0, 2}), -1);
  // The cut's normal points into East_block (towards B=(2,0,0)).
  const Point n = normal(c, cut.parts[0].triangles[0]);
  EXPECT_GT(n[0], 0);
  EXPECT_LT(n[1], 0);
  const std::map<int, double> volume = region_volumes(c);
  ASSERT_EQ(volume.size(), 2u);
  EXPECT_NEAR(volume.at(1), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(volume.at(2), 2.0 / 3.0, 1e-12);
}

TEST(GocadModel3d, UniverseNameIsCaseInsensitive) {
  const std::string text = replaced(file_text(kDataDir + "split_tetrahedron.ml"), "Universe", "UNIVERSE");
  const SurfaceComplex c = read_text(text, "split.ml");
  EXPECT_EQ(c.subdomains.size(), 2u);
  EXPECT_EQ(c.surfaces.at(0).parts.at(0).sides, (SidePair{0, 1}));
}

TEST(GocadModel3d, KeyVertexNotInThePart) {
  const std::string text = replaced(file_text(kDataDir + "split_tetrahedron.ml"), "TFACE 3  fault cut\n  0 0 0",
                                    "TFACE 3  fault cut\n  2 0 0");
  EXPECT_PARSE_ERROR(parse_error(text, "split.ml"), "split.ml:" + std::to_string(line_of(text, "TFACE 3")), "TFACE 3");
}

TEST(GocadModel3d, TfacesListedInAnotherOrderThanTheTsurf) {
  // TFACE 1 and 2 swap TSurfs parts: the key vertices catch it.
  std::string text = file_text(kDataDir + "split_tetrahedron.ml");
  text = replaced(text, "TFACE 1  boundary box\n  0 0 0\n  2 0 0\n  1 1 0\n", "");
  text = replaced(text, "TFACE 3  fault cut", "TFACE 1  boundary box\n  0 0 0\n  2 0 0\n  1 1 0\nTFACE 3  fault cut");
  EXPECT_PARSE_ERROR(parse_error(text, "split.ml"), "split.ml:" + std::to_string(line_of(text, "TFACE 2")), "order");
}

TEST(GocadModel3d, TwoRegionsOnTheSameSide) {
  const std::string text = replaced(file_text(kDataDir + "split_tetrahedron.ml"), "-2  -3  0", "-2  +3  0");
  const std::string message = parse_error(text, "split.ml");
  EXPECT_PARSE_ERROR(message, "split.ml:" + std::to_string(line_of(text, "REGION 6")), "TFACE 3");
  EXPECT_NE(message.find("East_block"), std::string::npos) << message;
  EXPECT_NE(message.find("West_block"), std::string::npos) << message;
}

TEST(GocadModel3d, PartWithOneSideOnly) {
  const std::string text = replaced(file_text(kDataDir + "split_tetrahedron.ml"), "-2  -3  0", "-2  0");
  const std::string message = parse_error(text, "split.ml");
  EXPECT_PARSE_ERROR(message, "split.ml:" + std::to_string(line_of(text, "REGION 4")), "TFACE 3");
  EXPECT_NE(message.find("East_block"), std::string::npos) << message;
}

TEST(GocadModel3d, PartWithoutRegionKeepsUnknownSides) {
  std::string text = file_text(kDataDir + "split_tetrahedron.ml");
  text = replaced(text, "-1  +3  0", "-1  0");
  text = replaced(text, "-2  -3  0", "-2  0");
  const SurfaceComplex c = read_text(text, "split.ml");
  EXPECT_EQ(c.surfaces.at(1).parts.at(0).sides, SidePair{});
  EXPECT_EQ(c.surfaces.at(0).parts.at(1).sides, (SidePair{0, 2}));
}

TEST(GocadModel3d, RegionListsAnUndefinedTface) {
  const std::string text = replaced(file_text(kDataDir + "split_tetrahedron.ml"), "-2  -3  0", "-2  -3  -9  0");
  EXPECT_PARSE_ERROR(parse_error(text, "split.ml"), "split.ml:" + std::to_string(line_of(text, "REGION 6")), "TFACE 9");
}

TEST(GocadModel3d, TfaceOfAMissingTsurf) {
  const std::string text =
      replaced(file_text(kDataDir + "split_tetrahedron.ml"), "TFACE 3  fault cut", "TFACE 3  fault cutt");
  EXPECT_PARSE_ERROR(parse_error(text, "split.ml"), "split.ml:" + std::to_string(line_of(text, "TFACE 3")), "'cutt'");
}

TEST(GocadModel3d, MoreHeaderTfacesThanTheTsurfHas) {
  const std::string text = replaced(file_text(kDataDir + "split_tetrahedron.ml"), "REGION 4",
                                    "TFACE 7  fault cut\n  0 0 0\n  1 1 0\n  0 0 -2\nREGION 4");
  EXPECT_PARSE_ERROR(parse_error(text, "split.ml"), "split.ml:" + std::to_string(line_of(text, "TFACE 7")), "only 1");
}

TEST(GocadModel3d, RegionListWithoutZero) {
  const std::string text = replaced(file_text(kDataDir + "split_tetrahedron.ml"), "-2  -3  0", "-2  -3");
  EXPECT_PARSE_ERROR(parse_error(text, "split.ml"), "split.ml:" + std::to_string(line_of(text, "SURFACE box")),
                     "ends with 0");
}

// ---------------------------------------------------------------------------
// Malformed files

TEST(GocadErrors, TrglRefersToAnUndefinedVertex) {
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "TRGL 1 2 3", "TRGL 1 2 9001")), "bad.ts:9",
                     "vertex 9001, which is not defined in this TSurf");
}

TEST(GocadErrors, AtomRefersToAnUndefinedVertex) {
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "TRGL 1 2 3", "ATOM 4 42")), "bad.ts:9", "vertex 42");
}

TEST(GocadErrors, DuplicateVertexId) {
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "VRTX 3 0 1 0", "VRTX 2 0 1 0")), "bad.ts:8", "line 7");
}

TEST(GocadErrors, NonFiniteCoordinates) {
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "VRTX 2 1 0 0", "VRTX 2 nan 0 0")), "bad.ts:7", "finite");
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "VRTX 2 1 0 0", "VRTX 2 1 0 -inf")), "bad.ts:7", "finite");
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "VRTX 2 1 0 0", "VRTX 2 1 0")), "bad.ts:7", "VRTX");
}

TEST(GocadErrors, MissingEndIsATruncatedFile) {
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "END\n", "")), "bad.ts:9", "truncated");
  // An object that runs into the next one has no END either.
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "END\n", "GOCAD TSurf 1\nEND\n")), "bad.ts:10", "END");
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "}\n", "")), "bad.ts:9", "'}'");
}

TEST(GocadErrors, TrglBeforeAnyVrtx) {
  EXPECT_PARSE_ERROR(parse_error("GOCAD TSurf 1\nTFACE\nTRGL 1 2 3\nEND\n"), "bad.ts:3", "before any VRTX");
}

TEST(GocadErrors, NotGocadAtAll) {
  EXPECT_PARSE_ERROR(parse_error("\n# comment\nsolid cube\n  facet normal 0 0 1\n"), "bad.ts:3", "not a GOCAD file");
  EXPECT_PARSE_ERROR(parse_error(std::string(kSmallTsurf) + "VRTX 5 1 1 1\n"), "bad.ts:11", "after END");
}

TEST(GocadErrors, EmptyFile) {
  EXPECT_PARSE_ERROR(parse_error(""), "bad.ts:1", "empty");
  EXPECT_PARSE_ERROR(parse_error("\n  \n# nothing\n"), "bad.ts:3", "GOCAD objects");
}

TEST(GocadErrors, MoreElementsThanTheLimit) {
  ReadOptions options;
  options.max_elements = 2;
  EXPECT_PARSE_ERROR(parse_error(kSmallTsurf, "bad.ts", options), "bad.ts:8", "more than 2 vertices");
  options.max_elements = 3;
  EXPECT_PARSE_ERROR(
      parse_error(replaced(kSmallTsurf, "TRGL 1 2 3\n", "TRGL 1 2 3\nTRGL 1 2 3\nTRGL 1 2 3\nTRGL 3 2 1\n"), "bad.ts",
                  options),
      "bad.ts:12", "more than 3 triangles");
}

TEST(GocadErrors, BinaryGarbage) {
  const std::string garbage(
      "\x7f"
      "ELF\x02\x01\x01\x00\x00\x00\n\xff\xfe\x00\x10 {\x01",
      18);
  EXPECT_PARSE_ERROR(parse_error(garbage), "bad.ts:1", "not a GOCAD file");
  // Garbage inside a TSurf: numbers are checked, the unclosed '{' is reported, nothing crashes.
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "VRTX 2 1 0 0", std::string("VRTX 2 \x01\x00\x02 0 0", 14))),
                     "bad.ts:7", "expected a number");
  EXPECT_PARSE_ERROR(parse_error(std::string("GOCAD TSurf 1\n") + garbage), "bad.ts:3", "truncated");
}

TEST(GocadErrors, BadZPositive) {
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "TFACE\n", "ZPOSITIVE Sideways\nTFACE\n")), "bad.ts:5",
                     "Depth or Elevation");
  // Too late: the vertices before it were already welded in the other axis.
  EXPECT_PARSE_ERROR(parse_error(replaced(kSmallTsurf, "TRGL", "ZPOSITIVE Depth\nTRGL")), "bad.ts:9",
                     "before the first VRTX");
}

// ---------------------------------------------------------------------------
// Real files (skipped when the shared data folder is absent)

namespace {

void expect_sealed_model(const SurfaceComplex& c, const std::string& name) {
  for (const Surface& s : c.surfaces)
    for (const Part& part : s.parts) EXPECT_TRUE(part.sides.known()) << name << ": " << s.name;
  const std::map<int, double> volume = region_volumes(c);
  EXPECT_EQ(volume.size(), c.subdomains.size()) << name;
  double total = 0;
  for (const auto& [id, v] : volume) {
    EXPECT_GT(v, 0) << name << ": region " << id;
    total += v;
  }
  const double box = bounding_box(c).volume();
  EXPECT_NEAR(total, box, 1e-6 * box) << name;
}

void expect_ring_box(const SurfaceComplex& c) {
  const Box box = bounding_box(c);
  const Point min{-5291.1, -3582.6, -1837.6}, max{10949.3, 5817.4, 3247.1};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(box.min[k], min[k], 0.1) << k;
    EXPECT_NEAR(box.max[k], max[k], 0.1) << k;
  }
}

std::optional<SurfaceKind> kind_of(const SurfaceComplex& c, const std::string& surface) {
  const int index = c.find_surface(surface);
  if (index < 0) return std::nullopt;
  return c.surfaces[static_cast<std::size_t>(index)].kind;
}

}  // namespace

TEST(GocadRealData, RingModelA1) {
  const std::string path = kSharedData + "/ringmesh_modelA1/modelA1.ml";
  if (!exists(path)) GTEST_SKIP() << path << " is absent";
  SurfaceComplex c;
  read_model(path, c);
  EXPECT_EQ(c.surfaces.size(), 9u);
  EXPECT_EQ(c.part_count(), 21u);
  EXPECT_EQ(c.triangle_count(), 7932u);
  EXPECT_EQ(c.vertices.size(), 3602u);
  EXPECT_EQ(c.subdomains.size(), 4u);
  expect_ring_box(c);
  expect_sealed_model(c, "modelA1");
  EXPECT_EQ(kind_of(c, "Top"), SurfaceKind::boundary);
}

TEST(GocadRealData, RingModelA2) {
  const std::string path = kSharedData + "/ringmesh_modelA2/modelA2.ml";
  if (!exists(path)) GTEST_SKIP() << path << " is absent";
  SurfaceComplex c;
  read_model(path, c);
  EXPECT_EQ(c.surfaces.size(), 6u);
  EXPECT_EQ(c.part_count(), 61u);
  EXPECT_EQ(c.triangle_count(), 16346u);
  EXPECT_EQ(c.vertices.size(), 6530u);
  EXPECT_EQ(c.subdomains.size(), 12u);
  expect_ring_box(c);
  expect_sealed_model(c, "modelA2");
  // The faults have no GEOLOGICAL_TYPE: their kind comes from the header's normal_fault.
  EXPECT_EQ(kind_of(c, "f1_model3_0"), SurfaceKind::fault);
  EXPECT_EQ(kind_of(c, "h1_model3"), SurfaceKind::horizon);
}

TEST(GocadRealData, ClaudiusFault) {
  const std::string path = kSharedData + "/claudius/Fault.ts";
  if (!exists(path)) GTEST_SKIP() << path << " is absent";
  SurfaceComplex c;
  read_model(path, c);
  ASSERT_EQ(c.surfaces.size(), 1u);
  EXPECT_EQ(c.surfaces[0].name, "SmallFault");
  EXPECT_EQ(c.surfaces[0].kind, SurfaceKind::fault);
  EXPECT_EQ(c.triangle_count(), 133u);
  EXPECT_EQ(c.surfaces[0].parts.size(), 1u);
}
