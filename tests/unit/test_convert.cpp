// mesh2flac3d and mesh2vtu: the FLAC3D grid writer and its skin sides, the
// Gmsh and VTU readers, the VTU/VTP writers.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "geotet/error.hpp"
#include "geotet/flac3d.hpp"
#include "geotet/geometry.hpp"
#include "geotet/gmsh.hpp"
#include "geotet/medit.hpp"
#include "geotet/mesh_io.hpp"
#include "geotet/mesh_topology.hpp"
#include "geotet/model_io.hpp"
#include "geotet/vtu.hpp"

using namespace geotet;

namespace {

const std::string kDataDir = std::string(GEOTET_SOURCE_DIR) + "/tests/data/convert/";

// A box of n x n x n cubes of side h, each split into the 6 tetrahedra of
// Kuhn's subdivision (half of them left-handed as listed), z from -n h to 0.
// Subdomain 1 "sandstone" below z = -n h / 2, 2 "clay cap" above; surface 1
// "horizon_1" between them, surface 2 "box" the whole boundary.
TetMesh box_mesh(int n = 4, double h = 100.0) {
  TetMesh m;
  const int s = n + 1;
  auto id = [s](int i, int j, int k) { return static_cast<std::uint32_t>(i + s * (j + s * k)); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        m.vertices.push_back({i * h, j * h, (k - n) * h});
        m.vertex_refs.push_back(0);
      }
  static constexpr int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : kPerm) {
          int c[3] = {0, 0, 0};
          Tetrahedron t{};
          t[0] = id(i, j, k);
          for (int v = 1; v <= 2; ++v) {
            c[p[v - 1]] = 1;
            t[v] = id(i + c[0], j + c[1], k + c[2]);
          }
          t[3] = id(i + 1, j + 1, k + 1);
          m.tetrahedra.push_back(t);
          m.tetrahedron_refs.push_back(k < n / 2 ? 1 : 2);
        }
  // A square split along its diagonal from the smallest to the largest corner,
  // as Kuhn's tetrahedra split it.
  auto square = [&](std::uint32_t c00, std::uint32_t c10, std::uint32_t c01, std::uint32_t c11, int ref) {
    m.triangles.push_back({c00, c10, c11});
    m.triangles.push_back({c00, c11, c01});
    m.triangle_refs.push_back(ref);
    m.triangle_refs.push_back(ref);
  };
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      square(id(a, b, n / 2), id(a + 1, b, n / 2), id(a, b + 1, n / 2), id(a + 1, b + 1, n / 2), 1);
      for (int side : {0, n}) {
        square(id(a, b, side), id(a + 1, b, side), id(a, b + 1, side), id(a + 1, b + 1, side), 2);
        square(id(a, side, b), id(a + 1, side, b), id(a, side, b + 1), id(a + 1, side, b + 1), 2);
        square(id(side, a, b), id(side, a + 1, b), id(side, a, b + 1), id(side, a + 1, b + 1), 2);
      }
    }
  m.subdomain_names = {{1, "sandstone"}, {2, "clay cap"}};
  m.surface_names = {{1, "horizon_1"}, {2, "box"}};
  return m;
}

// Two tetrahedra sharing the triangle "fault"; the second is given
// left-handed, the last vertex is used by neither.
TetMesh two_tetrahedra() {
  TetMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0.1}, {1, 1, 1.5}, {5, 5, 5}};
  m.vertex_refs.assign(m.vertices.size(), 0);
  m.tetrahedra = {{0, 1, 2, 3}, {1, 3, 2, 4}};
  m.tetrahedron_refs = {1, 2};
  m.triangles = {{1, 2, 3}};
  m.triangle_refs = {5};
  m.subdomain_names = {{1, "sand stone"}};
  m.surface_names = {{5, "fault"}};
  return m;
}

// A FLAC3D grid as read back, with the format rules checked on the way.
struct Grid {
  std::map<std::uint32_t, Point> gridpoints;
  std::map<std::uint32_t, std::array<std::uint32_t, 4>> zones;
  std::map<std::uint32_t, std::array<std::uint32_t, 3>> faces;
  std::map<std::string, std::vector<std::uint32_t>> zone_groups;  // "name|slot"
  std::map<std::string, std::vector<std::uint32_t>> face_groups;
  std::vector<std::string> problems;
};

