// The mesh-format readers: OFF, OBJ, STL, PLY and VTK PolyData (formats/*.cpp),
// through read_model / read_model_stream so the format dispatch is exercised too.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "geotet/error.hpp"
#include "geotet/model.hpp"
#include "geotet/model_io.hpp"

// tests/CMakeLists.txt does not link VTK itself: VTK's headers reach this
// target through other targets. Without them, the test that writes files
// with VTK is left out (the VTK-written surface_ids.vtp is read regardless).
#if __has_include(<vtkXMLPolyDataWriter.h>)
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkXMLPolyDataWriter.h>
#define GEOTET_TEST_HAS_VTK 1
#endif

namespace {

using namespace geotet;

const std::string kDataDir = std::string(GEOTET_SOURCE_DIR) + "/tests/data/readers/";

// A string literal with its NUL bytes.
template <std::size_t N>
std::string raw(const char (&literal)[N]) {
  return std::string(literal, N - 1);
}

std::string label_for(ModelFormat format) { return std::string("model.") + to_string(format); }

SurfaceComplex read_content(const std::string& content, ModelFormat format, const ReadOptions& options = {}) {
  SurfaceComplex complex;
  std::istringstream in(content);
  read_model_stream(in, label_for(format), "model", format, complex, options);
  return complex;
}

SurfaceComplex read_file(const std::string& path) {
  SurfaceComplex complex;
  read_model(path, complex);
  return complex;
}

// Runs `read` and expects a ParseError at `where` whose message has `word` in it.
void expect_parse_error(const std::function<void()>& read, const std::string& where, const std::string& word) {
  try {
    read();
    ADD_FAILURE() << "no error; expected a ParseError at " << where << " saying '" << word << "'";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.where(), where) << e.formatted();
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << "'" << word << "' not in: " << e.formatted();
  }
}

void expect_content_error(const std::string& content, ModelFormat format, const std::string& where,
                          const std::string& word, const ReadOptions& options = {}) {
  SCOPED_TRACE(content.substr(0, 200));
  expect_parse_error([&] { read_content(content, format, options); }, where, word);
}

using Corners = std::array<Point, 3>;

// A surface's triangles as coordinates, in order: checks vertex order (winding) and welding at once.
std::vector<Corners> corners_of(const SurfaceComplex& complex, const Surface& surface) {
  std::vector<Corners> out;
  for (const Part& part : surface.parts)
    for (const Triangle& t : part.triangles)
      out.push_back({complex.vertices.at(t[0]), complex.vertices.at(t[1]), complex.vertices.at(t[2])});
  return out;
}

std::vector<std::string> names_of(const SurfaceComplex& complex) {
  std::vector<std::string> names;
  for (const Surface& s : complex.surfaces) names.push_back(s.name);
  return names;
}

// A binary file built field by field, in either byte order.
class Bytes {
 public:
  explicit Bytes(bool big_endian = false) : big_endian_(big_endian) {}
  Bytes& text(const std::string& s) {
    data_ += s;
    return *this;
  }
  template <class T>
  Bytes& put(T value) {
    static_assert(sizeof(T) <= 8);
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof value);  // fills the low bytes on a little-endian host
    unsigned char raw[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) raw[i] = static_cast<unsigned char>(bits >> (8 * i));
    for (std::size_t i = 0; i < sizeof(T); ++i) data_ += static_cast<char>(raw[big_endian_ ? sizeof(T) - 1 - i : i]);
    return *this;
  }
  const std::string& str() const { return data_; }
  std::size_t size() const { return data_.size(); }

 private:
  bool big_endian_;
  std::string data_;
};

const Corners kSquareLow = {Point{0, 0, 0}, Point{1, 0, 0}, Point{1, 1, 0}};
const Corners kSquareHigh = {Point{0, 0, 0}, Point{1, 1, 0}, Point{0, 1, 0}};

// ---------------------------------------------------------------------------
// OFF

TEST(ReaderOff, TetrahedronFromFile) {
  const std::string path = kDataDir + "tetra.off";
  const SurfaceComplex complex = read_file(path);
  ASSERT_EQ(complex.surfaces.size(), 1u);
  const Surface& surface = complex.surfaces[0];
  EXPECT_EQ(surface.name, "tetra");
  EXPECT_EQ(surface.source, path);
  EXPECT_EQ(complex.vertices.size(), 4u);
  ASSERT_EQ(surface.triangle_count(), 4u);
  EXPECT_EQ(complex.vertices[2], (Point{0, 1, 0}));
  const Part& part = surface.parts.at(0);
  EXPECT_EQ(part.triangles[0], (Triangle{0, 2, 1}));
  EXPECT_EQ(part.triangles[3], (Triangle{1, 2, 3}));
  EXPECT_EQ(part.source_lines, (std::vector<std::uint32_t>{9, 10, 11, 12}));
}

