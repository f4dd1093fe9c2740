// The one door to CGAL 5.5's undocumented parts. Everything the mesher uses
// of Mesh_3 beyond its documented API (make_mesh_3's parameters, the domain
// and criteria classes, the complex's iterators) is named here, once, with
// why; the mesher's other files use these names only. Each entry says what a
// move to a later CGAL would take; docs/DEVELOPING.md ("CGAL's version") sums
// it up. Included by mesh_cgal.cpp and by the tests that pin these uses.
#pragma once

#include <CGAL/version.h>
// CMakeLists.txt refuses other versions at configure time; this is the same
// check for anyone who builds the file another way.
#if CGAL_VERSION_NR < 1050500000 || CGAL_VERSION_NR >= 1050600000
#error "GeoTet's mesher is written against CGAL 5.5.x (Debian 12 has 5.5.1); see docs/DEVELOPING.md"
#endif

// 9. One of Mesh_3's configuration macros, for the sequential refinement
// (--threads 1), set for every translation unit that builds the complex by
// CMake's geotet_cgal_mesh_3 target (it changes classes: one definition):
// CGAL_MESH_3_USE_LAZY_SORTED_REFINEMENT_QUEUE, the parallel refinement's
// queues (sorted, stale entries skipped when taken) instead of double maps
// updated on every change. On one thread the refinement is 1.2 to 1.5 times
// faster where the cells dominate (faulted at cell size 2.2, RING A1 at sizes
// 250), about as fast where the surfaces do, with the same quality
// (bench/bench_one_thread.sh). Not taken: the far sphere of
// CGAL_SEQUENTIAL_MESH_3_ADD_OUTSIDE_POINTS_ON_A_FAR_SPHERE, which broke the
// mesh's invariance under a shift of the model
// (MesherLargeCoordinates.ModelAtUtmCoordinatesGivesTheShiftedMesh). The
// macro is in 5.5's Refine_cells_3.h and Refine_facets_3.h; a move checks that
// it still exists (CgalAdapter.SequentialRefinementAsConfigured fails if not).
#ifndef CGAL_MESH_3_USE_LAZY_SORTED_REFINEMENT_QUEUE
#error "build Mesh_3 code through CMake's geotet_cgal_mesh_3 target (cgal_adapter.hpp, entry 9)"
#endif

#include <CGAL/Mesh_3/C3T3_helpers.h>
#include <CGAL/Mesh_3/Protect_edges_sizing_field.h>
#include <CGAL/Mesh_3/Sliver_perturber.h>
#include <CGAL/Mesh_3/Slivers_exuder.h>
#include <CGAL/Mesh_3/dihedral_angle_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/perturb_mesh_3.h>

#include <atomic>
#include <cstddef>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