Grid parse_grid(const std::string& text) {
  Grid g;
  std::istringstream in(text);
  std::string line;
  std::vector<std::uint32_t>* list = nullptr;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string at = "line " + std::to_string(number) + ": ";
    if (line.empty()) {
      g.problems.push_back(at + "blank line");
      continue;
    }
    std::istringstream words(line);
    if (line[0] == ' ') {
      if (!list) {
        g.problems.push_back(at + "id list outside a group");
        continue;
      }
      std::size_t count = 0;
      for (std::uint32_t id; words >> id; ++count) list->push_back(id);
      if (count > 20) g.problems.push_back(at + "more than 20 ids");
      continue;
    }
    std::string head;
    words >> head;
    list = nullptr;
    if (head == "*") continue;
    if (head == "G") {
      std::uint32_t id;
      Point p;
      words >> id >> p[0] >> p[1] >> p[2];
      g.gridpoints[id] = p;
    } else if (head == "Z") {
      std::string type;
      std::uint32_t id;
      std::array<std::uint32_t, 4> v{};
      words >> type >> id >> v[0] >> v[1] >> v[2] >> v[3];
      if (type != "T4") g.problems.push_back(at + "zone type " + type);
      g.zones[id] = v;
    } else if (head == "F") {
      std::string type;
      std::uint32_t id;
      std::array<std::uint32_t, 3> v{};
      words >> type >> id >> v[0] >> v[1] >> v[2];
      g.faces[id] = v;
    } else if (head == "ZGROUP" || head == "FGROUP") {
      const auto q1 = line.find('"'), q2 = line.find('"', q1 + 1);
      const auto slot = line.find(" SLOT ", q2);
      if (q1 == std::string::npos || q2 == std::string::npos || slot == std::string::npos) {
        g.problems.push_back(at + "bad group header");
        continue;
      }
      std::string slot_name = line.substr(slot + 6);
      if (slot_name.size() >= 2 && slot_name.front() == '"') slot_name = slot_name.substr(1, slot_name.size() - 2);
      const std::string key = line.substr(q1 + 1, q2 - q1 - 1) + "|" + slot_name;
      auto& groups = head == "ZGROUP" ? g.zone_groups : g.face_groups;
      if (groups.count(key)) g.problems.push_back(at + "group " + key + " twice");
      list = &groups[key];
    } else {
      g.problems.push_back(at + "unexpected line " + line);
    }
  }
  for (const auto& groups : {g.zone_groups, g.face_groups})
    for (const auto& [name, ids] : groups)
      if (ids.empty()) g.problems.push_back("empty group " + name);
  return g;
}

std::string flac3d_text(const TetMesh& mesh, Flac3dOptions options = {}) {
  std::ostringstream out;
  write_flac3d(out, mesh, options);
  return out.str();
}

double det(const Grid& g, const std::array<std::uint32_t, 4>& z) {
  const Point &p0 = g.gridpoints.at(z[0]), &p1 = g.gridpoints.at(z[1]), &p2 = g.gridpoints.at(z[2]),
              &p3 = g.gridpoints.at(z[3]);
  return signed_volume(p0, p1, p2, p3);
}

// Every F record is a face of some zone.
std::size_t faces_not_of_zones(const Grid& g) {
  std::set<std::array<std::uint32_t, 3>> zone_faces;
  for (const auto& [id, z] : g.zones)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::uint32_t, 3> f{};
      int k = 0;
      for (int v = 0; v < 4; ++v)
        if (v != skip) f[k++] = z[v];
      std::sort(f.begin(), f.end());
      zone_faces.insert(f);
    }
  std::size_t missing = 0;
  for (auto [id, f] : g.faces) {
    std::sort(f.begin(), f.end());
    missing += !zone_faces.count(f);
  }
  return missing;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "geotet_convert_" + std::to_string(::getpid()) + "_" + name;
}

template <class F>
Error error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no Error thrown";
  return Error("", "");
}

}  // namespace

// ---------------------------------------------------------------- skin sides

