// CGAL's polyhedral-complex domain for the mesher: the kernel and types, our
// Domain (CGAL's with faster queries), and the domain built from a labelled
// complex. Private to the mesher; included by mesh_cgal.cpp and the tests
// that build CGAL's complex themselves.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_complex_mesh_domain_3.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cgal_adapter.hpp"
#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "sizing.hpp"
#include "voxel_locator.hpp"

namespace geotet::detail {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Surface_mesh<K::Point_3>;
using CgalDomain = CGAL::Polyhedral_complex_mesh_domain_3<K, Polyhedron>;

// CGAL's domain, with its queries answered from a voxel grid (voxel_locator.hpp)
// where it can and from CGAL's AABB trees elsewhere: the subdomain of a point
// (a ray shot through all the triangles, for every new cell of the
// refinement) and the intersection of a facet's dual with the surfaces. The
// mesher's templates call the *_object() functions on this type, so these
// hide the base's. The answers are CGAL's own: the mesh is the same, byte
// for byte, with any grid or none (one thread). Measured
// (bench/results/*-e986ff9.md): the subdomain queries took the refinement of
// RING A1 to 0.33 times the time, A2 0.45, the faulted testdata model 0.76.
class Domain : public CgalDomain {
 public:
  using CgalDomain::CgalDomain;

  struct Is_in_domain {
    const Domain& domain;
    Subdomain operator()(const Point_3& p) const {
      if (domain.locator_) {
        const int s = domain.locator_->voxels.subdomain(p.x(), p.y(), p.z());
        if (s != VoxelLocator::kUnknown) return s == 0 ? Subdomain() : Subdomain(s);
      }
      return domain.CgalDomain::is_in_domain_object()(p);
    }
  };
  Is_in_domain is_in_domain_object() const { return Is_in_domain{*this}; }

  // Where (or whether) the dual of a facet meets a surface: most duals of
  // the refinement's facets are short segments in voxels that meet no
  // triangle, where the AABB tree's traversal would find nothing too. CGAL
  // names these functor types (MD::Construct_intersection), so they are
  // types of this class; its 5.5 refinement calls only construct_intersection,
  // its optimisers both.
  struct Construct_intersection {
    const Domain& domain;
    CgalDomain::Construct_intersection cgal;
    Intersection operator()(const Segment_3& s) const {
      if (domain.segment_is_clear(s)) return Intersection();
      return domain.segment_intersection(s, cgal);
    }
    template <class Query>
    Intersection operator()(const Query& q) const {
      return cgal(q);
    }
  };
  struct Do_intersect_surface {
    const Domain& domain;
    CgalDomain::Do_intersect_surface cgal;
    template <class Query>
    Surface_patch operator()(const Query& q) const {
      if constexpr (std::is_same_v<Query, Segment_3>)
        if (domain.segment_is_clear(q)) return Surface_patch();
      return cgal(q);
    }
  };
  Construct_intersection construct_intersection_object() const {
    return {*this, CgalDomain::construct_intersection_object()};
  }
  Do_intersect_surface do_intersect_surface_object() const {
    return {*this, CgalDomain::do_intersect_surface_object()};
  }

  // The voxel grid (voxel_locator.hpp) and, in its numbering, the input
  // triangles with their patches: the order of CGAL's tree's traversal.
  struct Locator {
    VoxelLocator voxels;
    std::vector<K::Triangle_3> triangles;
    std::vector<Index> patches;
  };

  // After detect_features (which renumbers the patches the rays find). Reads
  // the domain only: it may run while CGAL protects the curves, whose queries
  // go to CGAL's trees until install_locator (CGAL builds its trees lazily,
  // under a lock).
  std::unique_ptr<const Locator> build_locator(std::size_t max_voxels) const {
    std::vector<std::array<geotet::Point, 3>> corners;
    std::vector<K::Triangle_3> triangles;
    std::vector<Index> patches;
    for (const auto& id : cgal_adapter::primitives_in_traversal_order<CgalDomain, Polyhedron>(*this)) {
      const K::Triangle_3 t = cgal_adapter::triangle_of<CgalDomain, Polyhedron>(id);
      std::array<geotet::Point, 3> c;
      for (int i = 0; i < 3; ++i) c[i] = geotet::Point{t[i].x(), t[i].y(), t[i].z()};
      corners.push_back(c);
      triangles.push_back(t);
      patches.push_back(cgal_adapter::patch_of_face(*this, *id.second, id.first));
    }
    const auto box = cgal_adapter::bounding_box<CgalDomain>(*this);
    const auto classify = [this](const geotet::Point& p) {
      const Subdomain s = CgalDomain::is_in_domain_object()(K::Point_3(p[0], p[1], p[2]));
      return s ? static_cast<int>(*s) : 0;
    };
    return std::make_unique<const Locator>(
        Locator{VoxelLocator(corners, geotet::Point{box.xmin(), box.ymin(), box.zmin()},
                             geotet::Point{box.xmax(), box.ymax(), box.zmax()}, max_voxels, classify),
                std::move(triangles), std::move(patches)});
  }
  void install_locator(std::unique_ptr<const Locator> locator) { locator_ = std::move(locator); }

