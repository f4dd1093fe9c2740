// geo-label's cell computation: hand-made complexes with known answers, and
// the project's testdata models against their reference pairs and volumes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "geotet/error.hpp"
#include "geotet/label.hpp"
#include "geotet/model_io.hpp"
#include "geotet/orient.hpp"

using namespace geotet;

namespace {

void add_quad(ComplexBuilder& b, const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  const auto a = b.add_vertex(p0), c = b.add_vertex(p1), d = b.add_vertex(p2), e = b.add_vertex(p3);
  b.add_triangle({a, c, d});
  b.add_triangle({a, d, e});
}

// The walls, bottom and top of the box [x0,x1]^3 with a plane at z = zmid splitting it,
// windings deliberately mixed (labels must not depend on orientation).
SurfaceComplex split_cube(double x0, double x1, double zmid, bool with_plane = true) {
  SurfaceComplex c;
  ComplexBuilder b(c);
  b.begin_surface("bottom", SurfaceKind::boundary, "");
  add_quad(b, {x0, x0, x0}, {x1, x0, x0}, {x1, x1, x0}, {x0, x1, x0});
  b.begin_surface("top", SurfaceKind::boundary, "");
  add_quad(b, {x0, x0, x1}, {x0, x1, x1}, {x1, x1, x1}, {x1, x0, x1});
  b.begin_surface("walls", SurfaceKind::boundary, "");
  for (double z0 : {x0, zmid}) {
    const double z1 = z0 == x0 ? zmid : x1;
    b.begin_part();
    add_quad(b, {x0, x0, z0}, {x1, x0, z0}, {x1, x0, z1}, {x0, x0, z1});
    add_quad(b, {x1, x0, z0}, {x1, x1, z0}, {x1, x1, z1}, {x1, x0, z1});
    add_quad(b, {x0, x1, z1}, {x0, x1, z0}, {x1, x1, z0}, {x1, x1, z1});  // inward: reversed winding
    add_quad(b, {x0, x1, z0}, {x0, x0, z0}, {x0, x0, z1}, {x0, x1, z1});
  }
  if (with_plane) {
    b.begin_surface("plane", SurfaceKind::horizon, "");
    add_quad(b, {x0, x0, zmid}, {x1, x0, zmid}, {x1, x1, zmid}, {x0, x1, zmid});
  }
  return c;
}

// Each triangle's pair, in order, for comparisons.
std::vector<SidePair> pairs_by_triangle(const SurfaceComplex& c) {
  std::vector<SidePair> out;
  for (const Surface& s : c.surfaces)
    for (const Part& p : s.parts)
      for (std::size_t i = 0; i < p.triangles.size(); ++i) out.push_back(p.sides);
  return out;
}

std::string rejection(SurfaceComplex c, const LabelOptions& o) {
  try {
    label_subdomains(c, o);
  } catch (const Error& e) {
    return e.formatted();
  }
  return "no error";
}

}  // namespace

TEST(Label, SplitCubeGivesTwoStrataWithExactVolumes) {
  SurfaceComplex c = split_cube(0, 1, 0.25);
  LabelOptions o;
  o.seeds = {{"upper", {0.5, 0.5, 0.9}}, {"lower", {0.5, 0.5, 0.1}}};
  const LabelResult r = label_subdomains(c, o);
  ASSERT_EQ(r.subdomains.size(), 2u);
  EXPECT_EQ(r.subdomains[0].name, "upper");
  EXPECT_NEAR(r.subdomains[0].volume, 0.75, 1e-12);
  EXPECT_NEAR(r.subdomains[1].volume, 0.25, 1e-12);
  EXPECT_EQ(r.cells, 2u);
  // The plane: normal +z (a,b,c counter-clockwise seen from above): upper in front.
  const Surface& plane = c.surfaces[c.find_surface("plane")];
  ASSERT_EQ(plane.parts.size(), 1u);
  EXPECT_EQ(plane.parts[0].sides, (SidePair{1, 2}));
  // Every wall triangle has the outside on one side.
  for (const Part& p : c.surfaces[c.find_surface("walls")].parts) EXPECT_TRUE(p.sides.front == 0 || p.sides.back == 0);
  // The reversed wall quads were split into their own parts with the swapped pair.
  EXPECT_EQ(c.surfaces[c.find_surface("walls")].parts.size(), 4u);
  EXPECT_EQ(c.subdomains.size(), 2u);
  EXPECT_EQ(c.subdomains[1].name, "lower");
}

TEST(Label, OrientationDoesNotChangeTheCells) {
  SurfaceComplex a = split_cube(0, 1, 0.5), b = split_cube(0, 1, 0.5);
  OrientOptions up;
  up.up = true;
  orient_surfaces(b, up);
  LabelOptions o;
  o.seeds = {{"upper", {0.5, 0.5, 0.9}}, {"lower", {0.5, 0.5, 0.1}}};
  const LabelResult ra = label_subdomains(a, o), rb = label_subdomains(b, o);
  EXPECT_NEAR(ra.subdomains[0].volume, rb.subdomains[0].volume, 1e-12);
  EXPECT_NEAR(ra.subdomains[1].volume, rb.subdomains[1].volume, 1e-12);
}

