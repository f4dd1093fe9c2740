#include "geotet/spatial.hpp"

#include <CGAL/AABB_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include <boost/iterator/counting_iterator.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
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

// The rays' tree where long triangles were cut: a primitive per piece, with
// the piece's box (widened a little, so that the boxes cover the triangle
// although the cut points are rounded) and the whole triangle as its datum,
// so that every hit is decided on the whole triangle, exactly.
struct WholeTriangleMap {
  using key_type = std::uint32_t;
  using value_type = Triangle3;
  using reference = const Triangle3&;
  using category = boost::readable_property_map_tag;
  const std::vector<Triangle3>* triangles;
  const std::vector<std::uint32_t>* piece_of;
  friend reference get(const WholeTriangleMap& m, key_type piece) { return (*m.triangles)[(*m.piece_of)[piece]]; }
};
struct PieceCentreMap {
  using key_type = std::uint32_t;
  using value_type = Kernel::Point_3;
  using reference = const Kernel::Point_3&;
  using category = boost::readable_property_map_tag;
  const std::vector<Kernel::Point_3>* centres;
  friend reference get(const PieceCentreMap& m, key_type piece) { return (*m.centres)[piece]; }
};
struct PieceBoxMap {
  using key_type = std::uint32_t;
  using value_type = CGAL::Bbox_3;
  using reference = const CGAL::Bbox_3&;
  using category = boost::readable_property_map_tag;
  const std::vector<CGAL::Bbox_3>* boxes = nullptr;
  friend reference get(const PieceBoxMap& m, key_type piece) { return (*m.boxes)[piece]; }
};
using PiecePrimitive =
    CGAL::AABB_primitive<std::uint32_t, WholeTriangleMap, PieceCentreMap, CGAL::Tag_true, CGAL::Tag_false>;
using PieceTraits = CGAL::AABB_traits<SearchKernel, PiecePrimitive, PieceBoxMap>;
using PieceRayTree = CGAL::AABB_tree<PieceTraits>;

}  // namespace

constexpr std::uint32_t kLeftOut = ~0u;
// Closest-point queries run on a copy of the triangles with the long ones cut
// into pieces no longer than this many times the median longest edge (or a
// hundredth of the model's diagonal, if larger). A modeller's surfaces have
// triangles spanning half the model (RING A5: 1 percent over half its
// diagonal), whose boxes hold every point near them: a query on a surface
// tested about 540 boxes there. The pieces cover their triangle exactly, so
// the distances stay the same up to rounding. Rays go through the pieces'
// boxes to the whole triangles (PieceRayTree): a piece's edge inside a
// triangle would count as a hit on an edge, and a rounded cut point could
// leave a gap.
constexpr double kPieceOfMedian = 2;
constexpr double kPieceOfDiagonal = 0.01;

struct TriangleSearch::Impl {
  std::vector<Triangle3> triangles;     // the non-degenerate ones
  std::vector<std::uint32_t> original;  // their index in the caller's list
  std::vector<std::uint32_t> kept;      // by the caller's index: the index in `triangles`, or kLeftOut
  std::vector<Triangle> indices;
  const std::vector<Point>* vertices;
  Tree tree;  // the whole triangles, when none was cut
  // The pieces for closest points, with their triangle's index in `triangles`
  // (empty when no triangle was cut: `tree` serves), and each triangle's first piece.
  std::vector<Triangle3> pieces;
  std::vector<std::uint32_t> piece_of;
  std::vector<std::uint32_t> first_piece;
  Tree piece_tree;
  std::vector<Kernel::Point_3> piece_centres;
  std::vector<CGAL::Bbox_3> piece_boxes;
  std::unique_ptr<PieceRayTree> ray_tree;  // null when no triangle was cut: `tree` serves

  void cut_long_triangles() {
    if (triangles.empty()) return;
    std::vector<double> longest(triangles.size());
    CGAL::Bbox_3 box;
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      const Triangle3& t = triangles[i];
      longest[i] = std::max(
          {CGAL::squared_distance(t[0], t[1]), CGAL::squared_distance(t[1], t[2]), CGAL::squared_distance(t[2], t[0])});
      box += t.bbox();
    }
    std::vector<double> sorted = longest;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                      CGAL::square(box.zmax() - box.zmin()));
    const double bound = std::max(kPieceOfMedian * std::sqrt(sorted[sorted.size() / 2]), kPieceOfDiagonal * diagonal);
    const double squared_bound = bound * bound;
    if (*std::max_element(longest.begin(), longest.end()) <= squared_bound) return;
    first_piece.resize(triangles.size() + 1);
    std::vector<Triangle3> stack;
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      first_piece[i] = static_cast<std::uint32_t>(pieces.size());
      stack.assign(1, triangles[i]);
      while (!stack.empty()) {
        const Triangle3 t = stack.back();
        stack.pop_back();
        // Halve the longest edge, (a, b), at its midpoint.
        int a = 0;
        double most = 0;
        for (int k = 0; k < 3; ++k) {
          const double d = CGAL::squared_distance(t[k], t[(k + 1) % 3]);
          if (d > most) most = d, a = k;
        }
        if (most <= squared_bound) {
          if (!t.is_degenerate()) pieces.push_back(t), piece_of.push_back(static_cast<std::uint32_t>(i));
          continue;
        }
        const Kernel::Point_3 &pa = t[a], &pb = t[(a + 1) % 3], &pc = t[(a + 2) % 3];
        const Kernel::Point_3 m = CGAL::midpoint(pa, pb);
        stack.emplace_back(pa, m, pc);
        stack.emplace_back(m, pb, pc);
      }
    }
    first_piece.back() = static_cast<std::uint32_t>(pieces.size());
    piece_tree.insert(pieces.begin(), pieces.end());
    piece_tree.build();
    piece_tree.accelerate_distance_queries();
    // Widened by far more than the rounding of a cut point (half an ulp of
    // the coordinates) and of the piece's own size.
    const double scale = std::max({std::abs(box.xmin()), std::abs(box.xmax()), std::abs(box.ymin()),
                                   std::abs(box.ymax()), std::abs(box.zmin()), std::abs(box.zmax()), diagonal});
    piece_centres.reserve(pieces.size());
    piece_boxes.reserve(pieces.size());
    for (const Triangle3& t : pieces) {
      piece_centres.push_back(CGAL::centroid(t[0], t[1], t[2]));
      const CGAL::Bbox_3 b = t.bbox();
      const double widen = 1e-12 * scale;
      piece_boxes.emplace_back(b.xmin() - widen, b.ymin() - widen, b.zmin() - widen, b.xmax() + widen, b.ymax() + widen,
                               b.zmax() + widen);
    }
    ray_tree = std::make_unique<PieceRayTree>(PieceTraits(PieceBoxMap{&piece_boxes}));
    ray_tree->insert(boost::counting_iterator<std::uint32_t>(0),
                     boost::counting_iterator<std::uint32_t>(static_cast<std::uint32_t>(pieces.size())),
                     WholeTriangleMap{&triangles, &piece_of}, PieceCentreMap{&piece_centres});
    ray_tree->build();
  }
};