TEST(ConvertSkin, BoxHasExactlySixSides) {
  const TetMesh mesh = box_mesh();
  const std::vector<BoundarySide> sides = classify_skin(mesh);
  ASSERT_EQ(sides.size(), 6u);
  std::map<std::string, Point> expected = {{"East", {1, 0, 0}},   {"West", {-1, 0, 0}}, {"North", {0, 1, 0}},
                                           {"South", {0, -1, 0}}, {"Top", {0, 0, 1}},   {"Bottom", {0, 0, -1}}};
  for (const BoundarySide& side : sides) {
    ASSERT_TRUE(expected.count(side.name)) << side.name;
    EXPECT_EQ(side.faces.size(), 32u) << side.name;
    EXPECT_NEAR(side.area, 400.0 * 400.0, 1e-6) << side.name;
    EXPECT_NEAR(dot(side.normal, expected[side.name]), 1.0, 1e-12) << side.name;
    for (const SkinFace& f : side.faces) {
      const Triangle& t = f.vertices;
      const Point n = cross(mesh.vertices[t[1]] - mesh.vertices[t[0]], mesh.vertices[t[2]] - mesh.vertices[t[0]]);
      EXPECT_GT(dot(n, expected[side.name]), 0) << side.name << ": faces are wound outward";
    }
    expected.erase(side.name);
  }
}

TEST(ConvertSkin, UndulatingTopographyIsOneSide) {
  TetMesh mesh = box_mesh(8, 50.0);
  for (Point& p : mesh.vertices)
    if (p[2] == 0.0) p[2] = 30.0 * std::sin(p[0] / 70.0) * std::cos(p[1] / 90.0);  // slopes up to ~25 degrees
  std::vector<BoundarySide> sides = classify_skin(mesh);
  ASSERT_EQ(sides.size(), 6u);
  const auto top = std::find_if(sides.begin(), sides.end(), [](const BoundarySide& s) { return s.name == "Top"; });
  ASSERT_NE(top, sides.end());
  EXPECT_EQ(top->faces.size(), 2u * 8 * 8);

  // A small break angle splits the topography: Top, Top2, ... by decreasing area.
  sides = classify_skin(mesh, 2.0);
  std::vector<double> top_areas;
  for (const BoundarySide& s : sides)
    if (s.name.rfind("Top", 0) == 0) top_areas.push_back(s.area);
  ASSERT_GT(top_areas.size(), 2u);
  EXPECT_TRUE(std::is_sorted(top_areas.rbegin(), top_areas.rend()));
  EXPECT_TRUE(std::any_of(sides.begin(), sides.end(), [](const BoundarySide& s) { return s.name == "Top2"; }));
}

TEST(ConvertSkin, BreakAngleOf180JoinsTheWholeBoundary) {
  const std::vector<BoundarySide> sides = classify_skin(box_mesh(2), 180.0);
  ASSERT_EQ(sides.size(), 1u);
  EXPECT_EQ(sides[0].faces.size(), 6u * 2 * 2 * 2);
}

TEST(ConvertSkin, FaceOfThreeTetrahedraIsRejected) {
  TetMesh mesh = two_tetrahedra();
  mesh.vertices.push_back({0.5, 0.5, -2});
  mesh.tetrahedra.push_back({1, 2, 3, 6});
  mesh.tetrahedron_refs.push_back(1);
  const Error e = error_of([&] { classify_skin(mesh); });
  EXPECT_EQ(e.status(), kExitRejected);
  EXPECT_NE(e.where().find("zones 1, 2, 3"), std::string::npos) << e.formatted();
}

// ---------------------------------------------------------------- .f3grid

TEST(ConvertFlac3d, TwoTetrahedraMatchTheGoldenFile) {
  Flac3dOptions options;
  options.producer = "GeoTet";
  const std::string text = flac3d_text(two_tetrahedra(), options);
  const std::string golden = read_file(kDataDir + "two_tetrahedra.f3grid");
  ASSERT_FALSE(golden.empty()) << "missing " << kDataDir << "two_tetrahedra.f3grid";
  std::istringstream got(text), want(golden);
  std::string g, w;
  int line = 0;
  while (true) {
    const bool more_got = static_cast<bool>(std::getline(got, g));
    const bool more_want = static_cast<bool>(std::getline(want, w));
    ++line;
    if (!more_got && !more_want) break;
    ASSERT_EQ(more_got, more_want) << "line " << line << ": one output is longer\n" << text;
    ASSERT_EQ(g, w) << "line " << line << "\n" << text;
  }
  EXPECT_EQ(text.back(), '\n');
}