TEST(Label, NestedBoxIsACellOfItsOwnInsideTheOther) {
  SurfaceComplex c = split_cube(0, 10, 5, /*with_plane=*/false);
  SurfaceComplex inner = split_cube(6, 8, 7, false);
  std::ostringstream text;
  write_complex(text, inner);
  std::istringstream in(text.str());
  read_complex(in, "inner.gtc", c);
  LabelOptions o;
  o.seeds = {{"host", {1, 1, 1}}, {"lens", {7, 7, 7.5}}};
  const LabelResult r = label_subdomains(c, o);
  ASSERT_EQ(r.subdomains.size(), 2u);
  EXPECT_NEAR(r.subdomains[0].volume, 1000.0 - 8.0, 1e-9);
  EXPECT_NEAR(r.subdomains[1].volume, 8.0, 1e-9);
}

TEST(Label, FaultEndingInsideAStratumHasTheSameStratumOnBothSides) {
  SurfaceComplex c = split_cube(0, 1, 0.5);
  {
    ComplexBuilder b(c);
    b.begin_surface("fault", SurfaceKind::fault, "");
    // Vertical, from the bottom (shares no edge: its bottom border lies in the bottom's
    // plane only at two points, so keep it strictly inside) up into the upper stratum.
    add_quad(b, {0.3, 0.2, 0.6}, {0.3, 0.8, 0.6}, {0.3, 0.8, 0.9}, {0.3, 0.2, 0.9});
  }
  LabelOptions o;
  o.seeds = {{"upper", {0.5, 0.5, 0.95}}, {"lower", {0.5, 0.5, 0.1}}};
  const LabelResult r = label_subdomains(c, o);
  const Surface& fault = c.surfaces[c.find_surface("fault")];
  ASSERT_EQ(fault.parts.size(), 1u);
  EXPECT_EQ(fault.parts[0].sides, (SidePair{1, 1}));
  EXPECT_NEAR(r.subdomains[0].volume, 0.5, 1e-12);
}

TEST(Label, ErrorsSayWhatIsWrong) {
  const SurfaceComplex c = split_cube(0, 1, 0.5);
  LabelOptions leak;
  leak.seeds = {{"a", {0.5, 0.5, 0.9}}, {"b", {0.2, 0.2, 0.8}}, {"lower", {0.5, 0.5, 0.1}}};
  EXPECT_NE(rejection(c, leak).find("seeds 'a' and 'b' are in one cell"), std::string::npos);
  LabelOptions missing;
  missing.seeds = {{"upper", {0.5, 0.5, 0.9}}};
  EXPECT_NE(rejection(c, missing).find("has no seed"), std::string::npos);
  LabelOptions outside;
  outside.seeds = {{"upper", {0.5, 0.5, 0.9}}, {"lower", {0.5, 0.5, 0.1}}, {"air", {5, 5, 5}}};
  EXPECT_NE(rejection(c, outside).find("outside the model"), std::string::npos);
  LabelOptions on_surface;
  on_surface.seeds = {{"upper", {0.5, 0.5, 0.5}}};
  EXPECT_NE(rejection(c, on_surface).find("is on surface 'plane'"), std::string::npos);
  LabelOptions automatic = missing;
  automatic.auto_name = true;
  SurfaceComplex d = c;
  const LabelResult r = label_subdomains(d, automatic);
  ASSERT_EQ(r.subdomains.size(), 2u);
  EXPECT_EQ(r.subdomains[1].name, "cell_2");
}

TEST(Label, HoleInAHorizonIsALeakNamingIt) {
  SurfaceComplex c = split_cube(0, 1, 0.5, false);
  {
    ComplexBuilder b(c);
    b.begin_surface("holed", SurfaceKind::horizon, "");
    // Plane z = 0.5 with a square hole in the middle: 8 quads around it.
    const double g[4] = {0, 0.4, 0.6, 1};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (i != 1 || j != 1)
          add_quad(b, {g[i], g[j], 0.5}, {g[i + 1], g[j], 0.5}, {g[i + 1], g[j + 1], 0.5}, {g[i], g[j + 1], 0.5});
  }
  // The walls' z=0.5 line must carry the plane's border vertices for a valid complex;
  // here the question is only the leak, which the hole causes whatever the walls do.
  LabelOptions o;
  o.seeds = {{"upper", {0.5, 0.5, 0.9}}, {"lower", {0.5, 0.5, 0.1}}};
  const std::string message = rejection(c, o);
  EXPECT_NE(message.find("leak"), std::string::npos) << message;
  EXPECT_NE(message.find("'holed'"), std::string::npos) << message;
}

