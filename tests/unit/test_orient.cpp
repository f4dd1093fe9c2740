// geo-orient's rules on small complexes with known answers.
#include <gtest/gtest.h>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/orient.hpp"

using namespace geotet;

namespace {

// A 3x3-vertex square grid in the plane z = height, with the winding of every
// other triangle reversed (an incoherent but orientable surface).
SurfaceComplex scrambled_sheet(double height) {
  SurfaceComplex c;
  ComplexBuilder b(c);
  b.begin_surface("sheet", SurfaceKind::horizon, "sheet.ts");
  std::uint32_t v[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v[i][j] = b.add_vertex({double(i), double(j), height});
  int n = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      for (Triangle t :
           {Triangle{v[i][j], v[i + 1][j], v[i + 1][j + 1]}, Triangle{v[i][j], v[i + 1][j + 1], v[i][j + 1]}}) {
        if (n++ % 2) std::swap(t[1], t[2]);
        b.add_triangle(t, static_cast<std::uint32_t>(10 + n));
      }
    }
  return c;
}

double normal_z(const SurfaceComplex& c, const Triangle& t) {
  return area_normal(c.vertices[t[0]], c.vertices[t[1]], c.vertices[t[2]])[2];
}

}  // namespace

TEST(Orient, UpMakesTheSheetCoherentAndFacingUp) {
  SurfaceComplex c = scrambled_sheet(0);
  OrientOptions o;
  o.up = true;
  const OrientResult r = orient_surfaces(c, o);
  ASSERT_EQ(r.surfaces.size(), 1u);
  EXPECT_EQ(r.surfaces[0].pieces, 1u);
  EXPECT_EQ(r.surfaces[0].flipped_triangles, 4u);
  for (const Part& p : c.surfaces[0].parts)
    for (const Triangle& t : p.triangles) EXPECT_GT(normal_z(c, t), 0);
}

TEST(Orient, PointBelowPutsItBehind) {
  SurfaceComplex c = scrambled_sheet(0);
  OrientOptions o;
  o.points = {{"", {0.7, 0.2, 5.0}}};  // above the sheet: the normals must point down
  orient_surfaces(c, o);
  for (const Part& p : c.surfaces[0].parts)
    for (const Triangle& t : p.triangles) EXPECT_LT(normal_z(c, t), 0);
  // A point whose nearest feature is a vertex or edge (outside the sheet) decides too.
  o.points = {{"sheet", {-3.0, -3.0, -1.0}}};
  orient_surfaces(c, o);
  for (const Part& p : c.surfaces[0].parts)
    for (const Triangle& t : p.triangles) EXPECT_GT(normal_z(c, t), 0);
}

TEST(Orient, FlippingALabelledPartSwapsItsPairAndSplitsMixedParts) {
  SurfaceComplex c = scrambled_sheet(0);
  c.surfaces[0].parts[0].sides = {2, 1};  // as given: front 2 for the triangles as wound now
  OrientOptions o;
  o.up = true;
  orient_surfaces(c, o);
  const auto& parts = c.surfaces[0].parts;
  ASSERT_EQ(parts.size(), 2u);  // the unflipped triangles keep (2,1), the flipped ones get (1,2)
  EXPECT_EQ(parts[0].sides, (SidePair{2, 1}));
  EXPECT_EQ(parts[1].sides, (SidePair{1, 2}));
  EXPECT_EQ(parts[0].triangles.size() + parts[1].triangles.size(), 8u);
  EXPECT_EQ(parts[0].source_lines.size(), parts[0].triangles.size());
}

TEST(Orient, OutwardForClosedSurfaces) {
  SurfaceComplex c;
  ComplexBuilder b(c);
  b.begin_surface("tet", SurfaceKind::unknown, "");
  const auto p0 = b.add_vertex({0, 0, 0}), p1 = b.add_vertex({1, 0, 0}), p2 = b.add_vertex({0, 1, 0}),
             p3 = b.add_vertex({0, 0, 1});
  // All four faces inward.
  for (Triangle t : {Triangle{p0, p1, p2}, Triangle{p0, p3, p1}, Triangle{p0, p2, p3}, Triangle{p1, p3, p2}})
    b.add_triangle(t);
  OrientOptions o;
  o.outward = true;
  const OrientResult r = orient_surfaces(c, o);
  EXPECT_EQ(r.surfaces[0].flipped_triangles, 4u);
  EXPECT_EQ(r.surfaces[0].rule, "outward");
}

TEST(Orient, MoebiusBandIsRejectedWithItsName) {
  SurfaceComplex c;
  ComplexBuilder b(c);
  b.begin_surface("band", SurfaceKind::unknown, "band.obj");
  // A strip of 6 quads around a ring whose ends are glued with a half twist.
  std::vector<std::uint32_t> inner, outer;
  const int n = 6;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, tw = M_PI * i / n;
    const double r = 3, w = 1;
    inner.push_back(
        b.add_vertex({(r - w * std::cos(tw)) * std::cos(a), (r - w * std::cos(tw)) * std::sin(a), -w * std::sin(tw)}));
    outer.push_back(
        b.add_vertex({(r + w * std::cos(tw)) * std::cos(a), (r + w * std::cos(tw)) * std::sin(a), w * std::sin(tw)}));
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    // The last quad joins inner to outer: the half twist.
    const std::uint32_t a = inner[i], bb = outer[i], c2 = j ? inner[j] : outer[j], d = j ? outer[j] : inner[j];
    b.add_triangle({a, bb, d});
    b.add_triangle({a, d, c2});
  }
  try {
    orient_surfaces(c, {});
    FAIL() << "a Moebius band was oriented";
  } catch (const RejectedError& e) {
    EXPECT_NE(std::string(e.what()).find("surface 'band' cannot be oriented"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().rfind("band.obj", 0), 0u);
  }
}

TEST(Orient, UnknownSurfaceNameAndContradictoryRulesAreErrors) {
  SurfaceComplex c = scrambled_sheet(0);
  OrientOptions o;
  o.points = {{"nope", {0, 0, 1}}};
  EXPECT_THROW(orient_surfaces(c, o), Error);
  o.points = {{"", {0, 0, 1}}};
  o.up = true;
  EXPECT_THROW(orient_surfaces(c, o), Error);
  o.up = false;
  o.points = {{"", {0.5, 0.5, 0}}};  // on the sheet
  EXPECT_THROW(orient_surfaces(c, o), RejectedError);
}