TEST(ReaderOff, HeaderVariantsColorsAndNormals) {
  const std::vector<std::string> files = {
      "COFF 4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 1 1 1 1\n3 0 1 2 255 0 0\n3 0 2 3\n",
      "NOFF\n4 2 5\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n3 0 2 3 0.5 0.5 0.5 1\n",
      "CNOFF\n# counts on their own line\n4 2\n0 0 0 0 0 1 1 0 0\n1 0 0 0 0 1 1 0 0\n1 1 0 0 0 1 1 0 0\n0 1 0 0 0 1 1 "
      "0 0\n"
      "3 0 1 2\n3 0 2 3\n",
  };
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const SurfaceComplex complex = read_content(file, ModelFormat::automatic);
    ASSERT_EQ(complex.surfaces.size(), 1u);
    EXPECT_EQ(complex.surfaces[0].name, "model");
    EXPECT_EQ(corners_of(complex, complex.surfaces[0]), (std::vector<Corners>{kSquareLow, kSquareHigh}));
  }
}

TEST(ReaderOff, PolygonIsFannedFromItsFirstCorner) {
  const SurfaceComplex complex = read_content("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", ModelFormat::off);
  EXPECT_EQ(corners_of(complex, complex.surfaces.at(0)), (std::vector<Corners>{kSquareLow, kSquareHigh}));
  EXPECT_EQ(complex.surfaces[0].parts[0].source_lines, (std::vector<std::uint32_t>{7, 7}));
}

TEST(ReaderOff, MalformedFiles) {
  const std::string triangle_vertices = "0 0 0\n1 0 0\n0 1 0\n";
  expect_content_error("OFF\n3 1 0\n0 0 0\n1 0 0\n", ModelFormat::off, "model.off:4", "truncated");
  expect_content_error("OFF\n3 1 0\n" + triangle_vertices, ModelFormat::off, "model.off:5", "truncated");
  expect_content_error("OFF\n3 1 0\n" + triangle_vertices + "3 0 1 3\n", ModelFormat::off, "model.off:6",
                       "face refers to vertex 3, the file has 3 (indices start at 0)");
  expect_content_error("OFF\n3 1 0\n" + triangle_vertices + "3 0 -1 2\n", ModelFormat::off, "model.off:6", "vertex -1");
  expect_content_error("OFF\n-3 1 0\n", ModelFormat::off, "model.off:2", "negative");
  expect_content_error("OFF\n3 -1 0\n", ModelFormat::off, "model.off:2", "negative");
  expect_content_error("OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", ModelFormat::off, "model.off:4", "finite");
  expect_content_error("OFF\n3 1 0\n0 0 0\n1 0\n", ModelFormat::off, "model.off:4", "three coordinates");
  expect_content_error("OFF\n3 1 0\n" + triangle_vertices + "2 0 1\n", ModelFormat::off, "model.off:6", "at least 3");
  expect_content_error("OFF\n3 1 0\n" + triangle_vertices + "4 0 1 2\n", ModelFormat::off, "model.off:6", "lists 3");
  expect_content_error("OFF\n3 1 0\n" + triangle_vertices + "99999999999999999999 0 1 2\n", ModelFormat::off,
                       "model.off:6", "out of range");
  expect_content_error(raw("\x7f"
                           "ELF\x01\x02\x03\x00\x00garbage"),
                       ModelFormat::off, "model.off:1", "not an OFF file");
  expect_content_error("OFF BINARY\n", ModelFormat::off, "model.off:1", "binary OFF");
  expect_content_error("OFF\n", ModelFormat::off, "model.off:1", "truncated");
  expect_content_error("OFF\n3 0 0\n" + triangle_vertices, ModelFormat::off, "model.off:5", "no faces");
  ReadOptions small;
  small.max_elements = 2;
  expect_content_error("OFF\n3 1 0\n" + triangle_vertices + "3 0 1 2\n", ModelFormat::off, "model.off:2", "limit",
                       small);
  // The dispatcher and the reader both refuse an empty file.
  expect_content_error("", ModelFormat::off, "model.off", "empty");
  SurfaceComplex complex;
  std::istringstream empty;
  expect_parse_error([&] { read_off(empty, "direct.off", "direct", complex, {}); }, "direct.off", "empty");
}

// ---------------------------------------------------------------------------
// OBJ

TEST(ReaderObj, IndexFormsAndIgnoredStatements) {
  const std::string file =
      "# a square\nmtllib square.mtl\nv 0 0 0 1.0\nv 1 0 0 0.5 0.5 0.5\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvn 0 0 1\n"
      "usemtl rock\ns 1\nf 1/1 2/2/1 3//1\nf -4 -2 -1 # relative\nl 1 2\n";
  const SurfaceComplex complex = read_content(file, ModelFormat::obj);
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{"model"}));
  EXPECT_EQ(complex.vertices.size(), 4u);
  EXPECT_EQ(corners_of(complex, complex.surfaces[0]), (std::vector<Corners>{kSquareLow, kSquareHigh}));
  EXPECT_EQ(complex.surfaces[0].parts[0].source_lines, (std::vector<std::uint32_t>{12, 13}));
}

