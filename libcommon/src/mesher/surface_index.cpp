// SurfaceIndex: the complex's triangles in a TriangleSearch (spatial.hpp),
// with the pairs, for the thickness of the strata (ray lengths), point
// location (which stratum holds a point) and distances to the input surfaces.
#include "surface_index.hpp"

#include <cmath>

#include "geotet/geometry.hpp"
#include "geotet/spatial.hpp"

namespace geotet {

namespace {
std::vector<Triangle> all_triangles(const SurfaceComplex& complex, const std::vector<TriangleRef>& refs) {
  std::vector<Triangle> triangles;
  triangles.reserve(refs.size());
  for (const TriangleRef& r : refs) triangles.push_back(triangle_at(complex, r));
  return triangles;
}
}  // namespace

struct SurfaceIndex::Impl {
  Impl(const SurfaceComplex& c, std::vector<TriangleRef> r)
      : complex(c), refs(std::move(r)), search(c.vertices, all_triangles(c, refs)) {}
  const SurfaceComplex& complex;
  std::vector<TriangleRef> refs;
  TriangleSearch search;
};

SurfaceIndex::SurfaceIndex(const SurfaceComplex& complex)
    : impl_(std::make_unique<Impl>(complex, triangle_refs(complex))) {}

SurfaceIndex::~SurfaceIndex() = default;

const std::vector<TriangleRef>& SurfaceIndex::triangles() const { return impl_->refs; }

std::optional<SurfaceIndex::Hit> SurfaceIndex::first_hit(const Point& origin, const Point& direction,
                                                         std::size_t skip) const {
  if (impl_->search.empty()) return std::nullopt;
  const auto hit = impl_->search.first_hit(origin, origin + direction,
                                           [skip](std::uint32_t i) { return static_cast<std::size_t>(i) == skip; });
  if (!hit) return std::nullopt;
  const double len = norm(direction);
  return Hit{hit->triangle, origin + (hit->distance / len) * direction, hit->distance};
}

SurfaceIndex::Hit SurfaceIndex::closest(const Point& p) const {
  const ClosestTriangle c = impl_->search.closest(p);
  return Hit{c.triangle, c.point, std::sqrt(c.squared_distance)};
}

std::array<Point, 3> SurfaceIndex::corners(std::size_t i) const {
  const Triangle& t = triangle_at(impl_->complex, impl_->refs[i]);
  const auto& v = impl_->complex.vertices;
  return {v[t[0]], v[t[1]], v[t[2]]};
}

int SurfaceIndex::locate(const Point& p) const {
  // Directions away from the axes and from each other, so that rays rarely
  // run along an edge or in a plane of an axis-aligned model.
  static const Point kDirections[] = {{0.5377, 0.8322, 0.1351},   {-0.2946, 0.3319, 0.8961},
                                      {0.7071, -0.4987, -0.5012}, {-0.6145, -0.7093, 0.3453},
                                      {0.1129, -0.2567, -0.9598}, {-0.9123, 0.1717, -0.3717}};
  if (impl_->search.empty()) return 0;
  std::optional<std::uint32_t> fallback;
  for (const Point& d : kDirections) {
    const auto hit = impl_->search.first_hit(p, p + d);
    if (!hit) return 0;  // a ray from inside a closed stratum always meets its boundary
    if (hit->degenerate) {
      if (!fallback) fallback = hit->triangle;
      continue;
    }
    fallback = hit->triangle;
    break;
  }
  const TriangleRef& r = impl_->refs[*fallback];
  const Triangle& t = triangle_at(impl_->complex, r);
  const SidePair& sides = impl_->complex.surfaces[r.surface].parts[r.part].sides;
  const auto& v = impl_->complex.vertices;
  switch (side_of_triangle(v[t[0]], v[t[1]], v[t[2]], p)) {
    case 1: return sides.front;
    case -1: return sides.back;
    default: return -1;
  }
}

}  // namespace geotet
