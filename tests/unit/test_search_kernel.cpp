// The tests of the AABB trees' kernel (search_kernel.hpp) give Epick's
// answers: the ray's triangle test and the point's box test exactly, the
// ray's box test never a false no.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include "geotet/geometry.hpp"
#include "geotet/spatial.hpp"
#include "search_kernel.hpp"

namespace geotet {
namespace {

using P = Kernel::Point_3;

TEST(SearchKernel, TriangleTestIsEpicks) {
  std::mt19937 random(17);
  std::uniform_real_distribution<double> coordinate(-1, 1), unit(0, 1);
  // Coordinates on a coarse grid half of the time, so that rays run through
  // corners and edges and lie in triangles' planes.
  const auto point = [&](bool grid) {
    if (grid)
      return P(std::round(coordinate(random) * 2), std::round(coordinate(random) * 2),
               std::round(coordinate(random) * 2));
    return P(coordinate(random), coordinate(random), coordinate(random));
  };
  const SearchKernel::Do_intersect_3 ours;
  const Kernel::Do_intersect_3 epick;
  int hits = 0, degenerate = 0;
  for (int i = 0; i < 200000; ++i) {
    const bool grid = i % 2 == 0;
    const Kernel::Triangle_3 t(point(grid), point(grid), point(grid));
    if (t.is_degenerate()) continue;
    P from = point(grid);
    if (i % 7 == 0) {  // from a point of the triangle's edge or inside it
      const double u = unit(random), v = i % 14 == 0 ? 0 : unit(random) * (1 - u);
      from = t[0] + u * (t[1] - t[0]) + v * (t[2] - t[0]);
    }
    P through = point(grid);
    if (i % 5 == 0) through = t[i % 3];  // through a corner
    if (from == through) continue;
    const Kernel::Ray_3 ray(from, through);
    const bool expected = epick(ray, t);
    ASSERT_EQ(ours(ray, t), expected) << "ray " << from << " -> " << through << ", triangle " << t;
    ASSERT_EQ(ours(t, ray), expected);
    hits += expected;
    degenerate += CGAL::orientation(from, through, t[0], t[1]) == CGAL::ZERO ||
                  CGAL::orientation(t[0], t[1], t[2], from) == CGAL::ZERO;
  }
  EXPECT_GT(hits, 10000);
  EXPECT_GT(degenerate, 10000);  // the fallback's cases were tried too
}

TEST(SearchKernel, BoxTestNeverMissesWhatEpickMeets) {
  std::mt19937 random(19);
  std::uniform_real_distribution<double> coordinate(-1, 1);
  const SearchKernel::Do_intersect_3 ours;
  const Kernel::Do_intersect_3 epick;
  int meets = 0, extra = 0;
  for (int i = 0; i < 200000; ++i) {
    // Boxes near the origin and far from it (UTM-like coordinates).
    const double shift = i % 2 ? 0 : 4.5e6;
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      const double a = coordinate(random), b = coordinate(random);
      lo[k] = shift + std::min(a, b), hi[k] = shift + std::max(a, b);
    }
    if (i % 3 == 0) hi[i % 9 / 3] = lo[i % 9 / 3];  // a flat box
    const CGAL::Bbox_3 box(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    const P from(shift + 2 * coordinate(random), shift + 2 * coordinate(random), shift + 2 * coordinate(random));
    P through(shift + 2 * coordinate(random), shift + 2 * coordinate(random), shift + 2 * coordinate(random));
    if (i % 4 == 0) through = P(from.x(), through.y(), through.z());  // parallel to a side
    if (i % 8 == 0) through = P(lo[0], lo[1], lo[2]);                 // through a corner
    if (from == through) continue;
    const Kernel::Ray_3 ray(from, through);
    const bool expected = epick(ray, box);
    if (expected) {
      ++meets;
      ASSERT_TRUE(ours(ray, box)) << "ray " << from << " -> " << through << ", box " << box;
      ASSERT_TRUE(ours(box, ray));
    } else {
      extra += ours(ray, box);
    }
  }
  EXPECT_GT(meets, 20000);
  EXPECT_LT(extra, meets / 100);  // a yes for a missed box is rare
}

TEST(SearchKernel, PointBoxTestIsEpicks) {
  std::mt19937 random(23);
  std::uniform_real_distribution<double> coordinate(-1, 1);
  const SearchKernel::Do_intersect_3 ours;
  const Kernel::Do_intersect_3 epick;
  int inside = 0, on_side = 0;
  for (int i = 0; i < 100000; ++i) {
    const double a = coordinate(random), b = coordinate(random), c = coordinate(random);
    const CGAL::Bbox_3 box(std::min(a, 0.0), std::min(b, 0.0), std::min(c, 0.0), std::max(a, 0.0), std::max(b, 0.0),
                           std::max(c, 0.0));
    double p[3] = {coordinate(random), coordinate(random), coordinate(random)};
    if (i % 3 == 0) p[i % 9 / 3] = i % 2 ? box.max(i % 9 / 3) : box.min(i % 9 / 3);  // on a side's plane
    const Kernel::Sphere_3 point(P(p[0], p[1], p[2]), 0);
    const bool expected = epick(point, box);
    ASSERT_EQ(ours(point, box), expected) << "point (" << p[0] << ", " << p[1] << ", " << p[2] << "), box " << box;
    ASSERT_EQ(ours(point, box, true), expected);
    ASSERT_EQ(ours(box, point), expected);
    inside += expected;
    on_side += expected && i % 3 == 0;
  }
  EXPECT_GT(inside, 2000);
  EXPECT_GT(on_side, 500);
  // A sphere with a radius is Epick's own test.
  const Kernel::Sphere_3 ball(P(2, 0, 0), 1.0001);
  EXPECT_EQ(ours(ball, CGAL::Bbox_3(0, 0, 0, 1, 1, 1)), epick(ball, CGAL::Bbox_3(0, 0, 0, 1, 1, 1)));
}

TEST(SearchKernel, ProjectionOnATriangleIsEpicksWithinRounding) {
  std::mt19937 random(29);
  std::uniform_real_distribution<double> coordinate(-1, 1);
  const SearchKernel::Construct_projected_point_3 ours;
  const Kernel::Construct_projected_point_3 epick;
  int tried = 0;
  for (int i = 0; i < 100000; ++i) {
    const double shift = i % 2 ? 0 : 4.5e6;  // UTM-like coordinates too
    const auto point = [&](double scale) {
      return P(shift + scale * coordinate(random), shift + scale * coordinate(random),
               shift + scale * coordinate(random));
    };
    // Needles and slivers as well as fat triangles.
    const P a = point(1), b = i % 5 == 0 ? P(a.x() + 1e-3, a.y() + 2, a.z()) : point(1), c = point(1);
    const Kernel::Triangle_3 t(a, b, c);
    if (t.is_degenerate()) continue;
    const P q = point(3);
    const double expected = std::sqrt(CGAL::squared_distance(q, epick(t, q)));
    const double got = std::sqrt(CGAL::squared_distance(q, ours(t, q)));
    ASSERT_NEAR(got, expected, 1e-9 * (1 + shift)) << "point " << q << ", triangle " << t;
    ASSERT_NEAR(std::sqrt(CGAL::squared_distance(ours(t, q), t)), 0, 1e-9 * (1 + shift));  // on the triangle
    ++tried;
  }
  EXPECT_GT(tried, 90000);
}

// A surface of small triangles with a few spanning the whole model (as a
// modeller's exports have): the search, which cuts the long ones for its
// closest-point queries, answers the closest distance that every triangle
// tried in turn gives, and names a triangle at that distance; with a hint too.
TEST(TriangleSearch, LongTrianglesGiveTheClosestPointOfEveryTriangleTried) {
  std::vector<Point> vertices;
  std::vector<Triangle> triangles;
  const auto grid_vertex = [&](int x, int y) { return static_cast<std::uint32_t>(y * 21 + x); };
  for (int y = 0; y <= 20; ++y)
    for (int x = 0; x <= 20; ++x) vertices.push_back({x * 1.0, y * 1.0, 0.05 * std::sin(x + 2.0 * y)});
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      triangles.push_back({grid_vertex(x, y), grid_vertex(x + 1, y), grid_vertex(x + 1, y + 1)});
      triangles.push_back({grid_vertex(x, y), grid_vertex(x + 1, y + 1), grid_vertex(x, y + 1)});
    }
  // Long triangles above the grid, from one side to the other.
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(),
                  {{-50, 10, 3}, {70, 10.5, 3.2}, {10, 11, 2.9}, {10, -60, 5}, {10.2, 80, 5.1}, {9, 10, 6}});
  triangles.push_back({base, base + 1, base + 2});
  triangles.push_back({base + 3, base + 4, base + 5});
  const TriangleSearch search(vertices, triangles);
  std::mt19937 random(31);
  std::uniform_real_distribution<double> along(-5, 25), up(-2, 8);
  for (int i = 0; i < 3000; ++i) {
    const Point q{along(random), along(random), up(random)};
    double best = std::numeric_limits<double>::infinity();
    for (const Triangle& t : triangles)
      best =
          std::min(best, closest_point_on_triangle(q, vertices[t[0]], vertices[t[1]], vertices[t[2]]).squared_distance);
    const ClosestTriangle got = search.closest(q);
    ASSERT_NEAR(got.squared_distance, best, 1e-9 * (1 + best)) << "query " << q[0] << " " << q[1] << " " << q[2];
    const Triangle& named = triangles[got.triangle];
    EXPECT_NEAR(
        closest_point_on_triangle(q, vertices[named[0]], vertices[named[1]], vertices[named[2]]).squared_distance, best,
        1e-9 * (1 + best));
    // From a hint: the closest point of a query nearby.
    const ClosestTriangle near = search.closest({q[0] + 0.3, q[1] - 0.2, q[2]});
    EXPECT_NEAR(search.closest(q, near).squared_distance, best, 1e-9 * (1 + best));
  }
  // Rays (which the search sends through the cut pieces' boxes to the whole
  // triangles): the nearest triangle that Epick says each ray meets.
  const auto cgal = [&](const Point& p) { return P(p[0], p[1], p[2]); };
  int hits = 0, long_hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const Point from{along(random), along(random), up(random)};
    const Point through{along(random), along(random), up(random)};
    if (from == through) continue;
    const Point unit = (1.0 / norm(through - from)) * (through - from);
    const Kernel::Ray_3 ray(cgal(from), cgal(through));
    double nearest = std::numeric_limits<double>::infinity();
    for (const Triangle& t : triangles) {
      const Kernel::Triangle_3 k(cgal(vertices[t[0]]), cgal(vertices[t[1]]), cgal(vertices[t[2]]));
      if (!CGAL::do_intersect(ray, k)) continue;
      const auto x = CGAL::intersection(ray, k);
      if (const P* p = x ? boost::get<P>(&*x) : nullptr)
        nearest = std::min(nearest, dot(Point{p->x(), p->y(), p->z()} - from, unit));
    }
    const std::optional<RayHit> hit = search.first_hit(from, through);
    ASSERT_EQ(hit.has_value(), std::isfinite(nearest)) << "ray " << i;
    if (!hit) continue;
    ++hits;
    long_hits += hit->triangle >= triangles.size() - 2;
    EXPECT_NEAR(hit->distance, nearest, 1e-9 * (1 + nearest)) << "ray " << i;
  }
  std::cout << "[ rays     ] " << hits << " of 3000 hit, " << long_hits << " first on a long triangle\n";
  EXPECT_GT(hits, 500);
  EXPECT_GT(long_hits, 100);  // the long triangles were hit first too
}

}  // namespace
}  // namespace geotet