TEST(ConvertFlac3d, EveryZoneIsRightHanded) {
  TetMesh mesh = box_mesh();
  std::size_t negative = 0;
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
    if (i % 5 == 0) std::swap(mesh.tetrahedra[i][0], mesh.tetrahedra[i][3]);  // mix the orientations further
    negative += signed_volume(mesh.vertices[mesh.tetrahedra[i][0]], mesh.vertices[mesh.tetrahedra[i][1]],
                              mesh.vertices[mesh.tetrahedra[i][2]], mesh.vertices[mesh.tetrahedra[i][3]]) < 0;
  }
  ASSERT_GT(negative, 50u);
  ASSERT_LT(negative, mesh.tetrahedra.size() - 50);
  std::ostringstream out;
  const Flac3dSummary summary = write_flac3d(out, mesh);
  EXPECT_EQ(summary.reoriented_zones, negative);
  const Grid g = parse_grid(out.str());
  ASSERT_EQ(g.zones.size(), mesh.tetrahedra.size());
  for (const auto& [id, z] : g.zones) {
    EXPECT_GT(det(g, z), 0) << "zone " << id;
    // The same four vertices as the input tetrahedron.
    std::array<std::uint32_t, 4> in = mesh.tetrahedra[id - 1], written = z;
    for (auto& v : in) ++v;  // gridpoint ids are vertex numbers here: every vertex is used
    std::sort(in.begin(), in.end());
    std::sort(written.begin(), written.end());
    EXPECT_EQ(in, written) << "zone " << id;
  }
}

TEST(ConvertFlac3d, FlatZoneIsRejectedByNumber) {
  TetMesh mesh = two_tetrahedra();
  mesh.vertices[4] = {0.25, 0.25, 0.05};  // on the plane x + y + 10 z = 1 of its other three vertices
  std::ostringstream out;
  const Error e = error_of([&] {
    Flac3dOptions options;
    options.source = "two.mesh";
    write_flac3d(out, mesh, options);
  });
  EXPECT_EQ(e.status(), kExitRejected);
  EXPECT_EQ(e.where(), "two.mesh: zone 2");
  EXPECT_NE(std::string(e.what()).find("zero volume"), std::string::npos);
  EXPECT_TRUE(out.str().empty()) << "nothing is written for a rejected mesh";
}

TEST(ConvertFlac3d, BoxGroupsAreTheStrataTheSurfacesAndSixSkinSides) {
  const TetMesh mesh = box_mesh();
  std::ostringstream out;
  const Flac3dSummary summary = write_flac3d(out, mesh);
  const Grid g = parse_grid(out.str());
  EXPECT_TRUE(g.problems.empty()) << g.problems.front();
  EXPECT_EQ(g.gridpoints.size(), 125u);
  EXPECT_EQ(g.zones.size(), 384u);
  std::map<std::string, std::size_t> zone_sizes, face_sizes;
  for (const auto& [name, ids] : g.zone_groups) zone_sizes[name] = ids.size();
  for (const auto& [name, ids] : g.face_groups) face_sizes[name] = ids.size();
  EXPECT_EQ(zone_sizes, (std::map<std::string, std::size_t>{{"sandstone|Default", 192}, {"clay cap|Default", 192}}));
  EXPECT_EQ(face_sizes, (std::map<std::string, std::size_t>{{"horizon_1|Default", 32},
                                                            {"box|Default", 192},
                                                            {"East|Skin", 32},
                                                            {"West|Skin", 32},
                                                            {"North|Skin", 32},
                                                            {"South|Skin", 32},
                                                            {"Top|Skin", 32},
                                                            {"Bottom|Skin", 32}}));
  // Zone groups by stratum: zones of subdomain 1 in "sandstone".
  for (std::uint32_t id : g.zone_groups.at("sandstone|Default")) EXPECT_EQ(mesh.tetrahedron_refs[id - 1], 1);
  // The box's faces are the skin's faces: one F record each, in two groups.
  EXPECT_EQ(g.faces.size(), 32u + 192u);
  EXPECT_EQ(summary.faces, g.faces.size());
  std::set<std::uint32_t> skin, box(g.face_groups.at("box|Default").begin(), g.face_groups.at("box|Default").end());
  for (const char* side : {"East", "West", "North", "South", "Top", "Bottom"})
    for (std::uint32_t id : g.face_groups.at(std::string(side) + "|Skin")) skin.insert(id);
  EXPECT_EQ(skin, box);
  EXPECT_EQ(faces_not_of_zones(g), 0u);
  // The Top side lies at z = 0.
  for (std::uint32_t id : g.face_groups.at("Top|Skin"))
    for (std::uint32_t v : g.faces.at(id)) EXPECT_EQ(g.gridpoints.at(v)[2], 0.0);
}

