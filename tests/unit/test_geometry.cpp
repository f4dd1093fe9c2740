// Double-precision helpers of geometry.hpp that the mesher builds on.
#include <gtest/gtest.h>

#include <optional>

#include "geotet/geometry.hpp"

namespace geotet {
namespace {

// RING A2 with one thread: the dual of a flat cell ran from 4e20 below the
// model to above its bottom. Measured from that far end, the crossing came
// out at z = 0, 1838 m off the plane, twice, and CGAL stopped on a vertex
// inserted twice; from the near end it is on the plane.
TEST(SegmentPlanePoint, FromTheNearEndWhenTheFarEndIsAtInfinity) {
  const Point far{8978.6955816247864, -1571.4083785372509, -4.0052529895110751e+20};
  const Point near{8978.6955816247864, -1571.4083785372509, -1026.7607591628648};
  const double z = -1837.56298828125;
  const Point a{8000, -2000, z}, b{9500, -2000, z}, c{9000, -1000, z};
  for (const auto& [s, t] : {std::pair{far, near}, std::pair{near, far}}) {
    const std::optional<Point> p = segment_plane_point(s, t, a, b, c);
    ASSERT_TRUE(p);
    EXPECT_DOUBLE_EQ((*p)[2], z);
    EXPECT_DOUBLE_EQ((*p)[0], far[0]);
    EXPECT_DOUBLE_EQ((*p)[1], far[1]);
  }
}

TEST(SegmentPlanePoint, CrossingOfAnObliqueSegment) {
  const Point a{0, 0, 1}, b{4, 0, 1}, c{0, 4, 1};
  const std::optional<Point> p = segment_plane_point(Point{1, 1, 0}, Point{2, 3, 4}, a, b, c);
  ASSERT_TRUE(p);
  EXPECT_NEAR((*p)[0], 1.25, 1e-15);
  EXPECT_NEAR((*p)[1], 1.5, 1e-15);
  EXPECT_NEAR((*p)[2], 1.0, 1e-15);
}

// The faulted testdata model's sides lie in the planes x, y, z = 0, where
// CGAL's own construction takes exact arithmetic: rounding must not push
// the point out of a box with no extent across the plane.
TEST(SegmentPlanePoint, OnATriangleInACoordinatePlane) {
  const Point a{0, 0, 0}, b{0, 40, 0}, c{0, 0, 30};
  // In doubles the crossing comes out at x = 2.8e-17 here.
  const Point s{-1.807, 23.873, 3.253}, t{0.239, 25.237, 11.386};
  const std::optional<Point> p = segment_plane_point(s, t, a, b, c);
  ASSERT_TRUE(p);
  const double f = 1.807 / 2.046;  // where along st x is 0
  EXPECT_NEAR((*p)[0], 0.0, 1e-14);
  EXPECT_NEAR((*p)[1], s[1] + f * (t[1] - s[1]), 1e-12);
  EXPECT_NEAR((*p)[2], s[2] + f * (t[2] - s[2]), 1e-12);
}

TEST(SegmentPlanePoint, NothingForParallelSegmentsOrPointsOffTheTriangle) {
  const Point a{0, 0, 1}, b{4, 0, 1}, c{0, 4, 1};
  EXPECT_FALSE(segment_plane_point(Point{0, 0, 1}, Point{3, 0, 1}, a, b, c));         // in the plane
  EXPECT_FALSE(segment_plane_point(Point{0, 0, 1}, Point{3, 0, 1 + 1e-9}, a, b, c));  // nearly so
  EXPECT_FALSE(segment_plane_point(Point{9, 9, 0}, Point{9, 9, 2}, a, b, c));         // crosses the plane far off
}

}  // namespace
}  // namespace geotet
