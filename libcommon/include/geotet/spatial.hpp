// Spatial queries over a triangle set (a CGAL AABB tree behind a plain
// interface, so callers need no CGAL headers): closest point, and the first
// triangle a ray hits, with degenerate hits (through an edge or a vertex, or
// two hits at one distance) flagged so callers can retry another direction.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "geotet/model.hpp"

namespace geotet {

struct ClosestTriangle {
  std::uint32_t triangle;  // index into the triangle list given
  Point point;
  double squared_distance;
};

struct RayHit {
  std::uint32_t triangle;
  double distance;  // along the unit direction
  bool degenerate;  // near an edge or vertex, or tied with another hit
};

class TriangleSearch {
 public:
  TriangleSearch(const std::vector<Point>& vertices, const std::vector<Triangle>& triangles);
  ~TriangleSearch();
  TriangleSearch(const TriangleSearch&) = delete;
  TriangleSearch& operator=(const TriangleSearch&) = delete;

  bool empty() const;
  ClosestTriangle closest(const Point& query) const;
  // The same, starting from a point known to lie on a triangle of the list
  // (an earlier answer near the query): a near start prunes most of the
  // tree (the default start is the nearest triangle corner, which on a
  // model's large triangles can be far).
  ClosestTriangle closest(const Point& query, const ClosestTriangle& hint) const;
  // The first triangle hit by the ray from `origin` through `through`, skipping
  // triangles for which skip(index) is true. nullopt when nothing is hit.
  std::optional<RayHit> first_hit(const Point& origin, const Point& through,
                                  const std::function<bool(std::uint32_t)>& skip = {}) const;

 private:
  template <class Result>
  ClosestTriangle found(const Point& query, const Result& result) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Which side of triangle abc the point q is on, exactly: +1 in front (the side
// (b-a)x(c-a) points to), -1 behind, 0 on its plane.
int side_of_triangle(const Point& a, const Point& b, const Point& c, const Point& q);

}  // namespace geotet