 private:
  bool segment_is_clear(const Segment_3& s) const {
    const auto& a = s.source();
    const auto& b = s.target();
    return locator_ &&
           locator_->voxels.box_is_clear(geotet::Point{a.x(), a.y(), a.z()}, geotet::Point{b.x(), b.y(), b.z()});
  }
  // The triangle CGAL's tree would give for the first one a segment crosses
  // (the first in its traversal's order): from the few triangles of the
  // segment's voxels, in that order, with the tree's exact test (Epick's), or
  // from the tree where the segment is long. On RING A2 with one thread,
  // CGAL's traversal for it was a third of the run.
  std::optional<std::pair<K::Triangle_3, Index>> crossed_triangle(const Segment_3& s) const {
    thread_local std::vector<std::uint32_t> candidates;
    const auto& a = s.source();
    const auto& b = s.target();
    if (locator_ && locator_->voxels.candidates(geotet::Point{a.x(), a.y(), a.z()}, geotet::Point{b.x(), b.y(), b.z()},
                                                candidates)) {
      for (std::uint32_t t : candidates)
        if (CGAL::do_intersect(s, locator_->triangles[t]))
          return std::make_pair(locator_->triangles[t], locator_->patches[t]);
      return std::nullopt;
    }
    return cgal_adapter::first_crossed_triangle<CgalDomain, Polyhedron>(*this, s);
  }
  // The point where a segment meets a surface: the same triangle as CGAL's
  // (crossed_triangle), the point on it in doubles (segment_plane_point). CGAL's robust construction computes it in
  // intervals and falls back to exact rationals (GMP) where a coordinate of
  // the result is near zero, which is every point on a model side at x, y or
  // z = 0: measured on the faulted testdata model with two threads, GMP took
  // a tenth of the run. Where the doubles cannot be trusted, CGAL's.
  Intersection segment_intersection(const Segment_3& s, const CgalDomain::Construct_intersection& cgal) const {
    const auto crossed = crossed_triangle(s);
    if (!crossed) return Intersection();
    const K::Triangle_3& t = crossed->first;
    const auto ours = [](const K::Point_3& p) { return geotet::Point{p.x(), p.y(), p.z()}; };
    const std::optional<geotet::Point> p =
        segment_plane_point(ours(s.source()), ours(s.target()), ours(t[0]), ours(t[1]), ours(t[2]));
    if (!p) return cgal(s);
    return Intersection(K::Point_3((*p)[0], (*p)[1], (*p)[2]), crossed->second, 2);
  }

