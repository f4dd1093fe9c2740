// geo-validate's checks on small complexes built in code (one that must be
// flagged and one that must not, per check), and on the shared real models.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "geotet/error.hpp"
#include "geotet/model_io.hpp"
#include "geotet/topology.hpp"
#include "geotet/validate.hpp"

using namespace geotet;

namespace {

// Builds a complex triangle by triangle from coordinates (welded exactly).
class Model {
 public:
  Model() : builder_(complex_) {}
  Model& surface(const std::string& name, SurfaceKind kind = SurfaceKind::unknown) {
    builder_.begin_surface(name, kind, name + ".ts");
    builder_.begin_part();
    return *this;
  }
  Model& part() {
    builder_.begin_part();
    return *this;
  }
  Model& tri(const Point& a, const Point& b, const Point& c, std::uint32_t line = 0) {
    builder_.add_triangle({builder_.add_vertex(a), builder_.add_vertex(b), builder_.add_vertex(c)}, line);
    return *this;
  }
  // The unit square [x0, x0+w] x [y0, y0+h] at height z, as two triangles.
  Model& square(double x0, double y0, double z, double w = 1, double h = 1) {
    tri({x0, y0, z}, {x0 + w, y0, z}, {x0 + w, y0 + h, z});
    return tri({x0, y0, z}, {x0 + w, y0 + h, z}, {x0, y0 + h, z});
  }
  std::uint32_t vertex(const Point& p) { return builder_.add_vertex(p); }
  const SurfaceComplex& complex() const { return complex_; }
  ValidationReport validate(const ValidateOptions& options = {}) const { return validate_complex(complex_, options); }

 private:
  SurfaceComplex complex_;
  ComplexBuilder builder_;
};

std::size_t count(const ValidationReport& r, Check c) { return r[c].count; }

// Every error and warning check but the ones named found nothing.
void expect_only(const ValidationReport& r, std::initializer_list<Check> allowed) {
  for (const CheckResult& c : r.checks) {
    if (severity_of(c.check) == Severity::info) continue;
    if (std::find(allowed.begin(), allowed.end(), c.check) != allowed.end()) continue;
    EXPECT_EQ(c.count, 0u) << to_string(c.check);
  }
}

std::string text_report(const Model& m, const ValidationReport& r, bool strict = false) {
  std::ostringstream out;
  write_validation_text(out, m.complex(), r, strict);
  return out.str();
}

constexpr double kPi = 3.14159265358979323846;

}  // namespace

TEST(ValidateChecks, CheckNamesAndSeverities) {
  EXPECT_STREQ(to_string(Check::surface_intersection), "surface-intersection");
  EXPECT_STREQ(to_string(Check::t_junction), "t-junction");
  EXPECT_EQ(severity_of(Check::isolated_vertex), Severity::error);
  EXPECT_EQ(severity_of(Check::non_manifold_edge), Severity::error);
  EXPECT_EQ(severity_of(Check::non_manifold_vertex), Severity::warning);
  EXPECT_EQ(severity_of(Check::near_gap), Severity::error);
  EXPECT_EQ(severity_of(Check::near_tangent), Severity::warning);
  EXPECT_EQ(severity_of(Check::free_border), Severity::info);
}

TEST(ValidateChecks, ClosedTetrahedronIsValid) {
  Model m;
  const Point a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1};
  m.surface("tet").tri(a, c, b).tri(a, b, d).tri(b, c, d).tri(a, d, c);
  const ValidationReport r = m.validate();
  expect_only(r, {});
  EXPECT_EQ(count(r, Check::free_border), 0u);
  EXPECT_TRUE(r.passed(true));
  EXPECT_EQ(r.triangles, 4u);
  EXPECT_EQ(r.edges, 6u);
  EXPECT_NE(text_report(m, r).find("result: VALID"), std::string::npos);
}

