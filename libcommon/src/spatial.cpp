#include "geotet/spatial.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include <cmath>
#include <limits>

#include "epick.hpp"
#include "geotet/geometry.hpp"
#include "search_kernel.hpp"

namespace geotet {

namespace {
using Triangle3 = Kernel::Triangle_3;

using Iterator = std::vector<Triangle3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<SearchKernel, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<SearchKernel, Primitive>>;

}  // namespace

struct TriangleSearch::Impl {
  std::vector<Triangle3> triangles;     // the non-degenerate ones
  std::vector<std::uint32_t> original;  // their index in the caller's list
  std::vector<Triangle> indices;
  const std::vector<Point>* vertices;
  Tree tree;
};

TriangleSearch::TriangleSearch(const std::vector<Point>& vertices, const std::vector<Triangle>& triangles)
    : impl_(std::make_unique<Impl>()) {
  impl_->vertices = &vertices;
  impl_->indices = triangles;
  impl_->triangles.reserve(triangles.size());
  // Degenerate triangles break the tree's distance queries; they are left out
  // (the validator reports them).
  for (std::uint32_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    Triangle3 tri(to_cgal(vertices[t[0]]), to_cgal(vertices[t[1]]), to_cgal(vertices[t[2]]));
    if (tri.is_degenerate()) continue;
    impl_->triangles.push_back(tri);
    impl_->original.push_back(i);
  }
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
  if (!impl_->triangles.empty()) impl_->tree.accelerate_distance_queries();
}

TriangleSearch::~TriangleSearch() = default;

bool TriangleSearch::empty() const { return impl_->triangles.empty(); }

ClosestTriangle TriangleSearch::closest(const Point& query) const {
  const auto result = impl_->tree.closest_point_and_primitive(to_cgal(query));
  const std::uint32_t index = impl_->original[static_cast<std::size_t>(result.second - impl_->triangles.begin())];
  const Point p{result.first.x(), result.first.y(), result.first.z()};
  const Point d = p - query;
  return {index, p, dot(d, d)};
}

std::optional<RayHit> TriangleSearch::first_hit(const Point& origin, const Point& through,
                                                const std::function<bool(std::uint32_t)>& skip) const {
  const Kernel::Ray_3 ray(to_cgal(origin), to_cgal(through));
  std::vector<Primitive::Id> hits;
  impl_->tree.all_intersected_primitives(ray, std::back_inserter(hits));
  Point dir = through - origin;
  const double len = norm(dir);
  if (len == 0) return std::nullopt;
  dir = (1.0 / len) * dir;
  std::optional<RayHit> best;
  double second = std::numeric_limits<double>::infinity();
  const auto& V = *impl_->vertices;
  for (const auto& id : hits) {
    const std::uint32_t index = impl_->original[static_cast<std::size_t>(id - impl_->triangles.begin())];
    if (skip && skip(index)) continue;
    const Triangle& t = impl_->indices[index];
    const Point &a = V[t[0]], &b = V[t[1]], &c = V[t[2]];
    // Moeller-Trumbore in double: distance and barycentrics for the
    // degeneracy flag; the hit itself was decided exactly by the tree.
    const Point e1 = b - a, e2 = c - a, p = cross(dir, e2);
    const double det = dot(e1, p);
    const double scale = norm(e1) * norm(e2);
    bool degenerate = std::abs(det) <= 1e-12 * scale;  // ray in the triangle's plane
    double distance = 0;
    if (!degenerate) {
      const Point s = origin - a, q = cross(s, e1);
      const double u = dot(s, p) / det, v = dot(dir, q) / det;
      distance = dot(e2, q) / det;
      const double tol = 1e-9;
      degenerate = u < tol || v < tol || u + v > 1 - tol;
    }
    if (!best || distance < best->distance) {
      if (best) second = best->distance;
      best = RayHit{index, distance, degenerate};
    } else {
      second = std::min(second, distance);
    }
  }
  if (best && second - best->distance <= 1e-9 * (best->distance + len)) best->degenerate = true;
  return best;
}

int side_of_triangle(const Point& a, const Point& b, const Point& c, const Point& q) {
  const auto o = CGAL::orientation(to_cgal(a), to_cgal(b), to_cgal(c), to_cgal(q));
  return o == CGAL::POSITIVE ? 1 : o == CGAL::NEGATIVE ? -1 : 0;
}

}  // namespace geotet