TEST(ReaderObj, GroupsBecomeSurfacesWeldedAlongTheirBorder) {
  const SurfaceComplex complex = read_file(kDataDir + "groups.obj");
  // "empty" has no faces, so no surface; the second "o left" continues the first.
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(complex.vertices.size(), 7u);  // 9 written, the two on the shared edge welded; (9,9,9) is kept unused
  EXPECT_EQ(complex.vertices[0], (Point{9, 9, 9}));
  EXPECT_EQ(corners_of(complex, complex.surfaces[0]), (std::vector<Corners>{kSquareLow, kSquareHigh}));
  const Point a{1, 0, 0}, b{2, 0, 0}, c{2, 1, 0}, d{1, 1, 0};
  EXPECT_EQ(corners_of(complex, complex.surfaces[1]), (std::vector<Corners>{{a, b, c}, {a, c, d}}));
  EXPECT_EQ(complex.surfaces[0].parts[0].triangles[0][1], complex.surfaces[1].parts[0].triangles[0][0]);
  EXPECT_EQ(complex.surfaces[0].parts[0].source_lines, (std::vector<std::uint32_t>{13, 24}));
}

TEST(ReaderObj, FacesBeforeAnyGroupGoToTheStem) {
  const SurfaceComplex complex =
      read_content("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\ng lid\nf 1 3 2\n", ModelFormat::obj);
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{"model", "lid"}));
  EXPECT_EQ(corners_of(complex, complex.surfaces[0]), (std::vector<Corners>{kSquareLow, kSquareHigh}));
  EXPECT_EQ(complex.surfaces[1].triangle_count(), 1u);
}

TEST(ReaderObj, MalformedFiles) {
  const std::string square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
  expect_content_error(square + "f 1 2 5\n", ModelFormat::obj, "model.obj:5",
                       "face refers to vertex 5, the file has 4 before this line (indices start at 1)");
  expect_content_error(square + "f 1 2 0\n", ModelFormat::obj, "model.obj:5", "index 0");
  expect_content_error(square + "f -1 -2 -5\n", ModelFormat::obj, "model.obj:5", "vertex -5");
  expect_content_error(square + "f 1 2\n", ModelFormat::obj, "model.obj:5", "at least 3");
  expect_content_error(square + "f 1 2 x/1\n", ModelFormat::obj, "model.obj:5", "expected an integer");
  expect_content_error("v 0 0 0\nv 1 nan 0\n", ModelFormat::obj, "model.obj:2", "finite");
  expect_content_error("v 0 0 0\nv 1 inf 0\n", ModelFormat::obj, "model.obj:2", "finite");
  expect_content_error("v 0 0\n", ModelFormat::obj, "model.obj:1", "three coordinates");
  expect_content_error(square, ModelFormat::obj, "model.obj:4", "no faces");
  expect_content_error(square + "\x01\x02\x03\xff\xfe garbage\n", ModelFormat::obj, "model.obj:5",
                       "unknown OBJ statement");
  ReadOptions small;
  small.max_elements = 3;
  expect_content_error(square + "f 1 2 3\n", ModelFormat::obj, "model.obj:4", "limit", small);
  SurfaceComplex complex;
  std::istringstream empty;
  expect_parse_error([&] { read_obj(empty, "direct.obj", "direct", complex, {}); }, "direct.obj", "empty");
}

// ---------------------------------------------------------------------------
// STL

TEST(ReaderStl, AsciiTwoSolidsWelded) {
  const SurfaceComplex complex = read_file(kDataDir + "two_solids.stl");
  // The second solid has no name: it is named after the file. Keywords may be upper case.
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{"top", "two_solids"}));
  EXPECT_EQ(complex.vertices.size(), 5u);  // 9 written, welded
  const Point a{0, 0, 1}, b{1, 0, 1}, c{1, 1, 1}, d{0, 1, 1}, e{0, 0, 0};
  EXPECT_EQ(corners_of(complex, complex.surfaces[0]), (std::vector<Corners>{{a, b, c}, {a, c, d}}));
  EXPECT_EQ(corners_of(complex, complex.surfaces[1]), (std::vector<Corners>{{a, d, e}}));
  EXPECT_EQ(complex.surfaces[0].parts[0].source_lines, (std::vector<std::uint32_t>{2, 9}));
  EXPECT_EQ(complex.surfaces[1].parts[0].source_lines, (std::vector<std::uint32_t>{18}));
}

// A binary STL of the unit square; `header` fills the first of its 80 bytes.
Bytes binary_stl(const std::string& header, std::uint32_t declared_count, const std::vector<Corners>& triangles) {
  Bytes bytes;
  bytes.text(header).text(std::string(80 - header.size(), ' ')).put(declared_count);
  for (const Corners& t : triangles) {
    for (float n : {0.0f, 0.0f, -1.0f}) bytes.put(n);  // a wrong normal: the winding decides
    for (const Point& p : t)
      for (double coordinate : p) bytes.put(static_cast<float>(coordinate));
    bytes.put(std::uint16_t{0});
  }
  return bytes;
}

TEST(ReaderStl, BinaryIsReadWhateverItsHeaderSays) {
  const Point a{548800.25, 7816600.5, -9000}, b{548801.25, 7816600.5, -9000}, c{548801.25, 7816601.5, -9000};
  const Point d{548800.25, 7816601.5, -9000};
  const std::vector<Corners> square = {{a, b, c}, {a, c, d}};
  for (const char* header : {"binary STL from a test", "solid but binary all the same"}) {
    SCOPED_TRACE(header);
    const std::string data = binary_stl(header, 2, square).str();
    ASSERT_EQ(data.size(), 84u + 2 * 50);
    const SurfaceComplex complex = read_content(data, ModelFormat::stl);
    ASSERT_EQ(names_of(complex), (std::vector<std::string>{"model"}));
    EXPECT_EQ(complex.vertices.size(), 4u);
    EXPECT_EQ(corners_of(complex, complex.surfaces[0]), square);  // float32 values, exact in double
    EXPECT_TRUE(complex.surfaces[0].parts[0].source_lines.empty());
  }
}

