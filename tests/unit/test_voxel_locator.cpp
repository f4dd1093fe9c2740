// The voxel grid that answers the mesher's subdomain and intersection queries
// away from the surfaces: every answer it gives must be the domain's own.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "geotet/geometry.hpp"
#include "mesher/voxel_locator.hpp"

namespace geotet {
namespace {

using Triangles = std::vector<std::array<Point, 3>>;

// The two triangles of the rectangle [x0, x1] x [y0, y1] at height z(x, y) = a + b x + c y.
void add_tilted_rectangle(Triangles& out, double x0, double x1, double y0, double y1, double a, double b, double c) {
  auto p = [&](double x, double y) { return Point{x, y, a + b * x + c * y}; };
  out.push_back({p(x0, y0), p(x1, y0), p(x1, y1)});
  out.push_back({p(x0, y0), p(x1, y1), p(x0, y1)});
}

// The twelve triangles of an axis-aligned box.
void add_box(Triangles& out, const Point& lo, const Point& hi) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      auto corner = [&](int a, int b) {
        Point p{};
        p[axis] = side ? hi[axis] : lo[axis];
        p[u] = a ? hi[u] : lo[u];
        p[v] = b ? hi[v] : lo[v];
        return p;
      };
      out.push_back({corner(0, 0), corner(1, 0), corner(1, 1)});
      out.push_back({corner(0, 0), corner(1, 1), corner(0, 1)});
    }
}

// A 10 x 8 x 6 box cut by a tilted plane z = 2 + 0.2 x + 0.1 y into strata 1
// (below) and 2 (above), with a closed cube of stratum 3 inside stratum 2.
struct Model {
  Triangles triangles;
  Point lo{0, 0, 0}, hi{10, 8, 6};
  static double plane(double x, double y) { return 2 + 0.2 * x + 0.1 * y; }
  static bool in_cube(const Point& p) {
    return p[0] > 6 && p[0] < 8 && p[1] > 5 && p[1] < 7 && p[2] > 4.6 && p[2] < 5.6;
  }
  static int truth(const Point& p) {
    for (int k = 0; k < 3; ++k)
      if (p[k] < 0 || p[k] > (k == 0 ? 10 : k == 1 ? 8 : 6)) return 0;
    if (in_cube(p)) return 3;
    return p[2] < plane(p[0], p[1]) ? 1 : 2;
  }
  Model() {
    add_box(triangles, lo, hi);
    add_tilted_rectangle(triangles, 0, 10, 0, 8, 2, 0.2, 0.1);
    add_box(triangles, {6, 5, 4.6}, {8, 7, 5.6});
  }
};