TEST(ConvertFlac3d, IdListsHaveTwentyIdsALineAndNoBlankLines) {
  const std::string text = flac3d_text(box_mesh());
  std::istringstream in(text);
  std::string line, previous;
  std::size_t lists = 0;
  while (std::getline(in, line)) {
    ASSERT_FALSE(line.empty()) << "a blank line after: " << previous;
    if (line[0] == ' ') {
      std::istringstream words(line);
      std::size_t n = 0;
      for (std::string w; words >> w;) ++n;
      EXPECT_LE(n, 20u);
      if (previous.rfind("ZGROUP \"sandstone\"", 0) == 0) {
        EXPECT_EQ(n, 20u);
        EXPECT_EQ(line.substr(0, 7), " 1 2 3 ") << "members ascending, each after a blank";
        ++lists;
      }
    }
    previous = line;
  }
  EXPECT_EQ(lists, 1u);
}

TEST(ConvertFlac3d, TriangleThatIsNoZoneFaceIsRejected) {
  TetMesh mesh = two_tetrahedra();
  mesh.triangles.push_back({0, 1, 4});
  mesh.triangle_refs.push_back(5);
  const Error e = error_of([&] { flac3d_text(mesh); });
  EXPECT_EQ(e.status(), kExitRejected);
  EXPECT_EQ(e.where(), "mesh: triangle 2");
  EXPECT_NE(std::string(e.what()).find("\"fault\""), std::string::npos) << e.what();
}

TEST(ConvertFlac3d, UnnamedGroupsAndSlotAndSharedNames) {
  TetMesh mesh = box_mesh(2);
  mesh.subdomain_names = {{2, "rock \"x\""}};
  mesh.surface_names = {{1, "box"}, {2, "box"}};  // the horizon and the box share a name: one group
  Flac3dOptions options;
  options.slot = "Strata";
  std::ostringstream out;
  const Flac3dSummary summary = write_flac3d(out, mesh, options);
  const Grid g = parse_grid(out.str());
  EXPECT_TRUE(g.zone_groups.count("subdomain_1|Strata"));
  EXPECT_TRUE(g.zone_groups.count("rock _x_|Strata")) << "quotes cannot be written inside a quoted name";
  EXPECT_EQ(g.face_groups.at("box|Strata").size(), 8u + 48u);
  EXPECT_EQ(summary.warnings.size(), 1u);
}

TEST(ConvertFlac3d, LegacyFormatHasNoFacesAndNumberedSlots) {
  Flac3dOptions options;
  options.legacy = true;
  const std::string text = flac3d_text(two_tetrahedra(), options);
  EXPECT_EQ(text.find("\nF "), std::string::npos);
  EXPECT_EQ(text.find("FGROUP"), std::string::npos);
  EXPECT_NE(text.find("\nZGROUP \"sand stone\" SLOT 1\n 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nZ T4 2 2 3 4 5\n"), std::string::npos) << text;
  options.slot = "7";
  EXPECT_NE(flac3d_text(two_tetrahedra(), options).find("SLOT 7\n"), std::string::npos);
  options.slot = "Strata";
  EXPECT_EQ(error_of([&] { flac3d_text(two_tetrahedra(), options); }).where(), "--slot");
}

TEST(ConvertFlac3d, EmptyMeshIsRejected) {
  TetMesh mesh;
  mesh.vertices = {{0, 0, 0}};
  EXPECT_EQ(error_of([&] { flac3d_text(mesh); }).status(), kExitRejected);
}

// ---------------------------------------------------------------- Gmsh

namespace {

// The two tetrahedra of two_tetrahedra() (less the unused vertex), with
// node tags 10..50, the triangle as physical surface 5.
const std::string kPhysicalNames = R"($PhysicalNames
3
2 5 "fault"
3 1 "sand stone"
3 2 "clay"
$EndPhysicalNames
)";

const std::string kGmsh22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n" + kPhysicalNames + R"($Nodes
5
10 0 0 0
20 1 0 0
30 0 1 0
40 0 0 0.1
50 1 1 1.5
$EndNodes
$Elements
4
1 15 2 0 1 10
2 2 2 5 7 20 30 40
3 4 2 1 1 10 20 30 40
4 4 2 2 2 20 40 30 50
$EndElements
)";

const std::string kGmsh41 = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n" + kPhysicalNames + R"($Entities
0 0 1 2
7 0 0 0 1 1 0.1 1 5 0
1 0 0 0 1 1 0.1 1 1 0
2 0 0 0 1 1 1.5 1 2 0
$EndEntities
$Nodes
2 5 10 50
3 1 0 4
10
20
30
40
0 0 0
1 0 0
0 1 0
0 0 0.1
3 2 0 1
50
1 1 1.5
$EndNodes
$Elements
3 3 1 4
2 7 2 1
2 20 30 40
3 1 4 1
3 10 20 30 40
3 2 4 1
4 20 40 30 50
$EndElements
)";