TEST(ValidateChecks, FreeBordersAreChainsPerSurface) {
  Model m;
  m.surface("a").square(0, 0, 0);
  m.surface("b").square(1, 0, 0);  // shares a's right edge
  const ValidationReport r = m.validate();
  expect_only(r, {});
  EXPECT_TRUE(r.passed(true));  // free borders are information only
  ASSERT_EQ(count(r, Check::free_border), 2u);
  const Problem& pa = r[Check::free_border].problems[0];
  EXPECT_EQ(pa.surfaces, std::vector<std::uint32_t>{0});
  EXPECT_EQ(pa.edges.size(), 3u);
  EXPECT_DOUBLE_EQ(pa.value, 3.0);
  EXPECT_EQ(pa.detail, "open");
  ASSERT_EQ(r.free_borders.size(), 2u);
  EXPECT_DOUBLE_EQ(r.free_borders[1].length, 3.0);

  // A square with a square hole: two closed loops.
  Model h;
  h.surface("holed");
  const double xs[4] = {0, 1, 2, 3};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != 1 || j != 1) h.square(xs[i], xs[j], 0);
  const ValidationReport rh = h.validate();
  expect_only(rh, {});
  ASSERT_EQ(count(rh, Check::free_border), 2u);
  EXPECT_EQ(rh[Check::free_border].problems[0].detail, "closed");
  EXPECT_EQ(rh[Check::free_border].problems[1].detail, "closed");
  EXPECT_DOUBLE_EQ(rh.free_borders[0].length, 16.0);
}

TEST(ValidateChecks, SelfIntersection) {
  Model m;
  // A strip folded so that its last triangle pierces its first.
  m.surface("folded").tri({0, 0, 0}, {2, 0, 0}, {1, 2, 0}).tri({2, 0, 0}, {3, 2, 0}, {1, 2, 0});
  m.tri({1, 2, 0}, {3, 2, 0}, {1, 1, 1}).tri({1, 1, 1}, {1, 0.5, -1}, {1, 2, 0});
  const ValidationReport r = m.validate();
  ASSERT_GE(count(r, Check::self_intersection), 1u);
  EXPECT_EQ(count(r, Check::surface_intersection), 0u);
  const Problem& p = r[Check::self_intersection].problems[0];
  EXPECT_EQ(p.surfaces, (std::vector<std::uint32_t>{0, 0}));
  EXPECT_EQ(p.detail, "crossing");
  EXPECT_GT(p.value, 0);
  ASSERT_EQ(r.intersections.size(), 1u);
  EXPECT_EQ(r.intersections[0].a, 0u);
  EXPECT_EQ(r.intersections[0].b, 0u);
  EXPECT_FALSE(r.passed(false));
}

TEST(ValidateChecks, FanAndCoplanarNeighboursAreNotSelfIntersections) {
  Model m;
  m.surface("fan");
  const Point centre{0, 0, 0};
  for (int k = 0; k < 6; ++k) {
    const double a0 = 2 * kPi * k / 6, a1 = 2 * kPi * ((k + 1) % 6) / 6;  // the last spoke is the first
    m.tri(centre, {std::cos(a0), std::sin(a0), 0}, {std::cos(a1), std::sin(a1), 0});
  }
  const ValidationReport r = m.validate();
  expect_only(r, {});
  EXPECT_TRUE(r.intersections.empty());
  EXPECT_EQ(count(r, Check::free_border), 1u);
  EXPECT_EQ(r[Check::free_border].problems[0].detail, "closed");
}