// The project's models: seeds give back the generator's reference pairs, and the
// analytic volumes.
class LabelTestdata : public ::testing::TestWithParam<const char*> {};

TEST_P(LabelTestdata, SeedsReproduceTheReferencePairsAndVolumes) {
  const std::string base = std::string(GEOTET_SOURCE_DIR) + "/testdata/" + GetParam();
  SurfaceComplex reference;
  read_model(base + ".gtc", reference);
  SurfaceComplex unlabelled = reference;
  for (Surface& s : unlabelled.surfaces)
    for (Part& p : s.parts) p.sides = {};
  unlabelled.subdomains.clear();
  LabelOptions o;
  o.seeds = read_seeds_file(base + ".seeds");
  const LabelResult r = label_subdomains(unlabelled, o);
  // Ids may be numbered differently: compare through names.
  auto name_of = [](const SurfaceComplex& c, int id) {
    return id == 0 ? std::string("outside") : c.find_subdomain(id)->name;
  };
  const auto want = pairs_by_triangle(reference), got = pairs_by_triangle(unlabelled);
  ASSERT_EQ(want.size(), got.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(name_of(reference, want[i].front), name_of(unlabelled, got[i].front)) << "triangle " << i;
    ASSERT_EQ(name_of(reference, want[i].back), name_of(unlabelled, got[i].back)) << "triangle " << i;
  }
  std::ifstream volumes(base + ".volumes");
  std::string name;
  double volume;
  std::size_t checked = 0;
  while (volumes >> name >> volume) {
    bool found = false;
    for (const auto& s : r.subdomains)
      if (s.name == name) {
        EXPECT_NEAR(s.volume, volume, 1e-9 * volume) << name;
        found = true;
      }
    EXPECT_TRUE(found) << name;
    ++checked;
  }
  EXPECT_EQ(checked, r.subdomains.size());
}

INSTANTIATE_TEST_SUITE_P(Models, LabelTestdata,
                         ::testing::Values("layercake", "faulted", "lens", "hardcorner", "faulted_utm"));

TEST(LabelTestdataBroken, HoleIsRejectedAsALeak) {
  const std::string base = std::string(GEOTET_SOURCE_DIR) + "/testdata/broken_hole";
  SurfaceComplex c;
  read_model(base + ".gtc", c);
  LabelOptions o;
  o.seeds = read_seeds_file(base + ".seeds");
  const std::string message = rejection(c, o);
  EXPECT_NE(message.find("leak"), std::string::npos) << message;
  EXPECT_NE(message.find("'h1'"), std::string::npos) << message;
}

// RING models: one seed per Model3d region (a point just in front of the
// region's largest bounding triangle) gives back the REGION pairs exactly.
class LabelRing : public ::testing::TestWithParam<const char*> {};

TEST_P(LabelRing, SeedsGiveTheModel3dRegionPairs) {
  const std::string path = std::string(GEOTET_SHARED_DATA) + "/" + GetParam();
  if (!std::ifstream(path)) GTEST_SKIP() << path << " is absent";
  SurfaceComplex reference;
  read_model(path, reference);
  LabelOptions o;
  for (const Subdomain& s : reference.subdomains) {
    double best = 0;
    Point seed{};
    for (const Surface& surface : reference.surfaces)
      for (const Part& part : surface.parts) {
        if (part.sides.front != s.id && part.sides.back != s.id) continue;
        const double towards = part.sides.front == s.id ? 1.0 : -1.0;
        for (const Triangle& t : part.triangles) {
          const Point &a = reference.vertices[t[0]], &b = reference.vertices[t[1]], &c = reference.vertices[t[2]];
          const Point n = {(b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]),
                           (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]),
                           (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])};
          const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
          if (len <= best) continue;
          best = len;
          const double step = towards * 1e-2 * std::sqrt(len) / len;
          for (int k = 0; k < 3; ++k) seed[k] = (a[k] + b[k] + c[k]) / 3.0 + step * n[k];
        }
      }
    o.seeds.push_back({s.name, seed});
  }
  SurfaceComplex unlabelled = reference;
  for (Surface& s : unlabelled.surfaces)
    for (Part& p : s.parts) p.sides = {};
  unlabelled.subdomains.clear();
  label_subdomains(unlabelled, o);
  auto name_of = [](const SurfaceComplex& c, int id) {
    return id == 0 ? std::string("outside") : c.find_subdomain(id)->name;
  };
  const auto want = pairs_by_triangle(reference), got = pairs_by_triangle(unlabelled);
  ASSERT_EQ(want.size(), got.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < want.size(); ++i)
    differ += name_of(reference, want[i].front) != name_of(unlabelled, got[i].front) ||
              name_of(reference, want[i].back) != name_of(unlabelled, got[i].back);
  EXPECT_EQ(differ, 0u);
}

INSTANTIATE_TEST_SUITE_P(Shared, LabelRing,
                         ::testing::Values("ringmesh_modelA1/modelA1.ml", "ringmesh_modelA2/modelA2.ml"));