TetMesh gmsh(const std::string& text, MeshReadReport* report = nullptr) {
  std::istringstream in(text);
  return read_gmsh(in, "box.msh", {}, report);
}

std::string gmsh_error(const std::string& text) {
  try {
    gmsh(text);
  } catch (const Error& e) {
    return e.formatted();
  }
  return "no error";
}

void expect_two_tetrahedra(const TetMesh& m) {
  ASSERT_EQ(m.vertices.size(), 5u);
  EXPECT_EQ(m.vertices[4], (Point{1, 1, 1.5}));
  ASSERT_EQ(m.tetrahedra.size(), 2u);
  EXPECT_EQ(m.tetrahedra[1], (Tetrahedron{1, 3, 2, 4}));
  EXPECT_EQ(m.tetrahedron_refs, (std::vector<int>{1, 2}));
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangles[0], (Triangle{1, 2, 3}));
  EXPECT_EQ(m.triangle_refs, (std::vector<int>{5}));
  EXPECT_EQ(m.subdomain_names, (std::map<int, std::string>{{1, "sand stone"}, {2, "clay"}}));
  EXPECT_EQ(m.surface_names, (std::map<int, std::string>{{5, "fault"}}));
}

}  // namespace

TEST(ConvertGmsh, ReadsVersion22WithPhysicalNames) { expect_two_tetrahedra(gmsh(kGmsh22)); }

TEST(ConvertGmsh, ReadsVersion41WithPhysicalNames) { expect_two_tetrahedra(gmsh(kGmsh41)); }

TEST(ConvertGmsh, WithoutPhysicalGroupsTheElementaryTagsAreTheRefs) {
  std::string text = kGmsh41;
  text.replace(text.find("$Entities"), text.find("$EndEntities") + 13 - text.find("$Entities"), "");
  const TetMesh m = gmsh(text);
  EXPECT_EQ(m.tetrahedron_refs, (std::vector<int>{1, 2}));
  EXPECT_EQ(m.triangle_refs, (std::vector<int>{7}));
  EXPECT_TRUE(m.surface_names.empty()) << "physical names name physical groups, not entities";
}

TEST(ConvertGmsh, SecondOrderTetrahedraKeepTheirCorners) {
  std::string text = kGmsh22;
  // A tet10 on nodes that exist (midside nodes repeated: only the corners matter here).
  text.replace(text.find("3 4 2 1 1 10 20 30 40"), 21, "3 11 2 1 1 10 20 30 40 10 20 30 40 10 20");
  MeshReadReport report;
  const TetMesh m = gmsh(text, &report);
  EXPECT_EQ(m.tetrahedra[0], (Tetrahedron{0, 1, 2, 3}));
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("corner"), std::string::npos);
}

TEST(ConvertGmsh, ErrorsNameTheLine) {
  std::string binary = kGmsh22;
  binary.replace(binary.find("2.2 0 8"), 7, "2.2 1 8");
  EXPECT_EQ(gmsh_error(binary).substr(0, 10), "box.msh:2:");
  EXPECT_NE(gmsh_error(binary).find("binary"), std::string::npos);
  std::string version = kGmsh22;
  version.replace(version.find("2.2 0 8"), 7, "3.0 0 8");
  EXPECT_NE(gmsh_error(version).find("version 4.1 or 2.2"), std::string::npos);
  std::string node = kGmsh22;
  node.replace(node.find("20 40 30 50"), 11, "20 40 30 99");
  EXPECT_EQ(gmsh_error(node), "box.msh:23: element refers to node 99, which $Nodes does not define");
  std::string hex = kGmsh22;
  hex.replace(hex.find("4 4 2 2 2 20 40 30 50"), 21, "4 5 2 2 2 10 20 30 40 50 10 20 30");
  EXPECT_NE(gmsh_error(hex).find("box.msh:23: element type 5 (hexahedron) is not supported"), std::string::npos);
  std::string truncated = kGmsh22;
  truncated.resize(truncated.find("4 4 2 2"));
  EXPECT_NE(gmsh_error(truncated).find("unexpected end of file"), std::string::npos);
  EXPECT_NE(gmsh_error("Hello\n").find("must start with $MeshFormat"), std::string::npos);
}