  std::unique_ptr<const Locator> locator_;
};
using Index = Domain::Index;
// With int subdomain, patch, curve and corner indices, CGAL's Index is a plain
// int and the dimension passed to the sizing functors tells what it indexes.
static_assert(std::is_same_v<Index, int>, "CGAL's Index is expected to be int for a polyhedral complex");

// The triangulation and complex of a run, sequential or parallel.
template <class Tag>
using TriangulationOf = typename CGAL::Mesh_triangulation_3<Domain, CGAL::Default, Tag>::type;
template <class Tag>
using C3t3Of = CGAL::Mesh_complex_3_in_triangulation_3<TriangulationOf<Tag>, Domain::Corner_index, Domain::Curve_index>;

// A round offset that brings far-away coordinates (UTM-like) near the origin;
// zero for models already near it. Equal inputs stay equal, and a model moved
// by a round shift (a multiple of the unit below) gives CGAL the same numbers
// as the model at the origin, so the same mesh, shifted.
inline Point round_offset(const SurfaceComplex& complex) {
  Point lo = complex.vertices.front(), hi = lo;
  for (const Point& p : complex.vertices)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double diagonal = distance(lo, hi);
  const double unit = std::pow(10.0, std::floor(std::log10(diagonal)));
  Point offset{0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const double centre = (lo[k] + hi[k]) / 2;
    if (std::abs(centre) > diagonal) offset[k] = std::floor(lo[k] / unit) * unit;
  }
  return offset;
}

// Voxels of the grid that answers CGAL's queries (voxel_locator.hpp): 500 per
// input triangle, between 1 and 8 million (2 to 16 MB of labels, plus the
// near voxels' triangle lists: 13 MB on RING A2). The AABB tree's queries cost more with more triangles, and so does a
// coarse grid's miss: measured in single runs on RING A2 (16k triangles), 8
// million voxels took its refinement from 32 to 8.5 s and 1 million to 15 s;
// on the faulted testdata model (3k triangles) 1 and 8 million gave the same
// 3.4 s.
// GEOTET_VOXELS=N sets the count (0: no grid), for benchmarks.
inline std::size_t voxel_budget(const SurfaceComplex& complex) {
  if (const char* env = std::getenv("GEOTET_VOXELS")) return std::strtoull(env, nullptr, 10);
  std::size_t triangles = 0;
  for (const Surface& s : complex.surfaces)
    for (const Part& p : s.parts) triangles += p.triangles.size();
  return std::clamp<std::size_t>(500 * triangles, 1000000, 8000000);
}

inline Polyhedron build_patch(const SurfaceComplex& complex, const PatchSource& source, const Point& offset) {
  const Surface& surface = complex.surfaces[source.surface];
  const Part& part = surface.parts[source.part];
  Polyhedron mesh;
  std::unordered_map<std::uint32_t, Polyhedron::Vertex_index> local;
  auto vertex = [&](std::uint32_t v) {
    auto [it, inserted] = local.emplace(v, Polyhedron::Vertex_index());
    if (inserted) {
      const Point p = complex.vertices[v] - offset;
      it->second = mesh.add_vertex(K::Point_3(p[0], p[1], p[2]));
    }
    return it->second;
  };
  for (std::size_t i = 0; i < part.triangles.size(); ++i) {
    const Triangle& t = part.triangles[i];
    if (mesh.add_face(vertex(t[0]), vertex(t[1]), vertex(t[2])) == Polyhedron::null_face()) {
      const Point& p = complex.vertices[t[0]];
      throw RejectedError("surface '" + surface.name + "'",
                          "part " + std::to_string(source.part + 1) + ", triangle " + std::to_string(i + 1) +
                              " near (" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " +
                              std::to_string(p[2]) +
                              "): the part is not an oriented manifold there (an edge with more than two "
                              "triangles, a vertex where sheets touch, or a flipped triangle); split or repair it "
                              "(geo-validate, geo-orient)");
    }
  }
  return mesh;
}

// The domain of the complex's patches (coordinates minus `offset`), its
// features detected (which renumbers the patches), and for each of CGAL's
// patch ids the patch (patch_sources order) it comes from (SurfaceIndex::npos:
// none).
struct BuiltDomain {
  std::unique_ptr<Domain> domain;
  std::vector<std::size_t> patch_of_cgal;
};
inline BuiltDomain build_domain(const SurfaceComplex& complex, const std::vector<PatchSource>& patches,
                                const Point& offset, double feature_angle, CGAL::Random* random) {
  std::vector<Polyhedron> polyhedra;
  std::vector<std::pair<int, int>> pairs;
  polyhedra.reserve(patches.size());
  for (const PatchSource& source : patches) {
    polyhedra.push_back(build_patch(complex, source, offset));
    // CGAL wants (behind the normal, in front of it) = (back, front), facts.md.
    const SidePair& sides = complex.surfaces[source.surface].parts[source.part].sides;
    pairs.emplace_back(sides.back, sides.front);
  }
  BuiltDomain built;
  built.domain = std::make_unique<Domain>(polyhedra.begin(), polyhedra.end(), pairs.begin(), pairs.end(), random);
  polyhedra.clear();
  built.domain->detect_features(feature_angle);  // also protects borders; renumbers patches
  // CGAL patch id -> our patch (detect_features split patches at sharp edges).
  const auto& domain_polyhedra = cgal_adapter::input_polyhedra<CgalDomain>(*built.domain);
  for (std::size_t p = 0; p < domain_polyhedra.size(); ++p) {
    const Polyhedron& poly = domain_polyhedra[p];
    const auto ids = get(CGAL::face_patch_id_t<Domain::Surface_patch_index>(), poly);
    for (auto f : faces(poly)) {
      const auto pid = static_cast<std::size_t>(get(ids, f));
      if (pid >= built.patch_of_cgal.size()) built.patch_of_cgal.resize(pid + 1, SurfaceIndex::npos);
      built.patch_of_cgal[pid] = p;
    }
  }
  return built;
}

}  // namespace geotet::detail