namespace geotet::detail::cgal_adapter {

// 1. The protection of the feature curves, built by hand: 5.5's make_mesh_3
// does not pass edge_min_size (5.6's does), so it would not terminate where
// curves nearly touch. The constructor's signature is 5.5's (5.6 added the
// edge_min_size parameter to make_mesh_3 and changed this class's
// arguments): a move drops this for make_mesh_3 with edge_min_size, with
// the phases below run through the documented refine_mesh_3.
template <class C3t3, class Domain, class Size>
using Protection = CGAL::Mesh_3::Protect_edges_sizing_field<C3t3, Domain, Size>;

template <class C3t3, class Domain, class Size>
void protect_curves(C3t3& c3t3, const Domain& domain, const Size& size, double minimal_size, std::size_t max_vertices,
                    CGAL::Mesh_error_code* error, std::atomic<bool>* stop) {
  Protection<C3t3, Domain, Size> protection(c3t3, domain, size, minimal_size, max_vertices, error, stop);
  protection(true);
}

// 2. What make_mesh_3 does after the protection when the balls alone give
// no 3D triangulation or no restricted facet: the complex's facets
// recomputed (C3T3_helpers::update_restricted_facets), then initial points
// on the surfaces (internal::init_c3t3 with its default count, -1). Both
// are make_mesh_3's internals in 5.5 and 5.6.
template <class C3t3, class Domain, class Criteria>
void add_initial_points_if_needed(C3t3& c3t3, const Domain& domain, const Criteria& criteria) {
  bool need_more = c3t3.triangulation().dimension() != 3;
  if (!need_more) {
    CGAL::Mesh_3::C3T3_helpers<C3t3, Domain> helper(c3t3, domain);
    helper.update_restricted_facets();
    need_more = c3t3.number_of_facets() == 0;
  }
  if (need_more) CGAL::Mesh_3::internal::init_c3t3(c3t3, domain, criteria, -1);
}

// 3. The vertex limit, the error code and the stop flag of a refinement:
// make_mesh_3's internal options struct, passed to refine_mesh_3 as its
// last argument (5.5's refine_mesh_3 takes it as a named parameter of
// internal type; 5.6 keeps it).
inline CGAL::parameters::internal::Mesh_3_options refinement_guards(std::size_t max_vertices,
                                                                    CGAL::Mesh_error_code* error,
                                                                    std::atomic<bool>* stop) {
  CGAL::parameters::internal::Mesh_3_options options;
  options.maximal_number_of_vertices = max_vertices;
  options.pointer_to_error_code = error;
  options.pointer_to_stop_atomic_boolean = stop;
  return options;
}

// 4. The sequential perturber and exuder as classes, with a visitor, so that
// a step limit can stop them (perturb_mesh_3 and exude_mesh_3 take a time
// limit only, which makes the output depend on the machine; their visitor
// is internal). The criterion and the default perturbations are the ones
// those functions build. After a perturber stopped by its visitor, its cache
// of sliver values is reset by hand (it resets it when it ends normally).
template <class C3t3>
using SliverCriterion = CGAL::Mesh_3::Min_dihedral_angle_criterion<typename C3t3::Triangulation>;
template <class C3t3, class Visitor>
using Exuder = CGAL::Mesh_3::Slivers_exuder<C3t3, SliverCriterion<C3t3>, Visitor>;
template <class C3t3, class Domain, class Visitor>
using Perturber = CGAL::Mesh_3::Sliver_perturber<C3t3, Domain, SliverCriterion<C3t3>, Visitor>;

template <class Perturber, class C3t3, class Domain>
void add_default_perturbations(Perturber& perturber, C3t3& c3t3, const Domain& domain,
                               const SliverCriterion<C3t3>& criterion) {
  for (auto* p : CGAL::default_perturbation_vector(c3t3, domain, criterion)) perturber.add_perturbation(p);
}
template <class C3t3, class Domain>
void reset_sliver_cache(C3t3& c3t3, const Domain& domain) {
  CGAL::Mesh_3::C3T3_helpers<C3t3, Domain>(c3t3, domain).reset_cache();
}

// 5. Public but undocumented members of the polyhedral domain, for the
// faster queries of our Domain (cgal_domain.hpp): its input polyhedra after
// detect_features, the bounding tree's box, the patch of a face
// (make_surface_index of an AABB primitive id), and the triangle and patch of
// the first primitive a segment crosses (aabb_tree, Primitive_type's datum).
// And the order of that first: the tree's traversal (AABB_tree::traversal,
// public, documented as internal) is depth first, left child first, and
// any_intersected_primitive returns the first primitive it meets that the
// segment crosses: of the crossed primitives, the one that comes first in
// the order in which a traversal entering every node meets them all. The
// voxel grid numbers the triangles in that order, so its answer is the tree's
// (CgalAdapter.GridOrderIsTheTreesTraversal). In 5.6 these are unchanged; a
// later CGAL may make them private, and the Domain then asks CGAL's own
// functors (slower, the same mesh).
template <class CgalDomain>
const auto& input_polyhedra(const CgalDomain& domain) {
  return domain.polyhedra();
}
template <class CgalDomain>
auto bounding_box(const CgalDomain& domain) {
  return domain.bounding_aabb_tree_ptr()->bbox();
}
template <class CgalDomain, class Polyhedron>
typename CgalDomain::Index patch_of_face(const CgalDomain& domain, const Polyhedron& poly,
                                         typename Polyhedron::Face_index face) {
  return domain.index_from_surface_patch_index(domain.make_surface_index(std::make_pair(face, &poly)));
}
template <class CgalDomain, class Polyhedron>
using PrimitiveId = typename CgalDomain::template Primitive_type<Polyhedron>::type::Id;
template <class CgalDomain, class Polyhedron>
typename CgalDomain::R::Triangle_3 triangle_of(const PrimitiveId<CgalDomain, Polyhedron>& id) {
  return CgalDomain::template Primitive_type<Polyhedron>::datum(id);
}
template <class CgalDomain, class Polyhedron, class Segment>
std::optional<std::pair<typename CgalDomain::R::Triangle_3, typename CgalDomain::Index>> first_crossed_triangle(
    const CgalDomain& domain, const Segment& s) {
  const auto id = domain.aabb_tree().any_intersected_primitive(s);
  if (!id) return std::nullopt;
  return std::make_pair(triangle_of<CgalDomain, Polyhedron>(*id), patch_of_face(domain, *id->second, id->first));
}
// Every primitive of the domain's tree, in its traversal's order.
template <class Tree>
struct EnterEveryNode {
  std::vector<typename Tree::Primitive_id> ids;
  bool go_further() const { return true; }
  void intersection(const int&, const typename Tree::Primitive& p) { ids.push_back(p.id()); }
  template <class Node>
  bool do_intersect(const int&, const Node&) const {
    return true;
  }
};
template <class CgalDomain, class Polyhedron>
std::vector<PrimitiveId<CgalDomain, Polyhedron>> primitives_in_traversal_order(const CgalDomain& domain) {
  EnterEveryNode<std::decay_t<decltype(domain.aabb_tree())>> visitor;
  domain.aabb_tree().traversal(0, visitor);
  return visitor.ids;
}

// 6. The parallel triangulation's vertex count without a lock, for the
// progress line (Concurrent_compact_container::approximate_size, the count
// CGAL's own vertex limit reads while its workers insert).
template <class Triangulation>
std::size_t approximate_vertex_count(const Triangulation& tr) {
  return tr.tds().vertices().approximate_size();
}

// 7. CGAL's rules for protecting balls are constants of 5.5's
// Protect_edges_sizing_field.h (internal::weight_modifier,
// min_intersection_factor, distance_divisor). Our ball layout
// (ball_placement.hpp) holds copies, so that it needs no Mesh_3;
// CgalAdapter.BallRulesAreCgals compares them with these. A move to a CGAL
// that changes them fails that test, and the layout then follows the new
// values (or geo-mesh falls back to CGAL's own placement).
namespace cgal_constants = CGAL::Mesh_3::internal;

}  // namespace geotet::detail::cgal_adapter