// ---------------------------------------------------------------- VTU / VTP

TEST(ConvertVtu, VtkReadsBackEqualArrays) {
  TetMesh mesh = box_mesh(2);
  mesh.vertices.push_back({9, 9, 9});  // unused: not written
  mesh.vertex_refs.push_back(0);
  const std::string path = temp_path("box.vtu");
  VtuWriteOptions options;
  options.cell_arrays.push_back({"index", {}});
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) options.cell_arrays[0].values.push_back(i * 0.5);
  const VtuSummary summary = write_vtu(path, mesh, options);
  EXPECT_EQ(summary.points, 27u);
  EXPECT_EQ(summary.cells, 48u);
  EXPECT_EQ(summary.reoriented_cells, 24u);
  const std::string content = read_file(path);
  EXPECT_NE(content.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(content.find("<AppendedData encoding=\"raw\">"), std::string::npos);
  MeshReadReport report;
  const TetMesh back = read_vtu(content, path, {}, &report);
  EXPECT_TRUE(report.warnings.empty());
  ASSERT_EQ(back.vertices.size(), 27u);
  ASSERT_EQ(back.tetrahedra.size(), mesh.tetrahedra.size());
  EXPECT_EQ(back.tetrahedron_refs, mesh.tetrahedron_refs) << "MaterialIDs";
  EXPECT_EQ(back.subdomain_names, mesh.subdomain_names) << "SubdomainNames / SubdomainIds";
  for (std::size_t i = 0; i < back.tetrahedra.size(); ++i) {
    const Tetrahedron& t = back.tetrahedra[i];
    EXPECT_GT(signed_volume(back.vertices[t[0]], back.vertices[t[1]], back.vertices[t[2]], back.vertices[t[3]]), 0);
    std::multiset<Point> a, b;  // the same corners as the input
    for (int k = 0; k < 4; ++k) a.insert(back.vertices[t[k]]), b.insert(mesh.vertices[mesh.tetrahedra[i][k]]);
    EXPECT_EQ(a, b) << "cell " << i;
  }
  std::remove(path.c_str());
}

TEST(ConvertVtu, WithoutNamesThereAreOnlyIds) {
  const std::string path = temp_path("nonames.vtu");
  VtuWriteOptions options;
  options.names = false;
  write_vtu(path, two_tetrahedra(), options);
  const std::string content = read_file(path);
  EXPECT_EQ(content.find("Name=\"SubdomainNames\""), std::string::npos);
  EXPECT_NE(content.find("Name=\"SubdomainIds\""), std::string::npos);
  EXPECT_TRUE(read_vtu(content, path).subdomain_names.empty());
  std::remove(path.c_str());
}

// Names are component names of an Int32 array (no VTK string array, which
// meshio 5 cannot read); VTK 9.1 does not escape them, so the writer does:
// names with XML's special characters, blanks and UTF-8 read back exactly.
TEST(ConvertVtu, NamesAreComponentNamesThatReadBackExactly) {
  const std::string path = temp_path("names.vtu");
  TetMesh mesh = two_tetrahedra();
  mesh.subdomain_names = {{1, "a&b \"q\" <x> 'y'\tz"}, {2, "gr\xc3\xa8s"}};
  const VtuSummary summary = write_vtu(path, mesh);
  EXPECT_TRUE(summary.warnings.empty());
  const std::string content = read_file(path);
  EXPECT_EQ(content.find("type=\"String\""), std::string::npos);
  EXPECT_NE(content.find("Name=\"SubdomainNames\" NumberOfComponents=\"2\""), std::string::npos);
  EXPECT_NE(content.find("ComponentName0=\"a&amp;b &quot;q&quot; &lt;x&gt; 'y'&#9;z\""), std::string::npos);
  EXPECT_EQ(read_vtu(content, path).subdomain_names, mesh.subdomain_names);
  // A control character or a byte that is no UTF-8 cannot be in XML: '_', with a warning.
  mesh.subdomain_names = {{1, "bad\x01"}, {2, "latin\xe8"}};
  const VtuSummary lossy = write_vtu(path, mesh);
  EXPECT_EQ(lossy.warnings.size(), 2u);
  EXPECT_EQ(read_vtu(read_file(path), path).subdomain_names, (std::map<int, std::string>{{1, "bad_"}, {2, "latin_"}}));
  std::remove(path.c_str());
}