TEST(VoxelLocator, EveryAnswerIsTheDomainsAndMostPointsGetOne) {
  const Model model;
  int asked = 0;
  const detail::VoxelLocator grid(model.triangles, model.lo, model.hi, 50000, [&](const Point& p) {
    ++asked;
    return Model::truth(p);
  });
  EXPECT_GT(grid.voxels(), 40000u);
  EXPECT_GT(grid.clear_voxels(), grid.voxels() / 2);
  // One question per connected piece: below, above around the cube, inside the cube.
  EXPECT_EQ(grid.pieces(), 3u);
  EXPECT_EQ(asked, 3);

  std::mt19937 random(7);
  std::uniform_real_distribution<double> x(-0.5, 10.5), y(-0.5, 8.5), z(-0.5, 6.5);
  int known = 0, samples = 20000;
  for (int i = 0; i < samples; ++i) {
    const Point p{x(random), y(random), z(random)};
    const int s = grid.subdomain(p[0], p[1], p[2]);
    if (s == detail::VoxelLocator::kUnknown) continue;
    ++known;
    ASSERT_EQ(s, Model::truth(p)) << "at (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  }
  EXPECT_GT(known, samples / 2);
  // Points exactly on a surface are never answered from the grid.
  for (double px = 0.05; px < 10; px += 0.37)
    for (double py = 0.05; py < 8; py += 0.41)
      EXPECT_EQ(grid.subdomain(px, py, Model::plane(px, py)), detail::VoxelLocator::kUnknown);
  EXPECT_EQ(grid.subdomain(std::nan(""), 1, 1), detail::VoxelLocator::kUnknown);
}

TEST(VoxelLocator, ABoxIsClearOnlyWhenNoSurfaceCrossesIt) {
  const Model model;
  const detail::VoxelLocator grid(model.triangles, model.lo, model.hi, 50000, Model::truth);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> x(0, 10), y(0, 8), z(0, 6), d(-0.6, 0.6);
  int clear = 0;
  for (int i = 0; i < 20000; ++i) {
    const Point a{x(random), y(random), z(random)};
    const Point b{a[0] + d(random), a[1] + d(random), a[2] + d(random)};
    if (!grid.box_is_clear(a, b)) continue;
    ++clear;
    // Nothing crosses a clear box: every point of it is in the same stratum.
    const int s = Model::truth(a);
    for (int cx = 0; cx < 2; ++cx)
      for (int cy = 0; cy < 2; ++cy)
        for (int cz = 0; cz < 2; ++cz) {
          const Point c{cx ? b[0] : a[0], cy ? b[1] : a[1], cz ? b[2] : a[2]};
          ASSERT_EQ(Model::truth(c), s) << "box from (" << a[0] << ", " << a[1] << ", " << a[2] << ")";
        }
  }
  EXPECT_GT(clear, 2000);
  // A segment across the tilted plane, short or long, is never clear.
  EXPECT_FALSE(grid.box_is_clear(Point{5, 4, Model::plane(5, 4) - 0.2}, Point{5.1, 4, Model::plane(5, 4) + 0.2}));
  EXPECT_FALSE(grid.box_is_clear(Point{1, 1, 0.5}, Point{9, 7, 5.5}));
  // Nor one that leaves the grid.
  EXPECT_FALSE(grid.box_is_clear(Point{1, 1, 1}, Point{1, 1, 7}));
}

// Every triangle a segment meets (CGAL's exact predicate) is among the
// segment's candidates, for segments short and long, in and out of the grid,
// through the triangles' corners and edges, and along the walls.
TEST(VoxelLocator, ASegmentsCandidatesHoldEveryTriangleItMeets) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const Model model;
  const detail::VoxelLocator grid(model.triangles, model.lo, model.hi, 50000, Model::truth);
  std::vector<K::Triangle_3> exact;
  const auto cgal = [](const Point& p) { return K::Point_3(p[0], p[1], p[2]); };
  for (const auto& t : model.triangles) exact.emplace_back(cgal(t[0]), cgal(t[1]), cgal(t[2]));
  std::mt19937 random(5);
  std::uniform_real_distribution<double> x(-1, 11), y(-1, 9), z(-1, 7), d(-1.5, 1.5), unit(0, 1);
  std::vector<std::uint32_t> candidates;
  std::size_t asked = 0, answered = 0, met = 0, listed = 0;
  const auto check = [&](const Point& a, const Point& b) {
    ++asked;
    if (!grid.candidates(a, b, candidates)) return;
    ++answered;
    listed += candidates.size();
    ASSERT_TRUE(std::is_sorted(candidates.begin(), candidates.end()));
    ASSERT_EQ(std::adjacent_find(candidates.begin(), candidates.end()), candidates.end());
    const K::Segment_3 s(cgal(a), cgal(b));
    for (std::uint32_t t = 0; t < exact.size(); ++t)
      if (CGAL::do_intersect(s, exact[t])) {
        ++met;
        ASSERT_TRUE(std::binary_search(candidates.begin(), candidates.end(), t))
            << "triangle " << t << " met by (" << a[0] << ", " << a[1] << ", " << a[2] << ") - (" << b[0] << ", "
            << b[1] << ", " << b[2] << ")";
      }
  };
  for (int i = 0; i < 20000; ++i) {
    const Point a{x(random), y(random), z(random)};
    check(a, Point{a[0] + d(random), a[1] + d(random), a[2] + d(random)});
  }
  // From a corner or an edge point of a triangle, and within a wall's plane.
  for (int i = 0; i < 5000; ++i) {
    const auto& t = model.triangles[random() % model.triangles.size()];
    const double u = unit(random);
    const Point on_edge = t[0] + u * (t[1] - t[0]);
    const Point a = i % 2 ? t[random() % 3] : on_edge;
    check(a, Point{a[0] + d(random), a[1] + d(random), a[2] + d(random)});
    check(Point{x(random), y(random), 0}, Point{x(random), y(random), 0});
  }
  // Across the whole model, and outside it.
  check(Point{-3, -3, -3}, Point{13, 11, 9});
  check(Point{-3, 4, 3}, Point{13, 4.5, 3.5});
  check(Point{20, 20, 20}, Point{21, 22, 23});
  EXPECT_GT(met, 1000u);
  EXPECT_GT(answered, asked * 9 / 10);
  // Few candidates for segments about a voxel or two long.
  EXPECT_LT(static_cast<double>(listed) / static_cast<double>(answered), 12.0);
  // A segment far longer than the grid's limit goes to the domain.
  const detail::VoxelLocator fine(model.triangles, model.lo, model.hi, 8000000, Model::truth);
  EXPECT_FALSE(fine.candidates(Point{0, 0, 0}, Point{10, 8, 6}, candidates));
}

TEST(VoxelLocator, NoGridForAnEmptyBudgetOrAFlatBox) {
  const Model model;
  const detail::VoxelLocator none(model.triangles, model.lo, model.hi, 0, Model::truth);
  EXPECT_EQ(none.voxels(), 0u);
  EXPECT_EQ(none.subdomain(1, 1, 1), detail::VoxelLocator::kUnknown);
  EXPECT_FALSE(none.box_is_clear(Point{1, 1, 1}, Point{1.1, 1.1, 1.1}));
  std::vector<std::uint32_t> candidates;
  EXPECT_FALSE(none.candidates(Point{1, 1, 1}, Point{1.1, 1.1, 1.1}, candidates));
  const detail::VoxelLocator flat(model.triangles, Point{0, 0, 0}, Point{0, 0, 0}, 1000, Model::truth);
  EXPECT_EQ(flat.subdomain(0, 0, 0), detail::VoxelLocator::kUnknown);
}

}  // namespace
}  // namespace geotet