#ifdef GEOTET_CGAL_PRIVATE_ACCESS
namespace geotet::detail::cgal_adapter {
// 8. Tests only (test_ball_placement_cgal.cpp): CGAL's repair of protecting
// balls, refine_balls, and its set of vertices to check are private members
// of Protect_edges_sizing_field. The explicit instantiation of a template may
// name private members ([temp.spec] in C++17: access is not checked there);
// these tags hand them out. The tests run refine_balls on our finished
// layout and require that it change no ball. Production code never reaches
// them: a layout that breaks a rule goes to CGAL's own placement instead.
template <class Tag, typename Tag::type Member>
struct ExposeMember {
  friend typename Tag::type exposed(Tag) { return Member; }
};
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-template-friend"
template <class Protect>
struct RefineBallsOf {
  using type = void (Protect::*)();
  friend type exposed(RefineBallsOf);
};
template <class Protect, class VertexSet>
struct UncheckedVerticesOf {
  using type = VertexSet Protect::*;
  friend type exposed(UncheckedVerticesOf);
};
#pragma GCC diagnostic pop
}  // namespace geotet::detail::cgal_adapter

// At namespace scope of the test, once per protection type.
#define GEOTET_EXPOSE_REFINE_BALLS(Protect, VertexSet)                                                             \
  template struct geotet::detail::cgal_adapter::ExposeMember<geotet::detail::cgal_adapter::RefineBallsOf<Protect>, \
                                                             &Protect::refine_balls>;                              \
  template struct geotet::detail::cgal_adapter::ExposeMember<                                                      \
      geotet::detail::cgal_adapter::UncheckedVerticesOf<Protect, VertexSet>, &Protect::unchecked_vertices_>;
#endif  // GEOTET_CGAL_PRIVATE_ACCESS