TEST(ConvertVtu, SurfacesCarryIdsAndNames) {
  const std::string path = temp_path("surfaces.vtp");
  const TetMesh mesh = box_mesh(2);
  const VtpSummary summary = write_surfaces_vtp(path, mesh);
  EXPECT_EQ(summary.triangles, mesh.triangles.size());
  EXPECT_FALSE(summary.from_skin);
  const std::string content = read_file(path);
  EXPECT_NE(content.find("Name=\"SurfaceIDs\""), std::string::npos);
  EXPECT_NE(content.find("Name=\"SurfaceNames\""), std::string::npos);
  // The project's own .vtp reader splits the triangles by SurfaceIDs.
  SurfaceComplex complex;
  std::istringstream in(content);
  read_model_stream(in, path, "s", ModelFormat::vtp, complex, {});
  ASSERT_EQ(complex.surfaces.size(), 2u);
  EXPECT_EQ(complex.triangle_count(), mesh.triangles.size());

  // Without triangles: the skin sides, one id each.
  TetMesh bare = mesh;
  bare.triangles.clear();
  bare.triangle_refs.clear();
  const VtpSummary skin = write_surfaces_vtp(path, bare);
  EXPECT_TRUE(skin.from_skin);
  EXPECT_EQ(skin.triangles, 6u * 8);
  std::remove(path.c_str());
}

TEST(ConvertVtu, ReaderTakesMaterialIdsAndRejectsOtherCells) {
  const std::string path = temp_path("read.vtu");
  write_vtu(path, two_tetrahedra());
  TetMesh back = read_vtu(read_file(path), path);
  EXPECT_EQ(back.tetrahedron_refs, (std::vector<int>{1, 2}));
  EXPECT_EQ(back.subdomain_names, (std::map<int, std::string>{{1, "sand stone"}, {2, "subdomain_2"}}));
  std::remove(path.c_str());
  const Error e = error_of([] { read_vtu("<VTKFile type=\"UnstructuredGrid\"", "bad.vtu"); });
  EXPECT_EQ(e.where(), "bad.vtu");
  EXPECT_NE(std::string(e.what()).find("VTK cannot read the file"), std::string::npos) << e.what();
}

// ---------------------------------------------------------------- dispatch

TEST(ConvertReadAny, ByExtensionThenByContent) {
  EXPECT_EQ(mesh_format_from_path("a/b.MSH"), MeshFormat::gmsh);
  EXPECT_EQ(mesh_format_from_path("a.b/c"), MeshFormat::automatic);
  EXPECT_EQ(mesh_format_from_content("\n  MeshVersionFormatted 2"), MeshFormat::medit);
  EXPECT_EQ(mesh_format_from_content("$MeshFormat\n4.1 0 8"), MeshFormat::gmsh);
  EXPECT_EQ(mesh_format_from_content("<?xml version=\"1.0\"?>"), MeshFormat::vtu);
  EXPECT_EQ(mesh_format_from_name("MSH"), MeshFormat::gmsh);
  EXPECT_EQ(error_of([] { mesh_format_from_name("stl"); }).where(), "--input-format");

  const std::string path = temp_path("mesh.data");
  std::ofstream(path) << kGmsh41;
  MeshReadReport report;
  expect_two_tetrahedra(read_any_mesh(path, MeshFormat::automatic, {}, &report));
  EXPECT_EQ(report.format, MeshFormat::gmsh);
  std::ofstream(path) << "solid x\n";
  EXPECT_NE(std::string(error_of([&] { read_any_mesh(path); }).what()).find("cannot tell the mesh format"),
            std::string::npos);
  std::remove(path.c_str());
  EXPECT_EQ(error_of([] { read_any_mesh("/nonexistent/x.mesh"); }).where(), "/nonexistent/x.mesh");
}

// The box model the end-to-end tests convert is the one these tests build.
TEST(ConvertData, BoxMeshFileIsCurrent) {
  std::ostringstream out;
  write_medit(out, box_mesh());
  std::string text = out.str();
  const std::string version_line = std::string("# written by GeoTet ") + GEOTET_VERSION + "\n";
  text.replace(text.find(version_line), version_line.size(), "# written by GeoTet\n");
  const std::string path = kDataDir + "box.mesh";
  if (std::getenv("GEOTET_UPDATE_TEST_DATA")) std::ofstream(path) << text;
  EXPECT_EQ(read_file(path), text) << "run with GEOTET_UPDATE_TEST_DATA=1 to rewrite " << path;
}