TEST(ReaderStl, MalformedFiles) {
  const std::vector<Corners> square = {kSquareLow, kSquareHigh};
  expect_content_error(binary_stl("binary", 3, square).str(), ModelFormat::stl, "model.stl: byte 80",
                       "header says 3 triangles, which need 84 + 50 x 3 = 234 bytes, but the file has 184 bytes");
  std::string truncated = binary_stl("binary", 2, square).str();
  truncated.resize(150);
  expect_content_error(truncated, ModelFormat::stl, "model.stl: byte 80", "the file has 150 bytes");
  expect_content_error(binary_stl("solid x", 4'000'000'000u, square).str(), ModelFormat::stl, "model.stl: byte 80",
                       "200000000084 bytes");
  Bytes nan_data = binary_stl("binary", 1, {kSquareLow});
  std::string with_nan = nan_data.str();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&with_nan[84 + 12 + 12], &nan, 4);  // x of the second vertex
  expect_content_error(with_nan, ModelFormat::stl, "model.stl: byte 108", "not a finite number");
  ReadOptions small;
  small.max_elements = 1;
  expect_content_error(binary_stl("binary", 2, square).str(), ModelFormat::stl, "model.stl: byte 80", "limit", small);
  expect_content_error(binary_stl("binary", 0, {}).str(), ModelFormat::stl, "model.stl", "no faces");
  expect_content_error("\x01\x02garbage", ModelFormat::stl, "model.stl: byte 0", "needs 84 bytes");

  const std::string facet =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n";
  expect_content_error("solid s\n" + facet, ModelFormat::stl, "model.stl:8", "truncated");
  expect_content_error("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", ModelFormat::stl, "model.stl:4",
                       "truncated");
  expect_content_error("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 nan 0\n", ModelFormat::stl, "model.stl:4",
                       "finite");
  expect_content_error("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
                       ModelFormat::stl, "model.stl:6", "at least 3");
  expect_content_error("solid s\nfacet normal 0 0 1\nvertex 0 0 0\n", ModelFormat::stl, "model.stl:3", "outer loop");
  expect_content_error("solid s\n" + facet + "endsolid s\ngarbage\n", ModelFormat::stl, "model.stl:10",
                       "expected 'solid");
  expect_content_error("solid s\nendsolid s\n", ModelFormat::stl, "model.stl:2", "no faces");
}

// ---------------------------------------------------------------------------
// PLY

TEST(ReaderPly, AsciiWithExtraPropertiesAndElements) {
  const SurfaceComplex complex = read_file(kDataDir + "square_extras.ply");
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{"square_extras"}));
  EXPECT_EQ(complex.vertices.size(), 4u);
  const Point a{0, 0, 0}, b{1, 0, 0}, c{1, 1, 0.5}, d{0, 1, 0.5};
  EXPECT_EQ(corners_of(complex, complex.surfaces[0]), (std::vector<Corners>{{a, b, c}, {a, c, d}}));
  EXPECT_EQ(complex.surfaces[0].parts[0].source_lines, (std::vector<std::uint32_t>{29, 30}));
}

TEST(ReaderPly, TypeAliasesVertexIndexAndPolygons) {
  const std::string file =
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uint8 int32 vertex_index\nelement vertex 4\n"
      "property int16 x\nproperty float64 y\nproperty float32 z\nend_header\n4 0 1 2 3\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  const SurfaceComplex complex = read_content(file, ModelFormat::automatic);
  EXPECT_EQ(corners_of(complex, complex.surfaces.at(0)), (std::vector<Corners>{kSquareLow, kSquareHigh}));
  EXPECT_EQ(complex.surfaces[0].parts[0].source_lines, (std::vector<std::uint32_t>{10, 10}));
}

// A binary PLY of the unit square as one quad, the faces first, with
// properties and an element we do not use.
std::string binary_ply(bool big_endian, std::uint32_t vertex_count = 4, std::int32_t last_index = 3) {
  Bytes bytes(big_endian);
  bytes.text("ply\r\nformat ")
      .text(big_endian ? "binary_big_endian" : "binary_little_endian")
      .text(
          " 1.0\ncomment extra stuff\nobj_info none\n"
          "element face 1\nproperty uchar flags\nproperty list uchar int vertex_indices\nproperty float quality\n"
          "element material 2\nproperty list ushort double weights\nproperty short id\n"
          "element vertex " +
          std::to_string(vertex_count) +
          "\n"
          "property float x\nproperty double y\nproperty uchar red\nproperty int z\n"
          "end_header\n");
  bytes.put(std::uint8_t{7}).put(std::uint8_t{4});
  for (std::int32_t i : {0, 1, 2, last_index}) bytes.put(i);
  bytes.put(0.5f);
  bytes.put(std::uint16_t{2}).put(1.0).put(2.0).put(std::int16_t{-1});
  bytes.put(std::uint16_t{0}).put(std::int16_t{-2});
  const double xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const auto& p : xy) bytes.put(static_cast<float>(p[0])).put(p[1]).put(std::uint8_t{200}).put(std::int32_t{-3});
  return bytes.str();
}

