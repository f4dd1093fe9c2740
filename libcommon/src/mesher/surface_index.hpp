// Geometric queries on the input triangles: an AABB tree of the complex
// (CGAL's, behind a pimpl: surface_index.cpp). Private to the mesher.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "geotet/model.hpp"
#include "geotet/topology.hpp"

namespace geotet {

class SurfaceIndex {
 public:
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
  explicit SurfaceIndex(const SurfaceComplex& complex);
  ~SurfaceIndex();
  SurfaceIndex(const SurfaceIndex&) = delete;
  SurfaceIndex& operator=(const SurfaceIndex&) = delete;

  // Triangle i of the index is triangle_refs(complex)[i].
  const std::vector<TriangleRef>& triangles() const;

  struct Hit {
    std::size_t triangle;
    Point point;
    double distance;
  };
  // First triangle hit by the ray from `origin` along `direction`, ignoring
  // triangle `skip`; nothing when the ray leaves the model.
  std::optional<Hit> first_hit(const Point& origin, const Point& direction, std::size_t skip = npos) const;
  // Closest point of the surfaces to p.
  Hit closest(const Point& p) const;
  // The corners of triangle i (triangles() order).
  std::array<Point, 3> corners(std::size_t i) const;
  // The subdomain containing p, decided by the side of the first triangle a
  // ray from p hits (and the pairs): 0 outside the model, -1 when undecided
  // (p on a surface, or a triangle with unknown sides).
  int locate(const Point& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace geotet