TEST(ValidateChecks, SurfacesCrossing) {
  Model m;
  m.surface("horizon").square(0, 0, 0, 4, 4);
  m.surface("fault").tri({1, 2, -1}, {3, 2, -1}, {2, 2, 1});  // vertical, pierces the horizon
  const ValidationReport r = m.validate();
  EXPECT_EQ(count(r, Check::self_intersection), 0u);
  ASSERT_GE(count(r, Check::surface_intersection), 1u);
  ASSERT_EQ(r.intersections.size(), 1u);
  const IntersectionSummary& s = r.intersections[0];
  EXPECT_EQ(s.a, 0u);
  EXPECT_EQ(s.b, 1u);
  EXPECT_EQ(s.crossing, s.pairs);
  EXPECT_NEAR(s.length, 1.0, 1e-12);  // the fault's section at z = 0 runs from x = 1.5 to 2.5
  const Problem& p = r[Check::surface_intersection].problems[0];
  EXPECT_EQ(p.surfaces, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(p.triangles.size(), 2u);
  EXPECT_NEAR(p.where[2], 0.0, 1e-12);
  const std::string text = text_report(m, r);
  EXPECT_NE(text.find("'horizon' x 'fault'"), std::string::npos) << text;
  EXPECT_NE(text.find("INVALID: surface-intersection"), std::string::npos) << text;
}

TEST(ValidateChecks, SharedEdgeAtRightAngleIsFine) {
  Model m;
  m.surface("floor").tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.surface("wall").tri({0, 0, 0}, {1, 0, 0}, {0, 0, 1});
  const ValidationReport r = m.validate();
  expect_only(r, {});
  EXPECT_TRUE(r.intersections.empty());
}

TEST(ValidateChecks, SharedEdgeFoldedOntoItselfOverlaps) {
  Model m;
  m.surface("a").tri({0, 0, 0}, {2, 0, 0}, {1, 1, 0});
  m.surface("b").tri({0, 0, 0}, {2, 0, 0}, {1, 2, 0});  // coplanar, same side of the shared edge
  const ValidationReport r = m.validate();
  ASSERT_EQ(count(r, Check::surface_intersection), 1u);
  EXPECT_EQ(r[Check::surface_intersection].problems[0].detail, "overlapping");
  ASSERT_EQ(count(r, Check::near_tangent), 1u);
  EXPECT_DOUBLE_EQ(r[Check::near_tangent].problems[0].value, 0.0);

  Model opposite;  // coplanar, opposite sides: a flat continuation
  opposite.surface("a").tri({0, 0, 0}, {2, 0, 0}, {1, 1, 0});
  opposite.surface("b").tri({0, 0, 0}, {2, 0, 0}, {1, -2, 0});
  const ValidationReport ro = opposite.validate();
  expect_only(ro, {});
}

TEST(ValidateChecks, SharedVertexPiercing) {
  Model m;
  m.surface("a").tri({0, 0, 0}, {2, -1, 0}, {2, 1, 0});
  m.surface("b").tri({0, 0, 0}, {1, 0, -1}, {1, 0, 1});  // its far edge crosses a's inside
  const ValidationReport r = m.validate();
  ASSERT_EQ(count(r, Check::surface_intersection), 1u);
  EXPECT_NEAR(r[Check::surface_intersection].problems[0].value, 1.0, 1e-12);  // from (0,0,0) to (1,0,0)

  Model bowtie;  // two surfaces touching only at the shared vertex, coplanar
  bowtie.surface("a").tri({0, 0, 0}, {1, -1, 0}, {1, 1, 0});
  bowtie.surface("b").tri({0, 0, 0}, {-1, 1, 0}, {-1, -1, 0});
  const ValidationReport rb = bowtie.validate();
  expect_only(rb, {});
}

TEST(ValidateChecks, TJunction) {
  Model m;
  m.surface("upper").tri({0, 0, 0}, {2, 0, 0}, {1, 1, 0});
  m.surface("lower").tri({0, 0, 0}, {1, -1, 0}, {1, 0, 0}).tri({1, 0, 0}, {1, -1, 0}, {2, 0, 0});
  const ValidationReport r = m.validate();
  ASSERT_EQ(count(r, Check::t_junction), 1u);
  const Problem& p = r[Check::t_junction].problems[0];
  EXPECT_EQ(p.surfaces, (std::vector<std::uint32_t>{1, 0}));  // lower's vertex inside upper's edge
  EXPECT_EQ(p.where, (Point{1, 0, 0}));
  // The two unwelded contacts also count as intersecting pairs, touching along the border.
  ASSERT_EQ(r.intersections.size(), 1u);
  EXPECT_EQ(r.intersections[0].touching, 2u);
  EXPECT_EQ(r.intersections[0].crossing, 0u);
  EXPECT_EQ(r[Check::surface_intersection].problems[0].detail, "touching");

  Model welded;  // the same with upper split at the junction vertex
  welded.surface("upper").tri({0, 0, 0}, {1, 0, 0}, {1, 1, 0}).tri({1, 0, 0}, {2, 0, 0}, {1, 1, 0});
  welded.surface("lower").tri({0, 0, 0}, {1, -1, 0}, {1, 0, 0}).tri({1, 0, 0}, {1, -1, 0}, {2, 0, 0});
  const ValidationReport rw = welded.validate();
  expect_only(rw, {});
}

TEST(ValidateChecks, DegenerateTriangles) {
  Model m;
  m.surface("s").tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.tri({5, 0, 0}, {6, 0, 0}, {7, 0, 0});  // collinear
  const std::uint32_t a = m.vertex({0, 0, 0}), b = m.vertex({1, 0, 0});
  SurfaceComplex c = m.complex();
  c.surfaces[0].parts[0].triangles.push_back({a, b, a});  // repeated vertex
  const ValidationReport r = validate_complex(c);
  ASSERT_EQ(count(r, Check::degenerate_triangle), 2u);
  EXPECT_EQ(r[Check::degenerate_triangle].problems[0].detail, "zero area");
  EXPECT_EQ(r[Check::degenerate_triangle].problems[0].triangles[0].triangle, 1u);
  EXPECT_EQ(r[Check::degenerate_triangle].problems[1].detail, "repeated vertex");
  EXPECT_EQ(r[Check::degenerate_triangle].problems[1].triangles[0].triangle, 2u);

  Model thin;  // a sliver, but not degenerate
  thin.surface("s").tri({0, 0, 0}, {1, 0, 0}, {0.5, 1e-12, 0});
  EXPECT_EQ(count(thin.validate(), Check::degenerate_triangle), 0u);
}

TEST(ValidateChecks, DuplicateTriangles) {
  Model m;
  m.surface("a").tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.surface("b").tri({1, 0, 0}, {0, 0, 0}, {0, 1, 0});  // the same, reversed
  const ValidationReport r = m.validate();
  ASSERT_EQ(count(r, Check::duplicate_triangle), 1u);
  const Problem& p = r[Check::duplicate_triangle].problems[0];
  EXPECT_EQ(p.surfaces, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(p.detail, "opposite winding");
  EXPECT_EQ(count(r, Check::surface_intersection), 0u);  // reported once, as a duplicate

  Model neighbours;
  neighbours.surface("a").square(0, 0, 0);
  EXPECT_EQ(count(neighbours.validate(), Check::duplicate_triangle), 0u);
}

TEST(ValidateChecks, NonManifoldEdgeInOneSurfaceOnly) {
  Model m;
  m.surface("book").tri({0, 0, 0}, {0, 1, 0}, {1, 0, 0}).tri({0, 0, 0}, {0, 1, 0}, {-1, 0, 0});
  m.tri({0, 0, 0}, {0, 1, 0}, {0, 0, 1});
  const ValidationReport r = m.validate();
  ASSERT_EQ(count(r, Check::non_manifold_edge), 1u);
  EXPECT_EQ(r[Check::non_manifold_edge].problems[0].value, 3.0);
  EXPECT_EQ(r[Check::non_manifold_edge].problems[0].triangles.size(), 3u);

  Model junction;  // three surfaces at one edge: a normal junction
  junction.surface("h1").tri({0, 0, 0}, {0, 1, 0}, {1, 0, 0});
  junction.surface("h2").tri({0, 0, 0}, {0, 1, 0}, {-1, 0, 0});
  junction.surface("fault").tri({0, 0, 0}, {0, 1, 0}, {0, 0, 1});
  const ValidationReport rj = junction.validate();
  expect_only(rj, {});
}

TEST(ValidateChecks, NonManifoldVertex) {
  Model m;  // two triangles of one surface touching at a vertex
  m.surface("bowtie").tri({0, 0, 0}, {1, -1, 0}, {1, 1, 0}).tri({0, 0, 0}, {-1, 1, 0}, {-1, -1, 0});
  const ValidationReport r = m.validate();
  ASSERT_EQ(count(r, Check::non_manifold_vertex), 1u);
  EXPECT_EQ(r[Check::non_manifold_vertex].problems[0].value, 2.0);
  EXPECT_EQ(r[Check::non_manifold_vertex].problems[0].where, (Point{0, 0, 0}));
  EXPECT_TRUE(r.passed(false));  // a warning
  EXPECT_FALSE(r.passed(true));

  Model apart;  // the same triangles in two surfaces
  apart.surface("a").tri({0, 0, 0}, {1, -1, 0}, {1, 1, 0});
  apart.surface("b").tri({0, 0, 0}, {-1, 1, 0}, {-1, -1, 0});
  EXPECT_EQ(count(apart.validate(), Check::non_manifold_vertex), 0u);
}

TEST(ValidateChecks, MoebiusBandIsNotOrientable) {
  auto band = [](bool twist) {
    Model m;
    m.surface(twist ? "moebius" : "ring");
    const int n = 16;
    auto at = [&](int i, double v) {
      const double u = 2 * kPi * (i % n) / n;
      const double w = twist ? u / 2 : 0;
      // At i == n the twisted band comes back with v reversed.
      const double s = (twist && i == n) ? -v : v;
      return Point{(2 + s * std::cos(w)) * std::cos(u), (2 + s * std::cos(w)) * std::sin(u), s * std::sin(w)};
    };
    for (int i = 0; i < n; ++i) {
      m.tri(at(i, -0.5), at(i + 1, -0.5), at(i + 1, 0.5));
      if (i % 3 == 0)  // some triangles wound the other way: still orientable for the ring
        m.tri(at(i, -0.5), at(i, 0.5), at(i + 1, 0.5));
      else
        m.tri(at(i, -0.5), at(i + 1, 0.5), at(i, 0.5));
    }
    return m;
  };
  const ValidationReport r = band(true).validate();
  ASSERT_EQ(count(r, Check::non_orientable), 1u);
  EXPECT_EQ(r[Check::non_orientable].problems[0].surfaces, std::vector<std::uint32_t>{0});
  EXPECT_EQ(count(r, Check::self_intersection), 0u);
  const ValidationReport ring = band(false).validate();
  expect_only(ring, {});
}

TEST(ValidateChecks, IsolatedVertex) {
  Model m;
  m.surface("s").tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.vertex({5, 5, 5});
  const ValidationReport r = m.validate();
  ASSERT_EQ(count(r, Check::isolated_vertex), 1u);
  EXPECT_EQ(r[Check::isolated_vertex].problems[0].vertices, std::vector<std::uint32_t>{3});
  EXPECT_EQ(r[Check::isolated_vertex].problems[0].where, (Point{5, 5, 5}));
  // The isolated vertex does not count in the model's extent.
  EXPECT_EQ(r.box_max, (Point{1, 1, 0}));
  Model none;
  none.surface("s").tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_EQ(count(none.validate(), Check::isolated_vertex), 0u);
}

TEST(ValidateChecks, NearGapBetweenBorders) {
  auto pair = [](double gap) {
    Model m;
    m.surface("west").square(0, 0, 0);
    m.surface("east").square(1 + gap, 0, 0);
    return m;
  };
  const ValidationReport r = pair(1e-6).validate();        // tolerance 1e-4 of a diagonal of about 2.2
  expect_only(r, {Check::near_gap, Check::close_curves});  // the unwelded borders also run side by side
  ASSERT_EQ(count(r, Check::near_gap), 4u);  // two border vertices of each, within the tolerance of the other
  ASSERT_EQ(r.gaps.size(), 2u);
  EXPECT_EQ(r.gaps[0].a, 0u);
  EXPECT_EQ(r.gaps[0].b, 1u);
  EXPECT_NEAR(r.gaps[0].max_gap, 1e-6, 1e-12);
  EXPECT_FALSE(r.passed(false));

  // 0.1 apart: no longer a gap, but two curves the mesher must keep apart.
  expect_only(pair(0.1).validate(), {Check::close_curves});
  expect_only(pair(0.6).validate(), {});  // far apart
  expect_only(pair(0.0).validate(), {});  // welded
  ValidateOptions wide;
  wide.gap_tolerance = 0.1;
  EXPECT_EQ(count(pair(0.1).validate(wide), Check::near_gap), 4u);
  ValidateOptions off;
  off.gap_tolerance = 0;
  EXPECT_EQ(count(pair(1e-6).validate(off), Check::near_gap), 0u);
}

TEST(ValidateChecks, ShortEdges) {
  Model m;
  m.surface("s");
  for (int i = 0; i < 4; ++i) m.square(i, 0, 0);
  m.tri({10, 0, 0}, {11, 0, 0}, {10, 1e-4, 0});  // a short border edge: on a feature curve
  const ValidationReport r = m.validate();
  EXPECT_EQ(count(r, Check::short_edge), 0u);
  ASSERT_EQ(count(r, Check::short_feature_edge), 1u);
  EXPECT_NEAR(r[Check::short_feature_edge].problems[0].value, 1e-4, 1e-12);

  // A rectangle triangulated around a short edge ab in its middle.
  Model inner;
  const Point p0{0, 0, 0}, p1{2, 0, 0}, p2{2, 1, 0}, p3{0, 1, 0}, a{1, 0.5, 0}, b{1 + 1e-4, 0.5, 0};
  inner.surface("strip").tri(p0, a, p3).tri(p0, b, a).tri(p0, p1, b).tri(p1, p2, b).tri(b, p2, a).tri(a, p2, p3);
  const ValidationReport ri = inner.validate();
  expect_only(ri, {Check::short_edge});
  ASSERT_EQ(count(ri, Check::short_edge), 1u);
  EXPECT_NEAR(ri[Check::short_edge].problems[0].where[0], 1 + 0.5e-4, 1e-12);
  EXPECT_EQ(ri[Check::short_edge].problems[0].edges.size(), 1u);
  ValidateOptions off;
  off.short_edge_ratio = 0;
  EXPECT_EQ(count(inner.validate(off), Check::short_edge), 0u);
}

TEST(ValidateChecks, NearTangentJunction) {
  auto hinge = [](double degrees) {
    Model m;
    const double a = degrees * kPi / 180;
    m.surface("h").tri({0, 0, 0}, {0, 1, 0}, {1, 0.5, 0});
    m.surface("f").tri({0, 0, 0}, {0, 1, 0}, {std::cos(a), 0.5, std::sin(a)});
    return m;
  };
  const ValidationReport r = hinge(2).validate();
  ASSERT_EQ(count(r, Check::near_tangent), 1u);
  EXPECT_NEAR(r[Check::near_tangent].problems[0].value, 2.0, 1e-9);
  EXPECT_EQ(count(r, Check::surface_intersection), 0u);
  EXPECT_EQ(count(hinge(90).validate(), Check::near_tangent), 0u);
  EXPECT_EQ(count(hinge(178).validate(), Check::near_tangent), 0u);
  ValidateOptions wide;
  wide.tangent_angle = 20;
  EXPECT_EQ(count(hinge(10).validate(wide), Check::near_tangent), 1u);
}

TEST(ValidateChecks, SmallAngleFeatureCorner) {
  Model m;  // a spike: its two border edges meet at about 1.7 degrees
  m.surface("spike").tri({0, 0, 0}, {1, 0, 0}, {1, 0.03, 0});
  const ValidationReport r = m.validate();
  ASSERT_EQ(count(r, Check::feature_corner), 1u);
  EXPECT_EQ(r[Check::feature_corner].problems[0].where, (Point{0, 0, 0}));
  EXPECT_NEAR(r[Check::feature_corner].problems[0].value, std::atan(0.03) * 180 / kPi, 1e-9);

  Model square;
  square.surface("s").square(0, 0, 0);
  EXPECT_EQ(count(square.validate(), Check::feature_corner), 0u);
}

// A strip 10 long and `width` wide, its long borders split into unit edges:
// one closed border curve whose long sides run side by side.
Model strip(double width) {
  Model m;
  auto& s = m.surface("strip");
  for (int i = 0; i < 10; ++i) {
    const double x = i;
    s.tri({x, 0, 0}, {x + 1, 0, 0}, {x + 1, width, 0});
    s.tri({x, 0, 0}, {x + 1, width, 0}, {x, width, 0});
  }
  return m;
}

TEST(ValidateChecks, CloseCurvesAwayFromCorners) {
  const ValidationReport r = strip(0.2).validate();  // median edge about 1: limit 0.5
  ASSERT_EQ(count(r, Check::close_curves), 1u) << "one pair of curves: the border with itself";
  EXPECT_NEAR(r[Check::close_curves].problems[0].value, 0.2, 1e-12);
  EXPECT_NEAR(r[Check::close_curves].problems[0].where[1], 0.1, 1e-12);
  // The edges near the short sides are close only because the border turns there.
  const Point& where = r[Check::close_curves].problems[0].where;
  EXPECT_GT(where[0], 0.8);
  EXPECT_LT(where[0], 9.2);
  ValidateOptions tight;
  tight.curve_distance = 0.1;
  EXPECT_EQ(count(strip(0.2).validate(tight), Check::close_curves), 0u);
  EXPECT_EQ(count(strip(3).validate(), Check::close_curves), 0u);
  // Curves meeting at a right-angled corner are not close curves.
  Model square;
  square.surface("s").square(0, 0, 0);
  EXPECT_EQ(count(square.validate(), Check::close_curves), 0u);
}

TEST(ValidateChecks, SitesCarrySourceLines) {
  Model m;
  m.surface("h").tri({0, 0, 0}, {4, 0, 0}, {0, 4, 0}, 11);
  m.surface("f").tri({1, 1, -1}, {1, 1, 1}, {2, 0.5, 0}, 27);
  const ValidationReport r = m.validate();
  ASSERT_EQ(count(r, Check::surface_intersection), 1u);
  const Problem& p = r[Check::surface_intersection].problems[0];
  EXPECT_EQ(p.triangles[0].line, 11u);
  EXPECT_EQ(p.triangles[1].line, 27u);
  EXPECT_EQ(describe(m.complex(), p.triangles[1]), "'f' triangle 0 (f.ts:27)");
}

TEST(ValidateChecks, StoredProblemsAreBoundedButCounted) {
  Model m;
  m.surface("s");
  for (int i = 0; i < 5; ++i) m.tri({10.0 * i, 0, 0}, {10.0 * i + 1, 0, 0}, {10.0 * i + 2, 0, 0});
  ValidateOptions options;
  options.max_stored = 2;
  const ValidationReport r = m.validate(options);
  EXPECT_EQ(count(r, Check::degenerate_triangle), 5u);
  EXPECT_EQ(r[Check::degenerate_triangle].problems.size(), 2u);
  std::ostringstream out;
  write_validation_text(out, m.complex(), r, false, 1);
  EXPECT_NE(out.str().find("... and 4 more"), std::string::npos) << out.str();
}

TEST(ValidateTopology, CoherentWindingFindsTheConflict) {
  // Two triangles sharing an edge in the same direction: the second is flipped.
  const std::vector<Triangle> pair{{0, 1, 2}, {1, 3, 2}};
  const CoherentWinding ok = coherent_winding(pair, EdgeMap(pair));
  EXPECT_FALSE(ok.conflict);
  EXPECT_EQ(ok.flip, (std::vector<char>{0, 0}));
  const std::vector<Triangle> bad{{0, 1, 2}, {1, 2, 3}};
  EXPECT_EQ(coherent_winding(bad, EdgeMap(bad)).flip, (std::vector<char>{0, 1}));
}

TEST(ValidateReportOutput, JsonAndProblemFiles) {
  Model m;
  m.surface("horizon \"A\"").square(0, 0, 0, 4, 4);
  m.surface("fault").tri({1, 2, -1}, {3, 2, -1}, {2, 2, 1});
  const ValidationReport r = m.validate();
  std::ostringstream json;
  write_validation_json(json, m.complex(), r, false);
  const std::string j = json.str();
  EXPECT_NE(j.find("\"valid\": false"), std::string::npos);
  EXPECT_NE(j.find("\"surface-intersection\": 2"), std::string::npos) << j;  // the fault crosses both triangles
  EXPECT_NE(j.find("horizon \\\"A\\\""), std::string::npos);

  char dir[] = "/tmp/geotet-validate-XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string obj = std::string(dir) + "/problems.obj", vtp = std::string(dir) + "/problems.vtp";
  write_problems_file(obj, m.complex(), r);
  write_problems_file(vtp, m.complex(), r);
  std::ifstream in(obj);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("g surface-intersection\nf "), std::string::npos) << text;
  std::ifstream vin(vtp);
  const std::string vtext((std::istreambuf_iterator<char>(vin)), std::istreambuf_iterator<char>());
  EXPECT_NE(vtext.find("<VTKFile"), std::string::npos);
  EXPECT_NE(vtext.find("check_names"), std::string::npos);
  EXPECT_THROW(write_problems_file(std::string(dir) + "/problems.txt", m.complex(), r), Error);
  std::remove(obj.c_str());
  std::remove(vtp.c_str());
  ::rmdir(dir);
}

// The shared real models ------------------------------------------------------

namespace {
std::string shared(const std::string& path) { return std::string(GEOTET_SHARED_DATA) + "/" + path; }
bool exists(const std::string& path) { return std::ifstream(path).good(); }
}  // namespace

TEST(ValidateRealData, RingModelsA1AndA2Pass) {
  for (const char* file : {"ringmesh_modelA1/modelA1.ml", "ringmesh_modelA2/modelA2.ml"}) {
    if (!exists(shared(file))) GTEST_SKIP() << shared(file) << " is absent";
    const SurfaceComplex c = read_models({shared(file)});
    const ValidationReport r = validate_complex(c);
    EXPECT_TRUE(r.passed(false)) << file;
    EXPECT_EQ(r.count(Severity::error), 0u) << file;
    EXPECT_TRUE(r.intersections.empty()) << file;
    EXPECT_EQ(count(r, Check::free_border), 0u) << file << ": the model is sealed";
  }
}

TEST(ValidateRealData, ClaudiusFaultCrossesTheHorizons) {
  const std::string dir = shared("claudius/");
  if (!exists(dir + "Fault.ts")) GTEST_SKIP() << dir << " is absent";
  std::vector<std::string> files;
  for (int i = 0; i < 5; ++i) files.push_back(dir + "Claudius_surfaces_" + std::to_string(i) + ".vtp");
  const ValidationReport vtp_only = validate_complex(read_models(files));
  EXPECT_EQ(count(vtp_only, Check::surface_intersection), 1455u);
  files.push_back(dir + "Fault.ts");
  const SurfaceComplex c = read_models(files);
  const ValidationReport r = validate_complex(c);
  EXPECT_FALSE(r.passed(false));
  EXPECT_EQ(count(r, Check::surface_intersection), 1535u);
  EXPECT_EQ(count(r, Check::self_intersection), 0u);
  // Per pair of surfaces, as listed in claudius/SOURCE.txt.
  std::map<std::pair<std::string, std::string>, std::size_t> pairs;
  for (const IntersectionSummary& s : r.intersections) {
    pairs[{c.surfaces[s.a].name, c.surfaces[s.b].name}] = s.pairs;
    EXPECT_GT(s.length, 0);
  }
  const std::map<std::pair<std::string, std::string>, std::size_t> expected{
      {{"Claudius_surfaces_0", "Claudius_surfaces_3"}, 303},
      {{"Claudius_surfaces_1", "Claudius_surfaces_3"}, 307},
      {{"Claudius_surfaces_2", "Claudius_surfaces_3"}, 316},
      {{"Claudius_surfaces_3", "Claudius_surfaces_4"}, 529},
      {{"Claudius_surfaces_4", "SmallFault"}, 80}};
  EXPECT_EQ(pairs, expected);
}

TEST(ValidateChecks, TopologyOnlySkipsTrianglePairs) {
  Model m;  // a square and a triangle through it
  m.surface("a").square(0, 0, 0);
  m.surface("b").tri({0.5, 0.5, -1}, {0.5, 0.5, 1}, {0.5, 3, 0});
  ValidateOptions topology;
  topology.topology_only = true;
  EXPECT_GT(count(m.validate(), Check::surface_intersection), 0u);
  const ValidationReport r = m.validate(topology);
  EXPECT_EQ(count(r, Check::surface_intersection), 0u);
  EXPECT_GT(r[Check::free_border].count, 0u);
}