TEST(ReaderPly, BinaryBothByteOrders) {
  for (bool big_endian : {false, true}) {
    SCOPED_TRACE(big_endian ? "big endian" : "little endian");
    const SurfaceComplex complex = read_content(binary_ply(big_endian), ModelFormat::ply);
    ASSERT_EQ(names_of(complex), (std::vector<std::string>{"model"}));
    const Point a{0, 0, -3}, b{1, 0, -3}, c{1, 1, -3}, d{0, 1, -3};
    EXPECT_EQ(corners_of(complex, complex.surfaces[0]), (std::vector<Corners>{{a, b, c}, {a, c, d}}));
    EXPECT_TRUE(complex.surfaces[0].parts[0].source_lines.empty());
  }
}

TEST(ReaderPly, MalformedFiles) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n";
  expect_content_error(header + vertices + "3 0 1 3\n", ModelFormat::ply, "model.ply:13",
                       "face refers to vertex 3, the file has 3 (indices start at 0)");
  expect_content_error(header + vertices, ModelFormat::ply, "model.ply:12", "truncated");
  expect_content_error(header + "0 0 0\n1 nan 0\n", ModelFormat::ply, "model.ply:11", "finite");
  expect_content_error(header + vertices + "2 0 1\n", ModelFormat::ply, "model.ply:13", "at least 3");
  expect_content_error(header + vertices + "3 0 1\n", ModelFormat::ply, "model.ply:13", "declares 3 values");
  expect_content_error(header + vertices + "3 0 1 2 7\n", ModelFormat::ply, "model.ply:13", "values more");
  expect_content_error(header + "0 0\n", ModelFormat::ply, "model.ply:10", "ends before property 'z'");
  expect_content_error("ply\nformat ascii 1.0\nelement vertex -3\n", ModelFormat::ply, "model.ply:3", "negative");
  expect_content_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n", ModelFormat::ply, "model.ply:4",
                       "end_header");
  expect_content_error("ply\nformat text 1.0\n", ModelFormat::ply, "model.ply:2", "unknown PLY format");
  expect_content_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\n", ModelFormat::ply, "model.ply:4",
                       "unknown property type");
  expect_content_error("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nend_header\n", ModelFormat::ply,
                       "model.ply:3", "no scalar property 'y'");
  expect_content_error("ply\nformat ascii 1.0\nelement edge 0\nend_header\n", ModelFormat::ply, "model.ply:4",
                       "no 'vertex' element");
  expect_content_error(
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 0\nproperty int vertex_indices\nend_header\n",
      ModelFormat::ply, "model.ply:7", "no list property");
  expect_content_error(raw("\x89PNG\r\n\x1a\n\x00\x00"), ModelFormat::ply, "model.ply:1", "not a PLY file");
  ReadOptions small;
  small.max_elements = 2;
  expect_content_error(header + vertices + "3 0 1 2\n", ModelFormat::ply, "model.ply:3", "limit", small);
  SurfaceComplex complex;
  std::istringstream empty;
  expect_parse_error([&] { read_ply(empty, "direct.ply", "direct", complex, {}); }, "direct.ply", "empty");

  // Binary: the byte offset counts from the start of the file, header included.
  const std::string good = binary_ply(false);
  auto header_size = [](const std::string& ply) { return ply.find("end_header\n") + 11; };
  auto byte = [](std::size_t offset) { return "model.ply: byte " + std::to_string(offset); };
  const std::size_t vertex_data = header_size(good) + 22 + 20 + 4;  // after the face and the two materials
  const std::string out_of_range = binary_ply(false, 4, 4), negative = binary_ply(true, 4, -1);
  expect_content_error(out_of_range, ModelFormat::ply, byte(header_size(out_of_range) + 14),
                       "face refers to vertex 4, the file has 4");
  expect_content_error(negative, ModelFormat::ply, byte(header_size(negative) + 14), "vertex -1");
  const std::string five = binary_ply(false, 5), millions = binary_ply(false, 4'000'000);
  expect_content_error(five, ModelFormat::ply, byte(header_size(five) + 46),
                       "element 'vertex' declares 5 entries of at least 17 bytes, but only 68 bytes remain");
  expect_content_error(millions, ModelFormat::ply, byte(header_size(millions) + 46), "truncated");
  std::string with_nan = good;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&with_nan[vertex_data + 17 + 4], &nan, 8);  // y of the second vertex
  expect_content_error(with_nan, ModelFormat::ply, byte(vertex_data + 21), "y is not a finite");
  std::string huge_list = good;
  huge_list[header_size(good) + 22] = '\xff';  // the first material's list count
  huge_list[header_size(good) + 23] = '\xff';
  expect_content_error(huge_list, ModelFormat::ply, byte(header_size(good) + 22), "declares 65535 values");
  // Cut inside the face's corner list, then inside its quality.
  expect_content_error(good.substr(0, header_size(good) + 10), ModelFormat::ply, byte(header_size(good) + 1),
                       "only 8 bytes remain (is the file truncated?)");
  expect_content_error(good.substr(0, header_size(good) + 20), ModelFormat::ply, byte(header_size(good) + 18),
                       "property 'quality' of element 'face' needs 4 bytes, 2 remain");
}