TriangleSearch::TriangleSearch(const std::vector<Point>& vertices, const std::vector<Triangle>& triangles)
    : impl_(std::make_unique<Impl>()) {
  impl_->vertices = &vertices;
  impl_->indices = triangles;
  impl_->triangles.reserve(triangles.size());
  impl_->kept.assign(triangles.size(), kLeftOut);
  // Degenerate triangles break the tree's distance queries; they are left out
  // (the validator reports them).
  for (std::uint32_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    Triangle3 tri(to_cgal(vertices[t[0]]), to_cgal(vertices[t[1]]), to_cgal(vertices[t[2]]));
    if (tri.is_degenerate()) continue;
    impl_->kept[i] = static_cast<std::uint32_t>(impl_->triangles.size());
    impl_->triangles.push_back(tri);
    impl_->original.push_back(i);
  }
  impl_->cut_long_triangles();
  if (impl_->pieces.empty() && !impl_->triangles.empty()) {  // else the pieces' trees serve both queries
    impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
    impl_->tree.build();
    impl_->tree.accelerate_distance_queries();
  }
}

TriangleSearch::~TriangleSearch() = default;

bool TriangleSearch::empty() const { return impl_->triangles.empty(); }

ClosestTriangle TriangleSearch::closest(const Point& query) const {
  if (impl_->pieces.empty()) return found(query, impl_->tree.closest_point_and_primitive(to_cgal(query)));
  return found(query, impl_->piece_tree.closest_point_and_primitive(to_cgal(query)));
}

ClosestTriangle TriangleSearch::closest(const Point& query, const ClosestTriangle& hint) const {
  const std::uint32_t kept = hint.triangle < impl_->kept.size() ? impl_->kept[hint.triangle] : kLeftOut;
  if (kept == kLeftOut) return closest(query);
  // The hint lies on its triangle, and so within the distance to the
  // query of every piece's answer: any piece of it starts the search.
  const bool cut = !impl_->pieces.empty();
  const Tree::Point_and_primitive_id start(
      to_cgal(hint.point), cut ? impl_->pieces.begin() + impl_->first_piece[kept] : impl_->triangles.begin() + kept);
  return found(query, (cut ? impl_->piece_tree : impl_->tree).closest_point_and_primitive(to_cgal(query), start));
}

template <class Result>
ClosestTriangle TriangleSearch::found(const Point& query, const Result& result) const {
  std::size_t kept = 0;
  if (impl_->pieces.empty())
    kept = static_cast<std::size_t>(result.second - impl_->triangles.begin());
  else
    kept = impl_->piece_of[static_cast<std::size_t>(result.second - impl_->pieces.begin())];
  const std::uint32_t index = impl_->original[kept];
  const Point p{result.first.x(), result.first.y(), result.first.z()};
  const Point d = p - query;
  return {index, p, dot(d, d)};
}

std::optional<RayHit> TriangleSearch::first_hit(const Point& origin, const Point& through,
                                                const std::function<bool(std::uint32_t)>& skip) const {
  const Kernel::Ray_3 ray(to_cgal(origin), to_cgal(through));
  std::vector<std::uint32_t> hits;  // indices in `triangles`
  if (impl_->ray_tree) {
    impl_->ray_tree->all_intersected_primitives(ray, std::back_inserter(hits));
    for (std::uint32_t& h : hits) h = impl_->piece_of[h];
    std::sort(hits.begin(), hits.end());  // a triangle once, however many of its pieces' boxes the ray meets
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
  } else {
    std::vector<Primitive::Id> whole;
    impl_->tree.all_intersected_primitives(ray, std::back_inserter(whole));
    for (const Primitive::Id& id : whole) hits.push_back(static_cast<std::uint32_t>(id - impl_->triangles.begin()));
  }
  Point dir = through - origin;
  const double len = norm(dir);
  if (len == 0) return std::nullopt;
  dir = (1.0 / len) * dir;
  std::optional<RayHit> best;
  double second = std::numeric_limits<double>::infinity();
  const auto& V = *impl_->vertices;
  for (const std::uint32_t kept : hits) {
    const std::uint32_t index = impl_->original[kept];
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