// ---------------------------------------------------------------------------
// VTK PolyData

// A binary legacy VTK file (big endian) of `points` and one polygon list;
// `declared` is the count of integers its POLYGONS line gives (the list's size when 0).
std::string binary_legacy(const std::vector<float>& points, const std::vector<std::int32_t>& polygons,
                          std::size_t declared = 0) {
  Bytes bytes(true);
  bytes.text("# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS " + std::to_string(points.size() / 3) +
             " float\n");
  for (float c : points) bytes.put(c);
  bytes.text("\nPOLYGONS 1 " + std::to_string(declared ? declared : polygons.size()) + "\n");
  for (std::int32_t i : polygons) bytes.put(i);
  return bytes.text("\n").str();
}

// surface_ids.vtp (written by VTK: appended base64, zlib, Int64 ids, float32
// points, as GemPy writes) holds a vertex cell, a line cell, two triangles and
// a quad, and a triangle strip, with a SurfaceIDs cell array 0 0 7 7 8 9.
void expect_surface_ids_model(const SurfaceComplex& complex, const std::string& stem) {
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{stem + "_7", stem + "_8", stem + "_9"}));
  EXPECT_EQ(complex.vertices.size(), 8u);
  auto p = [](double x, double y) { return Point{548800.25 + x, 7816600.5 + y, -9000}; };
  EXPECT_EQ(corners_of(complex, complex.surfaces[0]),
            (std::vector<Corners>{{p(0, 0), p(1, 0), p(1, 1)}, {p(0, 0), p(1, 1), p(0, 1)}}));
  EXPECT_EQ(corners_of(complex, complex.surfaces[1]),
            (std::vector<Corners>{{p(0, 1), p(1, 1), p(1, 2)}, {p(0, 1), p(1, 2), p(0, 2)}}));
  // Strip 1 4 2 5: the second triangle swaps its first two corners to keep the orientation.
  EXPECT_EQ(corners_of(complex, complex.surfaces[2]),
            (std::vector<Corners>{{p(1, 0), p(2, 0), p(1, 1)}, {p(1, 1), p(2, 0), p(2, 1)}}));
}

TEST(ReaderVtk, XmlSurfaceIdsSplitSurfaces) {
  const SurfaceComplex complex = read_file(kDataDir + "surface_ids.vtp");
  expect_surface_ids_model(complex, "surface_ids");
}

TEST(ReaderVtk, LegacyPolygonsStripsAndRegionIds) {
  const SurfaceComplex complex = read_file(kDataDir + "strip_regions.vtk");
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{"strip_regions_3", "strip_regions_5"}));
  EXPECT_EQ(corners_of(complex, complex.surfaces[0]), (std::vector<Corners>{kSquareLow, kSquareHigh}));
  const Point b{1, 0, 0}, c{1, 1, 0}, e{2, 0, 0}, f{2, 1, 0};
  EXPECT_EQ(corners_of(complex, complex.surfaces[1]), (std::vector<Corners>{{b, e, c}, {c, e, f}}));
}

TEST(ReaderVtk, WithoutSurfaceIdsOneSurface) {
  const std::string file =
      "# vtk DataFile Version 3.0\nsquare\nASCII\nDATASET POLYDATA\nPOINTS 4 float\n0 0 0 1 0 0 1 1 0 0 1 0\n"
      "POLYGONS 2 8\n3 0 1 2\n3 0 2 3\nCELL_DATA 2\nSCALARS other int 1\nLOOKUP_TABLE default\n4 4\n";
  const SurfaceComplex complex = read_content(file, ModelFormat::automatic);
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{"model"}));
  EXPECT_EQ(corners_of(complex, complex.surfaces[0]), (std::vector<Corners>{kSquareLow, kSquareHigh}));
}

// A hand-written ASCII VTP of the unit square as one quad; `offset` is its one cell offset.
std::string ascii_vtp(const std::string& offset = "4") {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
         "<PolyData>\n<Piece NumberOfPoints=\"4\" NumberOfPolys=\"1\">\n<Points>\n"
         "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 1 1 0 0 1 0</DataArray>\n"
         "</Points>\n<Polys>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>\n"
         "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">" +
         offset +
         "</DataArray>\n"
         "</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
}

TEST(ReaderVtk, HandWrittenAsciiXml) {
  const SurfaceComplex complex = read_content(ascii_vtp(), ModelFormat::automatic);
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{"model"}));
  EXPECT_EQ(corners_of(complex, complex.surfaces[0]), (std::vector<Corners>{kSquareLow, kSquareHigh}));
}

TEST(ReaderVtk, MalformedFilesAreParseErrorsAndVtkStaysQuiet) {
  std::ifstream in(kDataDir + "surface_ids.vtp", std::ios::binary);
  const std::string vtp((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(vtp.size(), 600u);
  const std::string legacy_head = "# vtk DataFile Version 3.0\nx\nASCII\n";
  const std::string legacy_triangle = legacy_head + "DATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n";

  testing::internal::CaptureStderr();
  expect_content_error("<?xml version=\"1.0\"?>\n\x01\x02 garbage", ModelFormat::vtp, "model.vtp",
                       "VTK cannot read the file");
  expect_content_error(vtp.substr(0, 600), ModelFormat::vtp, "model.vtp", "unclosed token");
  expect_content_error(vtp.substr(0, vtp.size() - 200), ModelFormat::vtp, "model.vtp", "VTK cannot read");
  expect_content_error(legacy_head + "DATASET UNSTRUCTURED_GRID\nPOINTS 0 float\n", ModelFormat::vtk_legacy,
                       "model.vtk", "POLYDATA");
  expect_content_error(legacy_triangle + "POLYGONS 1 4\n3 0 1 9\n", ModelFormat::vtk_legacy, "model.vtk: cell 0",
                       "face refers to vertex 9, the file has 3 (indices start at 0)");
  expect_content_error(legacy_triangle + "POLYGONS 1 3\n2 0 1\n", ModelFormat::vtk_legacy, "model.vtk: cell 0",
                       "at least 3");
  expect_content_error(legacy_head + "DATASET POLYDATA\nPOINTS 2 float\n0 0 0 1 0 0\nLINES 1 3\n2 0 1\n",
                       ModelFormat::vtk_legacy, "model.vtk", "no polygons");
  // VTK's ASCII parser refuses "nan" itself; a binary legacy file carries one through.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  expect_content_error(binary_legacy({0, 0, 0, 1, nan, 0, 0, 1, 0}, {3, 0, 1, 2}), ModelFormat::vtk_legacy,
                       "model.vtk: point 1", "finite");
  expect_content_error("garbage", ModelFormat::vtk_legacy, "model.vtk", "VTK cannot read");
  ReadOptions small;
  small.max_elements = 4;
  expect_content_error(vtp, ModelFormat::vtp, "model.vtp:4", "NumberOfPoints count 8 exceeds the limit", small);
  // Counts VTK would allocate for, and cell lists VTK 9.1 would crash on, are checked before VTK reads.
  std::string huge_points = vtp;
  huge_points.replace(huge_points.find("NumberOfPoints=\"8\""), 18, "NumberOfPoints=\"50000000\"");
  expect_content_error(huge_points, ModelFormat::vtp, "model.vtp:4", "more than a file of");
  std::string many_blocks = vtp;  // the SurfaceIDs array's header now declares 2^32 - 1 compressed blocks
  many_blocks.replace(many_blocks.find("_AQAAAA"), 7, "_/////w");
  expect_content_error(many_blocks, ModelFormat::vtp, "model.vtp:8", "'SurfaceIDs' declares 4294967295 blocks");
  // VTK sizes the connectivity by the last cell offset before reading it.
  expect_content_error(ascii_vtp("2000000000"), ModelFormat::vtp, "model.vtp:10",
                       "Polys connectivity count 2000000000");
  expect_content_error(legacy_head + "DATASET POLYDATA\nPOINTS 100000000 float\n0 0 0\n", ModelFormat::vtk_legacy,
                       "model.vtk:5", "more than a file of");
  expect_content_error(legacy_triangle + "POLYGONS 1 4\n3 0 x 2\n", ModelFormat::vtk_legacy, "model.vtk:8",
                       "expected an integer in the polygons list, found 'x'");
  expect_content_error(legacy_triangle + "POLYGONS 1 4\n3 0 1\n", ModelFormat::vtk_legacy, "model.vtk:7",
                       "polygons declares 4 values, the file ends after 3");
  expect_content_error(legacy_triangle + "POLYGONS 1 5\n9 0 1 2 0\n", ModelFormat::vtk_legacy, "model.vtk:7",
                       "polygons cell 0 does not fit");
  expect_content_error(legacy_triangle + "POLYGONS 1 4\n3 0 1 2\nCELL_DATA 1\nFIELD f 1\nids 1 99999999 int\n",
                       ModelFormat::vtk_legacy, "model.vtk:11", "more than a file of");
  expect_content_error(binary_legacy({0, 0, 0, 1, 0, 0, 0, 1, 0}, {3, 0}, 4), ModelFormat::vtk_legacy, "model.vtk:7",
                       "polygons needs 16 bytes, only 9 follow");
  SurfaceComplex complex;
  expect_parse_error([&] { read_vtk_polydata("", true, "direct.vtp", "direct", complex, {}); }, "direct.vtp", "empty");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

#ifdef GEOTET_TEST_HAS_VTK
TEST(ReaderVtk, WrittenByVtkFromTheTest) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double xy[8][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}, {2, 1}, {0, 2}, {1, 2}};
  for (const auto& p : xy) points->InsertNextPoint(548800.25 + p[0], 7816600.5 + p[1], -9000.0);
  vtkNew<vtkPolyData> polydata;
  polydata->SetPoints(points);
  vtkNew<vtkCellArray> verts, lines, polys, strips;
  const vtkIdType vert[] = {0}, line[] = {0, 1}, low[] = {0, 1, 2}, high[] = {0, 2, 3}, quad[] = {3, 2, 7, 6},
                  strip[] = {1, 4, 2, 5};
  verts->InsertNextCell(1, vert);
  lines->InsertNextCell(2, line);
  polys->InsertNextCell(3, low);
  polys->InsertNextCell(3, high);
  polys->InsertNextCell(4, quad);
  strips->InsertNextCell(4, strip);
  polydata->SetVerts(verts);
  polydata->SetLines(lines);
  polydata->SetPolys(polys);
  polydata->SetStrips(strips);
  vtkNew<vtkIntArray> ids;
  ids->SetName("SurfaceIDs");
  for (int value : {0, 0, 7, 7, 8, 9}) ids->InsertNextValue(value);
  polydata->GetCellData()->AddArray(ids);

  vtkNew<vtkXMLPolyDataWriter> xml;
  xml->SetInputData(polydata);
  xml->WriteToOutputStringOn();
  ASSERT_TRUE(xml->Write());
  expect_surface_ids_model(read_content(xml->GetOutputString(), ModelFormat::automatic), "model");

  vtkNew<vtkPolyDataWriter> legacy;
  legacy->SetInputData(polydata);
  legacy->WriteToOutputStringOn();
  legacy->SetFileTypeToBinary();
  ASSERT_TRUE(legacy->Write());
  expect_surface_ids_model(read_content(legacy->GetOutputStdString(), ModelFormat::vtk_legacy), "model");
}
#endif

// ---------------------------------------------------------------------------
// Dispatch and welding across files

TEST(ReaderDispatch, ContentDecidesForAStreamExtensionForAFile) {
  std::ifstream ply(kDataDir + "square_extras.ply", std::ios::binary);
  SurfaceComplex complex;
  read_model_stream(ply, "<stdin>", "stdin", ModelFormat::automatic, complex, {});
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{"stdin"}));
  EXPECT_EQ(complex.triangle_count(), 2u);

  // A binary STL has no magic: only the .stl extension tells.
  const std::string path = testing::TempDir() + "geotet_reader_dispatch.stl";
  {
    std::ofstream out(path, std::ios::binary);
    out << binary_stl("no magic here", 2, {kSquareLow, kSquareHigh}).str();
  }
  const SurfaceComplex from_file = read_file(path);
  std::remove(path.c_str());
  ASSERT_EQ(names_of(from_file), (std::vector<std::string>{"geotet_reader_dispatch"}));
  EXPECT_EQ(corners_of(from_file, from_file.surfaces[0]), (std::vector<Corners>{kSquareLow, kSquareHigh}));
}

TEST(ReaderWeld, SurfacesOfDifferentFilesShareVertices) {
  const SurfaceComplex complex = read_models({kDataDir + "tetra.off", kDataDir + "strip_regions.vtk"});
  ASSERT_EQ(names_of(complex), (std::vector<std::string>{"tetra", "strip_regions_3", "strip_regions_5"}));
  // (0,0,0), (1,0,0) and (0,1,0) of the tetrahedron are also corners of the quad.
  EXPECT_EQ(complex.vertices.size(), 4u + 6u - 3u);
  EXPECT_EQ(complex.surfaces[1].parts[0].triangles[0], (Triangle{0, 1, 4}));
}

// ---------------------------------------------------------------------------
// Real data: the Claudius GemPy surfaces, checked against SOURCE.txt.

struct SourceCounts {
  std::size_t vertices = 0, triangles = 0, duplicated_vertices = 0;
};

// The per-surface statistics line of SOURCE.txt: name type nV nT border comp dupV degen ...
bool find_source_counts(const std::string& source_txt, const std::string& name, SourceCounts& counts) {
  std::istringstream in(source_txt);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first, type;
    std::size_t border = 0, components = 0;
    if (words >> first && first == name &&
        words >> type >> counts.vertices >> counts.triangles >> border >> components >> counts.duplicated_vertices)
      return true;
  }
  return false;
}

TEST(ReaderRealData, ClaudiusSurfacesMatchSourceTxt) {
  const std::string dir = std::string(GEOTET_SHARED_DATA) + "/claudius/";
  std::ifstream source(dir + "SOURCE.txt");
  if (!source) GTEST_SKIP() << "no shared data at " << dir;
  const std::string source_txt((std::istreambuf_iterator<char>(source)), std::istreambuf_iterator<char>());
  for (int n = 0; n < 5; ++n) {
    const std::string name = "Claudius_surfaces_" + std::to_string(n) + ".vtp";
    SCOPED_TRACE(name);
    SourceCounts expected;
    ASSERT_TRUE(find_source_counts(source_txt, name, expected));
    const SurfaceComplex complex = read_file(dir + name);
    ASSERT_EQ(complex.surfaces.size(), 1u);
    EXPECT_EQ(complex.surfaces[0].name, "Claudius_surfaces_" + std::to_string(n));
    EXPECT_EQ(complex.triangle_count(), expected.triangles);
    // Points with identical coordinates are welded into one.
    EXPECT_EQ(complex.vertices.size(), expected.vertices - expected.duplicated_vertices);
  }
}

}  // namespace
