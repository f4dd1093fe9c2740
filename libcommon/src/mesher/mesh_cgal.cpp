// The one translation unit that includes CGAL's Mesh_3 headers (they take long
// to compile): the polyhedral-complex domain, the sizing functors, the phases
// of make_mesh_3 run one by one (protection with a floor on ball sizes,
// refinement, each optimiser), and the conversion of the result to a TetMesh.

// The parallel mesher with --max-vertices needs this (CGAL's assertion says so).
#define CGAL_CONCURRENT_COMPACT_CONTAINER_APPROXIMATE_SIZE 1
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_complex_mesh_domain_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/refine_mesh_3.h>
#include <CGAL/Delaunay_triangulation_3.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <future>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>
#include <type_traits>
#include <unordered_map>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "live_progress.hpp"
#include "mesh_cgal.hpp"
#include "size_field.hpp"
#include "voxel_locator.hpp"

namespace geotet::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Surface_mesh<K::Point_3>;
using CgalDomain = CGAL::Polyhedral_complex_mesh_domain_3<K, Polyhedron>;

// CGAL's domain, with its queries answered from a voxel grid away from the
// surfaces (voxel_locator.hpp) and from CGAL's AABB trees near them: the
// subdomain of a point (a ray shot through all the triangles, for every new
// cell of the refinement) and the intersection of a facet's dual with the
// surfaces. The mesher's templates call the *_object() functions on this
// type, so these hide the base's. The answers are CGAL's own: the mesh is
// the same, byte for byte (one thread); measured (bench/results/*-s4.md):
// the refinement of RING A1 in 0.33 times the time, A2 0.45, the faulted
// testdata model 0.76.
class Domain : public CgalDomain {
 public:
  using CgalDomain::CgalDomain;

  struct Is_in_domain {
    const Domain& domain;
    Subdomain operator()(const Point_3& p) const {
      if (domain.locator_) {
        const int s = domain.locator_->subdomain(p.x(), p.y(), p.z());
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

  // After detect_features (which renumbers the patches the rays find). Reads
  // the domain only: it may run while CGAL protects the curves, whose queries
  // go to CGAL's trees until install_locator (CGAL builds its trees lazily,
  // under a lock).
  std::unique_ptr<const VoxelLocator> build_locator(std::size_t max_voxels) const {
    std::vector<std::array<geotet::Point, 3>> triangles;
    for (const Polyhedron& poly : polyhedra())
      for (auto f : faces(poly)) {
        std::array<geotet::Point, 3> t;
        int i = 0;
        for (auto v : vertices_around_face(halfedge(f, poly), poly)) {
          const K::Point_3& p = poly.point(v);
          if (i < 3) t[i] = geotet::Point{p.x(), p.y(), p.z()};
          ++i;
        }
        if (i == 3) triangles.push_back(t);
      }
    const auto box = bounding_aabb_tree_ptr()->bbox();
    const auto classify = [this](const geotet::Point& p) {
      const Subdomain s = CgalDomain::is_in_domain_object()(K::Point_3(p[0], p[1], p[2]));
      return s ? static_cast<int>(*s) : 0;
    };
    return std::make_unique<VoxelLocator>(triangles, geotet::Point{box.xmin(), box.ymin(), box.zmin()},
                                          geotet::Point{box.xmax(), box.ymax(), box.zmax()}, max_voxels, classify);
  }
  void install_locator(std::unique_ptr<const VoxelLocator> locator) { locator_ = std::move(locator); }

 private:
  bool segment_is_clear(const Segment_3& s) const {
    const auto& a = s.source();
    const auto& b = s.target();
    return locator_ &&
           locator_->box_is_clear(geotet::Point{a.x(), a.y(), a.z()}, geotet::Point{b.x(), b.y(), b.z()});
  }
  // The point where a segment meets a surface: the same triangle as CGAL's
  // (the tree's traversal stops at the first triangle the exact predicate
  // says the segment meets, in both), the point on it in doubles
  // (segment_plane_point). CGAL's robust construction computes it in
  // intervals and falls back to exact rationals (GMP) where a coordinate of
  // the result is near zero, which is every point on a model side at x, y or
  // z = 0: measured on the faulted testdata model with two threads, GMP took
  // a tenth of the run. Where the doubles cannot be trusted, CGAL's.
  Intersection segment_intersection(const Segment_3& s, const CgalDomain::Construct_intersection& cgal) const {
    const auto id = aabb_tree().any_intersected_primitive(s);
    if (!id) return Intersection();
    const K::Triangle_3 t = Primitive_type<Polyhedron>::datum(*id);
    const auto ours = [](const K::Point_3& p) { return geotet::Point{p.x(), p.y(), p.z()}; };
    const std::optional<geotet::Point> p =
        segment_plane_point(ours(s.source()), ours(s.target()), ours(t[0]), ours(t[1]), ours(t[2]));
    if (!p) return cgal(s);
    return Intersection(K::Point_3((*p)[0], (*p)[1], (*p)[2]),
                        index_from_surface_patch_index(make_surface_index(*id)), 2);
  }

  std::unique_ptr<const VoxelLocator> locator_;
};
using Index = Domain::Index;
// With int subdomain, patch, curve and corner indices, CGAL's Index is a plain
// int and the dimension passed to the sizing functors tells what it indexes.
static_assert(std::is_same_v<Index, int>, "CGAL's Index is expected to be int for a polyhedral complex");

constexpr std::size_t kMinOptimiserSteps = 20000;
constexpr std::size_t kExudeStepsPerQueued = 4;
constexpr std::size_t kPerturbStepsPerVertex = 4;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The sizes by CGAL index (patch ids are CGAL's, after detect_features).
struct SizeTables {
  std::vector<double> cell;            // by subdomain id
  std::vector<double> facet_size;      // by CGAL patch id
  std::vector<double> facet_distance;  // by CGAL patch id
  std::vector<double> curve;           // by curve id
  std::map<int, double> corner;        // by corner id
  double fallback = 1;                 // the smallest size, for indices not in the tables

  static double lookup(const std::vector<double>& table, int i, double fallback) {
    return i >= 0 && static_cast<std::size_t>(i) < table.size() && table[i] > 0 ? table[i] : fallback;
  }
};

// With --grade: the cell size follows the surface mesh. The surfaces are
// refined first (cells unbounded); then each surface triangle seeds a size
// field (size_field.hpp) with the circumradius of a regular tetrahedron on
// its mean edge, grown at `rate` away from it, and the cells are refined
// within the smaller of that and their stratum's size. Today's surface
// triangles, not the facet size asked for: on curved surfaces the facet
// distance makes them smaller, and cells the stratum's size beside them are
// where the bulk's quality was lost (RING A1 with default sizes: three
// quarters of the tetrahedra had all four vertices on surfaces).
struct Grading {
  double rate = 0;
  std::unique_ptr<SizeField> field;  // set between the two refinements
};

// Publishes the triangulation's counts for the progress ticker every 1024th
// size query, from the thread that asks: with one thread the mesher's own
// (a triangulation is not to be read from another thread while it grows),
// with several CGAL's workers, through the atomic counts CGAL's own vertex
// limit reads there. No counts: nothing to do (stderr is not a terminal).
struct LiveSampler {
  LiveCounts* counts = nullptr;
  std::function<void(LiveCounts&)> sample;
  void tick() const {
    thread_local unsigned calls = 0;
    if (counts && (++calls & 1023) == 0) sample(*counts);
  }
};

struct CellSize {
  const SizeTables* t;
  const Grading* grading;
  const LiveSampler* live;
  double operator()(const K::Point_3& p, int, const Index& index) const {
    live->tick();
    const double size = SizeTables::lookup(t->cell, index, t->fallback);
    return grading->field ? std::min(size, grading->field->at(Point{p.x(), p.y(), p.z()})) : size;
  }
};
struct FacetSize {
  const SizeTables* t;
  const LiveSampler* live;
  double operator()(const K::Point_3&, int, const Index& index) const {
    live->tick();
    return SizeTables::lookup(t->facet_size, index, t->fallback);
  }
};
struct FacetDistance {
  const SizeTables* t;
  double operator()(const K::Point_3&, int, const Index& index) const {
    return SizeTables::lookup(t->facet_distance, index, t->fallback);
  }
};
struct EdgeSize {
  const SizeTables* t;
  double operator()(const K::Point_3&, int dim, const Index& index) const {
    if (dim < 0) dim = -1 - dim;  // CGAL's marker for special balls
    if (dim == 0) {
      const auto it = t->corner.find(index);
      return it != t->corner.end() ? it->second : t->fallback;
    }
    return SizeTables::lookup(t->curve, index, t->fallback);
  }
};

const char* outcome_name(CGAL::Mesh_optimization_return_code code) {
  switch (code) {
    case CGAL::BOUND_REACHED: return "bound reached";
    case CGAL::TIME_LIMIT_REACHED: return "time limit reached";
    case CGAL::CANT_IMPROVE_ANYMORE: return "cannot improve any more";
    case CGAL::CONVERGENCE_REACHED: return "converged";
    case CGAL::MAX_ITERATION_NUMBER_REACHED: return "iteration limit reached";
    case CGAL::ALL_VERTICES_FROZEN: return "all vertices frozen";
    default: break;
  }
  return "unknown error";
}

// A round offset that brings far-away coordinates (UTM-like) near the origin;
// zero for models already near it. Equal inputs stay equal, and a model moved
// by a round shift (a multiple of the unit below) gives CGAL the same numbers
// as the model at the origin, so the same mesh, shifted.
Point round_offset(const SurfaceComplex& complex) {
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

// Voxels of the grid that answers CGAL's queries away from the surfaces
// (voxel_locator.hpp): 500 per input triangle, between 1 and 8 million (2 to
// 16 MB). The AABB tree's queries cost more with more triangles, and so does a
// coarse grid's miss: measured in single runs on RING A2 (16k triangles), 8
// million voxels took its refinement from 32 to 8.5 s and 1 million to 15 s;
// on the faulted testdata model (3k triangles) 1 and 8 million gave the same
// 3.4 s.
// GEOTET_VOXELS=N sets the count (0: no grid), for benchmarks.
std::size_t voxel_budget(const SurfaceComplex& complex) {
  if (const char* env = std::getenv("GEOTET_VOXELS")) return std::strtoull(env, nullptr, 10);
  std::size_t triangles = 0;
  for (const Surface& s : complex.surfaces)
    for (const Part& p : s.parts) triangles += p.triangles.size();
  return std::clamp<std::size_t>(500 * triangles, 1000000, 8000000);
}

Polyhedron build_patch(const SurfaceComplex& complex, const PatchSource& source, const Point& offset) {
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

// Throws MeshStopped when a guard stopped CGAL.
void check_guards(const CgalRun& run, CGAL::Mesh_error_code error, const char* phase) {
  if (error == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED) throw MeshStopped{phase, true};
  if (error == CGAL::CGAL_MESH_3_STOPPED || run.stop.load()) throw MeshStopped{phase, false};
}

// Bounds on the sequential perturber's and exuder's work that, unlike a time
// limit, keep the output the same run after run. Without one, CGAL 5.5's
// exuder can cycle for ever (measured on the faulted testdata model at cell
// size 12) and its perturber ran 270 s after a 9 s refinement (RING A1).
// Their visitors count the steps (one per vertex or tetrahedron taken from the
// queue) and stop them by throwing between two steps, when the mesh is
// consistent; the parallel versions call no visitor.
struct StepLimitReached {};
struct StepCounter {
  std::size_t steps = 0;
  std::size_t first_queue = 0;
  std::size_t limit = 0;           // 0: per_first_queue times the first queue size
  std::size_t per_first_queue = 0;
  LiveCounts* live = nullptr;  // for the progress ticker; may be null
  void step(std::size_t queue) {
    if (steps++ == 0) {
      first_queue = queue;
      if (limit == 0) limit = std::max(kMinOptimiserSteps, per_first_queue * queue);
    }
    if (live) live->done.store(steps, std::memory_order_relaxed), live->total.store(limit, std::memory_order_relaxed);
    if (steps >= limit) throw StepLimitReached{};
  }
};
template <class C3t3>
struct ExudeVisitor {
  StepCounter* counter;
  void after_cell_pumped(std::size_t queue) { counter->step(queue); }
};
template <class C3t3>
struct PerturbVisitor {
  StepCounter* counter;
  void bound_reached(const double&) {}
  void end_of_perturbation_iteration(std::size_t queue) { counter->step(queue); }
};

// Runs `optimiser` (which calls a visitor holding `counter`); a reached step
// limit is CGAL's MAX_ITERATION_NUMBER_REACHED.
template <class Run>
CGAL::Mesh_optimization_return_code with_step_limit(const char* name, StepCounter& counter, const Run& optimiser,
                                                    const MessageCallback& note) {
  CGAL::Mesh_optimization_return_code code = CGAL::MESH_OPTIMIZATION_UNKNOWN_ERROR;
  try {
    code = optimiser();
  } catch (const StepLimitReached&) {
    code = CGAL::MAX_ITERATION_NUMBER_REACHED;
  }
  if (note)
    note(std::string(name) + ": " + std::to_string(counter.steps) + " steps of at most " +
         std::to_string(counter.limit) + " (first queue " + std::to_string(counter.first_queue) + ")");
  return code;
}

template <class C3t3>
CGAL::Mesh_optimization_return_code exude_sequential(C3t3& c3t3, double time_limit, const OptimiserSettings& settings,
                                                    const MessageCallback& note, LiveCounts* live) {
  using Criterion = CGAL::Mesh_3::Min_dihedral_angle_criterion<typename C3t3::Triangulation>;
  using Exuder = CGAL::Mesh_3::Slivers_exuder<C3t3, Criterion, ExudeVisitor<C3t3>>;
  const Criterion criterion(settings.sliver_bound, c3t3.triangulation());
  Exuder exuder(c3t3, criterion);
  exuder.set_time_limit(time_limit);
  StepCounter counter;
  counter.limit = static_cast<std::size_t>(std::max(0, settings.max_iterations));
  counter.per_first_queue = kExudeStepsPerQueued;
  counter.live = live;
  return with_step_limit("exude", counter, [&] { return exuder(ExudeVisitor<C3t3>{&counter}); }, note);
}

template <class C3t3>
CGAL::Mesh_optimization_return_code perturb_sequential(C3t3& c3t3, const Domain& domain, double time_limit,
                                                      const OptimiserSettings& settings, const MessageCallback& note,
                                                      LiveCounts* live) {
  using Criterion = CGAL::Mesh_3::Min_dihedral_angle_criterion<typename C3t3::Triangulation>;
  using Perturber = CGAL::Mesh_3::Sliver_perturber<C3t3, Domain, Criterion, PerturbVisitor<C3t3>>;
  const Criterion criterion(settings.sliver_bound, c3t3.triangulation());
  Perturber perturber(c3t3, domain, criterion);
  // CGAL's default perturbations, as perturb_mesh_3 adds them.
  for (auto* p : CGAL::default_perturbation_vector(c3t3, domain, criterion)) perturber.add_perturbation(p);
  perturber.set_time_limit(time_limit);
  StepCounter counter;
  counter.live = live;
  counter.limit = settings.max_iterations > 0 ? static_cast<std::size_t>(settings.max_iterations)
                                              : std::max(kMinOptimiserSteps, kPerturbStepsPerVertex *
                                                                                 c3t3.triangulation().number_of_vertices());
  const auto code = with_step_limit("perturb", counter, [&] { return perturber(PerturbVisitor<C3t3>{&counter}); }, note);
  // The perturber clears its cache of sliver values when it ends normally.
  if (code == CGAL::MAX_ITERATION_NUMBER_REACHED) CGAL::Mesh_3::C3T3_helpers<C3t3, Domain>(c3t3, domain).reset_cache();
  return code;
}

template <class C3t3>
void record_phase(MeshResult& result, const C3t3& c3t3, const std::string& name, Clock::time_point start,
                  const CgalRun& run, std::string outcome = {}) {
  MeshPhase phase{name, seconds_since(start), c3t3.triangulation().number_of_vertices(),
                  static_cast<std::size_t>(c3t3.number_of_cells_in_complex()), std::move(outcome)};
  report(run.progress, name, 1.0,
         std::to_string(phase.vertices) + " vertices, " + std::to_string(phase.cells) + " tetrahedra" +
             (phase.outcome.empty() ? "" : ", " + phase.outcome));
  result.phases.push_back(std::move(phase));
}

// Fills result.mesh from the complex: only the vertices used, tetrahedra
// positively oriented, triangles facing the front of their input part.
template <class C3t3>
void to_tet_mesh(const C3t3& c3t3, const CgalRun& run, const std::vector<std::size_t>& patch_of_cgal,
                 const Point& offset, MeshResult& result) {
  using Vertex_handle = typename C3t3::Vertex_handle;
  TetMesh& mesh = result.mesh;
  // Our vertex ids by CGAL's time stamps (unique per vertex, about as many as
  // there are vertices), numbered in the order the cells first use them; a
  // vector, not a hash map: this runs once per corner of every tetrahedron.
  constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
  std::size_t last_stamp = 0;
  for (auto v : c3t3.triangulation().finite_vertex_handles()) last_stamp = std::max(last_stamp, v->time_stamp());
  std::vector<std::uint32_t> ids(last_stamp + 1, kUnset);
  mesh.vertices.reserve(c3t3.triangulation().number_of_vertices());
  mesh.tetrahedra.reserve(c3t3.number_of_cells_in_complex());
  mesh.tetrahedron_refs.reserve(c3t3.number_of_cells_in_complex());
  auto id = [&](Vertex_handle v) {
    std::uint32_t& slot = ids[v->time_stamp()];
    if (slot == kUnset) {
      slot = static_cast<std::uint32_t>(mesh.vertices.size());
      const auto& p = v->point();
      mesh.vertices.push_back(Point{p.x(), p.y(), p.z()} + offset);
      mesh.vertex_refs.push_back(0);
    }
    return slot;
  };
  auto cgal_point = [&](std::uint32_t v) {
    const Point& p = mesh.vertices[v];
    return K::Point_3(p[0], p[1], p[2]);
  };
  // The triangle of facet i of `cell`, facing the front of its input part,
  // and its ref (1-based surface index; 0: a patch of no input surface).
  auto surface_triangle = [&](typename C3t3::Cell_handle cell, int i) -> std::pair<Triangle, int> {
    Triangle tri{id(cell->vertex((i + 1) & 3)), id(cell->vertex((i + 2) & 3)), id(cell->vertex((i + 3) & 3))};
    const int cgal_patch = static_cast<int>(cell->surface_patch_index(i));
    const std::size_t patch = cgal_patch >= 0 && static_cast<std::size_t>(cgal_patch) < patch_of_cgal.size()
                                  ? patch_of_cgal[cgal_patch]
                                  : SurfaceIndex::npos;
    if (patch == SurfaceIndex::npos) return {tri, 0};
    const PatchSource& source = run.patches[patch];
    const SidePair& sides = run.complex.surfaces[source.surface].parts[source.part].sides;
    const Point& pa = mesh.vertices[tri[0]];
    const Point normal = area_normal(pa, mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
    bool flip = false;
    if (sides.front != sides.back) {
      // Which side of the triangle the cell is on, and which stratum it is.
      const auto mirror = cell->neighbor(i);
      const int here = c3t3.is_in_complex(cell) ? static_cast<int>(c3t3.subdomain_index(cell)) : 0;
      const int there = c3t3.is_in_complex(mirror) ? static_cast<int>(c3t3.subdomain_index(mirror)) : 0;
      const auto& q = cell->vertex(i)->point();
      const Point opposite = Point{q.x(), q.y(), q.z()} + offset;
      const bool cell_in_front = dot(normal, opposite - pa) > 0;
      if (here == sides.front || there == sides.back)
        flip = !cell_in_front;
      else if (here == sides.back || there == sides.front)
        flip = cell_in_front;
    } else {
      // One stratum on both sides (a fault tip): face like the nearest input triangle.
      const Point centre = (1.0 / 3) * (pa + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]);
      const SurfaceIndex::Hit near = run.index.closest(centre);
      const TriangleRef& r = run.index.triangles()[near.triangle];
      const Triangle& input = triangle_at(run.complex, r);
      const Point input_normal = area_normal(run.complex.vertices[input[0]], run.complex.vertices[input[1]],
                                             run.complex.vertices[input[2]]);
      flip = dot(normal, input_normal) < 0;
    }
    if (flip) std::swap(tri[1], tri[2]);
    return {tri, static_cast<int>(source.surface) + 1};
  };
  std::size_t unmatched = 0;
  auto add = [&](const std::pair<Triangle, int>& facet) {
    if (facet.second == 0) {
      ++unmatched;
    } else {
      mesh.triangles.push_back(facet.first);
      mesh.triangle_refs.push_back(facet.second);
    }
  };
  // One pass over the cells of the complex, in CGAL's order: the
  // tetrahedron, checked on the coordinates as written, then the surface
  // facets the cell writes: the facet's only cell in the complex, or of two
  // the one made first. A facet of CGAL's complex with no cell in the
  // complex on either side bounds no tetrahedron (seen on the faulted
  // model's side planes, 8-20 of them at 250k tetrahedra with two threads);
  // written, it would be a stray triangle that FLAC3D's face groups cannot
  // take, so it is left out.
  std::size_t surface_facets = 0;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    Tetrahedron t{id(c->vertex(0)), id(c->vertex(1)), id(c->vertex(2)), id(c->vertex(3))};
    if (CGAL::orientation(cgal_point(t[0]), cgal_point(t[1]), cgal_point(t[2]), cgal_point(t[3])) == CGAL::NEGATIVE) {
      std::swap(t[0], t[1]);
      ++result.flipped_tetrahedra;
    }
    mesh.tetrahedra.push_back(t);
    mesh.tetrahedron_refs.push_back(static_cast<int>(c3t3.subdomain_index(c)));
    for (int i = 0; i < 4; ++i) {
      if (!c->is_facet_on_surface(i)) continue;
      const auto mirror = c->neighbor(i);
      if (c3t3.is_in_complex(mirror) && mirror->time_stamp() < c->time_stamp()) continue;
      ++surface_facets;
      add(surface_triangle(c, i));
    }
  }
  if (const std::size_t facets = c3t3.number_of_facets_in_complex(); facets != surface_facets && run.note)
    run.note(std::to_string(facets - surface_facets) +
             " surface triangles of CGAL's complex bound no tetrahedron; left out");
  if (unmatched > 0 && run.note)
    run.note(std::to_string(unmatched) + " boundary triangles had a patch id of no input surface and were left out");
  // Feature edges from each curve vertex's neighbours along its curves, not
  // edges_in_complex: that visits every edge of the triangulation, circling
  // around each, and looks it up in the complex's map (0.25 s of 0.3 s here
  // at 250k tetrahedra). Each edge once, from its end with the smaller id,
  // neighbours in id order: the same order whatever the handles' addresses.
  // Only edges between vertices of the tetrahedra: a curve can run through a
  // pocket no cell of the complex fills (seen on Claudius, where a horizon
  // meets a fault at a small angle), and its vertices would be isolated.
  std::vector<std::pair<Vertex_handle, typename C3t3::Curve_index>> along;
  std::vector<std::pair<std::uint32_t, int>> ends;
  std::size_t edges_off_the_mesh = 0;
  for (auto v : c3t3.triangulation().finite_vertex_handles()) {
    if (v->in_dimension() > 1 || v->in_dimension() < 0) continue;
    along.clear();
    c3t3.adjacent_vertices_in_complex(v, std::back_inserter(along));
    if (along.empty()) continue;
    const std::uint32_t here = ids[v->time_stamp()];
    ends.clear();
    for (const auto& [w, curve] : along) {
      const std::uint32_t there = ids[w->time_stamp()];
      if (here == kUnset || there == kUnset)
        edges_off_the_mesh += v->time_stamp() < w->time_stamp();  // each edge once
      else if (here < there)
        ends.emplace_back(there, static_cast<int>(curve));
    }
    std::sort(ends.begin(), ends.end());
    for (const auto& [there, curve] : ends) {
      mesh.edges.push_back(Edge{here, there});
      mesh.edge_refs.push_back(curve);
    }
  }
  if (edges_off_the_mesh > 0 && run.note)
    run.note(std::to_string(edges_off_the_mesh) + " feature edges with an end on no tetrahedron left out");
  for (const Subdomain& s : run.complex.subdomains)
    if (!s.name.empty()) mesh.subdomain_names[s.id] = s.name;
  for (std::size_t s = 0; s < run.complex.surfaces.size(); ++s)
    mesh.surface_names[static_cast<int>(s) + 1] = run.complex.surfaces[s].name;
}

template <class Tag>
using TriangulationOf = typename CGAL::Mesh_triangulation_3<Domain, CGAL::Default, Tag>::type;
template <class Tag>
using C3t3Of = CGAL::Mesh_complex_3_in_triangulation_3<TriangulationOf<Tag>, Domain::Corner_index, Domain::Curve_index>;
template <class Tag>
using ProtectOf = CGAL::Mesh_3::Protect_edges_sizing_field<C3t3Of<Tag>, Domain, EdgeSize>;
template <class Tag>
using VertexSetOf =
    boost::unordered_set<typename C3t3Of<Tag>::Vertex_handle, CGAL::Hash_handles_with_or_without_timestamps>;

// CGAL keeps refine_balls and its set of vertices to check private. The
// explicit instantiation of a template may name private members ([temp.spec]
// in C++17: access is not checked there), which these tags use to hand them
// out. They are CGAL 5.5's (Debian 12's); with another CGAL, geo-mesh uses
// CGAL's own placement of the balls.
#if CGAL_VERSION_NR >= 1050500000 && CGAL_VERSION_NR < 1050600000
#define GEOTET_OWN_BALL_PLACEMENT 1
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
template struct ExposeMember<RefineBallsOf<ProtectOf<CGAL::Sequential_tag>>,
                             &ProtectOf<CGAL::Sequential_tag>::refine_balls>;
template struct ExposeMember<UncheckedVerticesOf<ProtectOf<CGAL::Sequential_tag>, VertexSetOf<CGAL::Sequential_tag>>,
                             &ProtectOf<CGAL::Sequential_tag>::unchecked_vertices_>;
#ifdef CGAL_LINKED_WITH_TBB
template struct ExposeMember<RefineBallsOf<ProtectOf<CGAL::Parallel_tag>>, &ProtectOf<CGAL::Parallel_tag>::refine_balls>;
template struct ExposeMember<UncheckedVerticesOf<ProtectOf<CGAL::Parallel_tag>, VertexSetOf<CGAL::Parallel_tag>>,
                             &ProtectOf<CGAL::Parallel_tag>::unchecked_vertices_>;
#endif
#endif  // CGAL 5.5

// Where the placement cannot follow CGAL (the caller then runs CGAL's).
struct PlacementFailed {};
// The run's stop flag was set (a time limit), or the balls passed the vertex
// limit: the layout of curves that run close at a tiny floor can take long.
struct PlacementStopped {
  bool max_vertices = false;
};
// Layouts at most; measured, the testdata and RING models settle in 2 to 11.
constexpr int kPlacementRounds = 12;

struct PlacedBall {
  K::Point_3 center;
  double weight;  // squared radius, before CGAL's weight_modifier
  int dimension;  // 0 corner, 1 curve
  Index index;
  int corner = -1;  // the domain's corner index, for corners
  bool special = false;
};

// The protecting balls of the feature curves, placed without CGAL's
// triangulation. CGAL's Protect_edges_sizing_field inserts them one by one,
// each with a locate, a nearest-power-vertex search and a conflict zone in
// the regular triangulation, and where curves run closer than their size it
// repairs them by removing and reinserting vertices: about 90 us a ball, on
// one core while the others wait (0.39 s of the 2.2 s the faulted bench
// model took on two threads, 4,229 balls). Here the balls are laid out
// along each curve from a size field (the curve's edge size, CGAL's corner
// sizes, caps where balls broke CGAL's rules, growing away from them), the
// rules are checked on the whole layout with a grid, the breaking balls
// cap the field where they stand, and the curves are laid out again until
// nothing breaks. The rules are CGAL's: no inserted ball holds another
// centre, balls that are not neighbours on a curve do not meet (a special
// ball at the floor may), neighbours overlap enough. CGAL's refine_balls
// runs on the result only if a rule still breaks after kPlacementRounds
// (tests run it always and require that it change nothing).
class BallPlacement {
 public:
  BallPlacement(const Domain& domain, const EdgeSize& size, double minimal_size, const std::atomic<bool>* stop,
                std::size_t max_balls, LiveCounts* live = nullptr)
      : domain_(domain), size_(size), minimal_size_(minimal_size), stop_(stop), max_balls_(max_balls), live_(live) {}

  // Lays the balls out until CGAL's rules hold or max_rounds; the number
  // of rounds, and whether CGAL's refine_balls would change nothing.
  std::pair<int, bool> place(int max_rounds) {
    find_corners();
    find_curves();
    int round = 1;
    for (;; ++round) {
      layout();
      if (round == max_rounds || !constrain()) break;
    }
    return {round, settled()};
  }

  std::vector<PlacedBall> balls;
  std::vector<std::tuple<std::size_t, std::size_t, Domain::Curve_index>> edges;  // neighbours along a curve

 private:
  struct Corner {
    Domain::Corner_index id;
    K::Point_3 point;
    double size;  // the ball's radius before weight_modifier
  };
  struct Curve {
    Domain::Curve_index id;
    Index index;
    K::Point_3 start;
    int start_corner = -1, end_corner = -1;  // into corners_; -1: a loop's own first ball
    bool loop = false;
    double length = 0;
    double size = 0;        // the edge size asked for
    double first_size = 0;  // a loop's own first ball
    std::vector<std::pair<double, double>> caps;  // (arc length from start, size at most there)
  };

  // Throws PlacementStopped when the run is to stop or `more` balls would pass the limit.
  void check_stop(std::size_t more) const {
    if (stop_ && stop_->load(std::memory_order_relaxed)) throw PlacementStopped{false};
    if (live_) live_->vertices.store(balls.size(), std::memory_order_relaxed);
    if (max_balls_ != 0 && balls.size() + more >= max_balls_) throw PlacementStopped{true};
  }
  static double inserted_radius(double weight) { return std::sqrt(weight * CGAL::Mesh_3::internal::weight_modifier); }
  double query_size(const K::Point_3& p, int dimension, Index index) const {
    const double s = size_(p, dimension, index);
    if (!(s > 0)) throw PlacementFailed();  // CGAL's own placement reports it
    return s;
  }
  // A ball on a curve (slot: into curves_) or at a corner (slot: into corners_).
  std::size_t add(const K::Point_3& p, double weight, int dimension, Index index, int slot, double arc) {
    balls.push_back(PlacedBall{p, weight, dimension, index, dimension == 0 ? corners_[slot].id : -1});
    ball_curve_.push_back(dimension == 0 ? -1 : slot);
    ball_arc_.push_back(arc);
    ball_corner_.push_back(dimension == 0 ? slot : -1);
    return balls.size() - 1;
  }

  void find_corners() {
    std::vector<std::pair<Domain::Corner_index, K::Point_3>> corners;
    domain_.get_corners(std::back_inserter(corners));
    // The nearest other corner bounds a corner's ball to a third of its distance (insert_corners).
    using Dt = CGAL::Delaunay_triangulation_3<K>;
    Dt dt;
    for (const auto& c : corners) dt.insert(c.second);
    for (const auto& [corner, p] : corners) {
      double w = CGAL::square(query_size(p, 0, domain_.index_from_corner_index(corner)));
      Dt::Vertex_handle v;
      if (dt.number_of_vertices() >= 2 && dt.is_vertex(p, v)) {
        std::vector<Dt::Vertex_handle> near;
        dt.finite_adjacent_vertices(v, std::back_inserter(near));
        for (auto u : near) w = std::min(w, CGAL::squared_distance(p, u->point()) / 9);
      }
      corner_at_.emplace(p, static_cast<int>(corners_.size()));
      corners_.push_back(Corner{corner, p, std::sqrt(w)});
    }
  }

  void find_curves() {
    using Feature = std::tuple<Domain::Curve_index, std::pair<K::Point_3, Index>, std::pair<K::Point_3, Index>>;
    std::vector<Feature> features;
    domain_.get_curves(std::back_inserter(features));
    std::set<Domain::Curve_index> seen;
    for (const auto& [id, start, end] : features) {
      if (!seen.insert(id).second) continue;
      Curve c;
      c.id = id;
      c.index = domain_.index_from_curve_index(id);
      c.start = start.first;
      c.loop = domain_.is_loop(id);
      c.length = domain_.curve_length(id);
      c.size = query_size(start.first, 1, c.index);
      const auto corner = [&](const K::Point_3& p) {
        const auto it = corner_at_.find(p);
        return it == corner_at_.end() ? -1 : it->second;
      };
      c.start_corner = corner(start.first);
      c.end_corner = c.loop ? c.start_corner : corner(end.first);
      if (!c.loop && (c.start_corner < 0 || c.end_corner < 0)) throw PlacementFailed();
      if (c.loop && c.start_corner < 0) {
        // As CGAL: a cycle's first ball at most a third of the distance to its middle.
        const K::Point_3 middle = domain_.construct_point_on_curve(c.start, id, c.length / 2);
        c.first_size = std::min(query_size(c.start, 1, start.second), std::sqrt(CGAL::squared_distance(c.start, middle)) / 3);
      }
      if (!(c.length > 0)) throw PlacementFailed();
      curves_.push_back(std::move(c));
    }
  }

  // The size asked for at an arc length: the curve's, or less near a cap
  // or a smaller end ball, growing away from them at kGrowth per unit of
  // length (so that neighbouring balls differ little in size).
  static constexpr double kGrowth = 0.5;
  double size_at(const Curve& c, double arc, double start_size, double end_size) const {
    double s = std::min({c.size, start_size + kGrowth * arc, end_size + kGrowth * (c.length - arc)});
    for (const auto& [at, size] : c.caps) {
      double gap = std::abs(arc - at);
      if (c.loop) gap = std::min(gap, c.length - gap);
      s = std::min(s, size + kGrowth * gap);
    }
    return s;  // may be under the floor: such balls become special, at the floor
  }

  void layout() {
    balls.clear();
    edges.clear();
    edge_arc_.clear();
    ball_curve_.clear();
    ball_arc_.clear();
    ball_corner_.clear();
    corner_ball_.assign(corners_.size(), 0);
    for (std::size_t k = 0; k < corners_.size(); ++k)
      corner_ball_[k] = add(corners_[k].point, CGAL::square(corners_[k].size), 0,
                            domain_.index_from_corner_index(corners_[k].id), static_cast<int>(k), 0);
    for (std::size_t ci = 0; ci < curves_.size(); ++ci) {
      const Curve& c = curves_[ci];
      const int curve = static_cast<int>(ci);
      const std::size_t vp = c.start_corner >= 0 ? corner_ball_[c.start_corner]
                                                 : add(c.start, CGAL::square(c.first_size), 1, c.index, curve, 0);
      const std::size_t vq = c.loop ? vp : corner_ball_[c.end_corner];
      check_stop(0);
      sample(vp, vq, curve);
    }
    mark_special();
  }

  // The balls along a curve between its end balls. CGAL's rules, along it:
  // neighbours overlap (the distance under the larger inserted radius plus
  // 0.4 times the smaller: is_sampling_dense_enough), no inserted ball holds
  // a neighbour's centre, and balls two apart do not meet. Centres kSpacing
  // inserted radii apart satisfy all three where the size varies slowly:
  // they are spread by the integral of 1 / spacing, the first and last just
  // outside the end balls. The radii then shrink to fit the gaps they got.
  static constexpr double kSpacing = 1.2;
  static constexpr int kSingleSteps = 16;
  static constexpr double kClear = 1.02;  // a centre this far outside a neighbour's inserted ball
  void sample(std::size_t vp, std::size_t vq, int curve) {
    const Curve& c = curves_[curve];
    const double modifier = std::sqrt(CGAL::Mesh_3::internal::weight_modifier);
    const double start_size = std::sqrt(balls[vp].weight), end_size = std::sqrt(balls[vq].weight);
    const double rp = modifier * start_size, rq = modifier * end_size;
    const double length = c.length;
    const auto size_here = [&](double arc) { return size_at(c, arc, start_size, end_size); };
    std::vector<double> at{0.0, length};
    if (length >= rp + rq) {
      const double first = kClear * rp, last = length - kClear * rq;
      // The integral of 1 / spacing from first to last, in steps of a tenth of the spacing.
      const auto spacing = [&](double arc) { return kSpacing * modifier * std::max(size_here(arc), minimal_size_); };
      std::vector<std::pair<double, double>> table{{first, 0.0}};
      double arc = first, integral = 0, g = spacing(first);
      while (arc < last) {
        if (table.size() % 4096 == 0) check_stop(static_cast<std::size_t>(integral));
        const double next = std::min(last, arc + 0.1 * g);
        const double gn = spacing(next);
        integral += (next - arc) * (1 / g + 1 / gn) / 2;
        arc = next;
        g = gn;
        table.emplace_back(arc, integral);
      }
      // As many gaps as the integral says, more while a gap is too wide for
      // the radii at its ends: one more at a time for a while, then an
      // eighth more, so that a curve whose sizes shrink to a tiny floor
      // (thousands of gaps short) takes a few dozen tries, not thousands.
      const int planned = std::max(0, static_cast<int>(std::lround(integral)));
      for (int gaps = planned;; gaps += gaps < planned + kSingleSteps ? 1 : std::max(1, gaps / 8)) {
        check_stop(static_cast<std::size_t>(gaps));
        at.assign({0.0});
        if (gaps == 0) {
          at.push_back((first + last) / 2);
        } else {
          at.push_back(first);
          std::size_t t = 1;
          for (int k = 1; k < gaps; ++k) {
            const double target = integral * k / gaps;
            while (t + 1 < table.size() && table[t].second < target) ++t;
            const auto& [a0, f0] = table[t - 1];
            const auto& [a1, f1] = table[t];
            at.push_back(f1 > f0 ? a0 + (a1 - a0) * (target - f0) / (f1 - f0) : a1);
          }
          at.push_back(last);
        }
        at.push_back(length);
        if (dense(at, rp, rq, modifier, size_here) || gaps >= static_cast<int>(table.size())) break;
      }
    }
    // A cycle needs two balls of its own at least (as in CGAL).
    if (vp == vq && at.size() < 4) at = {0.0, length / 3, 2 * length / 3, length};
    std::size_t prev = vp;
    for (std::size_t i = 1; i + 1 < at.size(); ++i) {
      const double size = fitted_size(at, i, modifier, size_here);
      const std::size_t v = add(point_at(c, at[i]), size * size, 1, c.index, curve, at[i]);
      edges.emplace_back(prev, v, c.id);
      edge_arc_.push_back(at[i] - at[i - 1]);
      prev = v;
    }
    if (prev != vq) {
      edges.emplace_back(prev, vq, c.id);
      edge_arc_.push_back(at[at.size() - 1] - at[at.size() - 2]);
    }
  }

  // The size of the ball at at[i]: the one asked for, or less so that its
  // inserted ball clears its neighbours' centres.
  template <class Size>
  static double fitted_size(const std::vector<double>& at, std::size_t i, double modifier, const Size& size_here) {
    const double fit = std::min(at[i] - at[i - 1], at[i + 1] - at[i]) / (kClear * modifier);
    return std::min(size_here(at[i]), fit);
  }
  // Whether neighbours along the arcs overlap as is_sampling_dense_enough asks (end radii rp, rq).
  template <class Size>
  bool dense(const std::vector<double>& at, double rp, double rq, double modifier, const Size& size_here) const {
    std::vector<double> radius(at.size());
    radius.front() = rp;
    radius.back() = rq;
    for (std::size_t i = 1; i + 1 < at.size(); ++i)
      radius[i] = modifier * std::max(fitted_size(at, i, modifier, size_here), minimal_size_);
    for (std::size_t i = 0; i + 1 < at.size(); ++i) {
      const double big = std::max(radius[i], radius[i + 1]), small = std::min(radius[i], radius[i + 1]);
      if (!(at[i + 1] - at[i] < big + CGAL::Mesh_3::internal::min_intersection_factor * small)) return false;
    }
    return true;
  }

  K::Point_3 point_at(const Curve& c, double arc) const {
    return domain_.construct_point_on_curve(c.start, c.id, std::clamp(arc, 0.0, c.length));
  }

  // Pairs of balls closer than twice the larger radius (every pair the
  // rules below can concern), each once. Balls are binned by size (classes
  // a factor 2 apart), each class in a grid of cells twice its largest
  // radius; a ball looks for the larger ones in the 27 cells around it in
  // each class not below its own (one grid for all took seconds on RING A2,
  // where balls at the floor sit among balls 16 times larger).
  template <class Visit>
  void for_near_pairs(Visit&& visit) const {
    if (balls.empty()) return;
    double smallest = std::numeric_limits<double>::infinity();
    for (const PlacedBall& b : balls) smallest = std::min(smallest, std::sqrt(b.weight));
    if (!(smallest > 0)) throw PlacementFailed();
    std::vector<int> size_class(balls.size());
    int classes = 0;
    for (std::size_t b = 0; b < balls.size(); ++b) {
      size_class[b] = static_cast<int>(std::floor(std::log2(std::sqrt(balls[b].weight) / smallest)));
      classes = std::max(classes, size_class[b] + 1);
    }
    using Key = std::array<std::int64_t, 3>;
    std::vector<double> cell(classes, 0);
    for (std::size_t b = 0; b < balls.size(); ++b)
      cell[size_class[b]] = std::max(cell[size_class[b]], 2 * std::sqrt(balls[b].weight));
    const auto key = [&cell](const K::Point_3& p, int c) {
      return Key{static_cast<std::int64_t>(std::floor(p.x() / cell[c])),
                 static_cast<std::int64_t>(std::floor(p.y() / cell[c])),
                 static_cast<std::int64_t>(std::floor(p.z() / cell[c]))};
    };
    std::vector<std::map<Key, std::vector<std::size_t>>> grid(classes);
    for (std::size_t b = 0; b < balls.size(); ++b) grid[size_class[b]][key(balls[b].center, size_class[b])].push_back(b);
    for (std::size_t a = 0; a < balls.size(); ++a)
      for (int c = size_class[a]; c < classes; ++c) {
        if (grid[c].empty()) continue;
        const Key k = key(balls[a].center, c);
        for (std::int64_t dx = -1; dx <= 1; ++dx)
          for (std::int64_t dy = -1; dy <= 1; ++dy)
            for (std::int64_t dz = -1; dz <= 1; ++dz) {
              const auto it = grid[c].find(Key{k[0] + dx, k[1] + dy, k[2] + dz});
              if (it == grid[c].end()) continue;
              for (std::size_t b : it->second)
                if (c > size_class[a] || b > a)
                  visit(std::min(a, b), std::max(a, b), CGAL::squared_distance(balls[a].center, balls[b].center));
            }
      }
  }

  // CGAL's rules for protecting balls, on this layout: no inserted ball
  // contains another centre (smart_insert_point shrinks the balls to their
  // nearest centre), and two balls that are not neighbours on a curve do not
  // intersect (refine_balls shrinks both to their distance / 2.1; it tests
  // the pairs joined by an edge of the regular triangulation, a subset of
  // these). A ball that breaks one gets that size as a cap where it stands,
  // for the next layout. Balls at the floor are CGAL's "special" balls,
  // which may intersect. False when no cap was added.
  bool constrain() {
    const auto along = neighbour_pairs();
    std::vector<double> cap(balls.size(), std::numeric_limits<double>::infinity());
    for_near_pairs([&](std::size_t a, std::size_t b, double d2) {
      // The inserted balls (radius times 0.9, CGAL's weight_modifier) hold no other centre.
      const double d = std::sqrt(d2);
      cap[a] = std::min(cap[a], d / std::sqrt(CGAL::Mesh_3::internal::weight_modifier));
      cap[b] = std::min(cap[b], d / std::sqrt(CGAL::Mesh_3::internal::weight_modifier));
      if (!meet_apart(along, a, b, d2)) return;
      const double repair = d / CGAL::Mesh_3::internal::distance_divisor;
      cap[a] = std::min(cap[a], std::min(repair, inserted_radius(balls[a].weight)));
      cap[b] = std::min(cap[b], std::min(repair, inserted_radius(balls[b].weight)));
    });
    bool added = false;
    for (std::size_t x = 0; x < balls.size(); ++x) {
      const double size = cap[x];
      if (balls[x].special || !(size * size < balls[x].weight * 0.998)) continue;
      if (ball_corner_[x] >= 0) {
        corners_[ball_corner_[x]].size = size;
      } else {
        Curve& c = curves_[ball_curve_[x]];
        if (ball_arc_[x] == 0 && c.start_corner < 0)  // a loop's own first ball
          c.first_size = size;
        else
          c.caps.emplace_back(ball_arc_[x], size);
      }
      added = true;
    }
    for (Curve& c : curves_) prune_caps(c);
    return added;
  }

  // Drops the caps that another one already implies (its size plus the
  // growth over their distance is no larger): size_at's minimum then runs
  // over the few that shape the field.
  static void prune_caps(Curve& c) {
    auto& caps = c.caps;
    std::sort(caps.begin(), caps.end());
    const std::size_t n = caps.size();
    std::vector<double> from_left(n), from_right(n);
    double env = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {  // the field of the caps before i, at i
      if (i > 0) env = std::min(env, caps[i - 1].second) + kGrowth * (caps[i].first - caps[i - 1].first);
      from_left[i] = env;
    }
    env = std::numeric_limits<double>::infinity();
    for (std::size_t i = n; i-- > 0;) {
      if (i + 1 < n) env = std::min(env, caps[i + 1].second) + kGrowth * (caps[i + 1].first - caps[i].first);
      from_right[i] = env;
    }
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (caps[i].second < from_left[i] && caps[i].second <= from_right[i]) caps[kept++] = caps[i];  // one of equals
    caps.resize(kept);
  }

  // Whether CGAL's refine_balls would leave this layout as it is: no two
  // intersecting balls that are not neighbours on a curve (unless both are
  // special), and neighbours on a curve close enough (is_sampling_dense_enough,
  // without its test of the curve's own path).
  bool settled() const {
    const auto along = neighbour_pairs();
    bool ok = true;
    for_near_pairs([&](std::size_t a, std::size_t b, double d2) {
      if (meet_apart(along, a, b, d2)) ok = false;
    });
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const auto& [a, b, curve] = edges[e];
      double ra = inserted_radius(balls[a].weight), rb = inserted_radius(balls[b].weight);
      if (edge_arc_[e] > ra + rb) ok = false;  // CGAL would then test the curve's path
      if (ra < rb) std::swap(ra, rb);
      const double d = std::sqrt(CGAL::squared_distance(balls[a].center, balls[b].center));
      if (!(d < CGAL::Mesh_3::internal::min_intersection_factor * rb + ra)) ok = false;
    }
    return ok;
  }

  // The neighbours along the curves, as sorted (smaller, larger) pairs.
  std::vector<std::pair<std::size_t, std::size_t>> neighbour_pairs() const {
    std::vector<std::pair<std::size_t, std::size_t>> along;
    along.reserve(edges.size());
    for (const auto& [a, b, curve] : edges) along.emplace_back(std::min(a, b), std::max(a, b));
    std::sort(along.begin(), along.end());
    return along;
  }
  // CGAL's rule that balls a < b, d2 apart squared, break: they meet without
  // being neighbours on a curve, and are not both special.
  bool meet_apart(const std::vector<std::pair<std::size_t, std::size_t>>& along, std::size_t a, std::size_t b,
                  double d2) const {
    if (balls[a].special && balls[b].special) return false;
    if (!(d2 < CGAL::square(inserted_radius(balls[a].weight) + inserted_radius(balls[b].weight)))) return false;
    return !std::binary_search(along.begin(), along.end(), std::make_pair(a, b));
  }

  // Balls under the floor become CGAL's special balls at the floor.
  void mark_special() {
    const double minimal_weight = minimal_size_ * minimal_size_;
    for (PlacedBall& ball : balls)
      if (ball.weight < minimal_weight) {
        ball.weight = minimal_weight;
        ball.special = true;
      }
  }

  const Domain& domain_;
  EdgeSize size_;
  double minimal_size_;
  const std::atomic<bool>* stop_;
  std::size_t max_balls_;  // 0: none
  LiveCounts* live_;       // balls so far, for the progress line; may be null
  std::vector<Corner> corners_;
  std::map<K::Point_3, int> corner_at_;
  std::vector<Curve> curves_;
  std::vector<std::size_t> corner_ball_;
  std::vector<int> ball_curve_, ball_corner_;
  std::vector<double> ball_arc_;
  std::vector<double> edge_arc_;  // arc length of each of edges
};

// What protect_placed did, for -v.
struct PlacementReport {
  bool placed = false;  // false: a ball would be hidden, or a curve ends at no corner; nothing inserted
  int rounds = 0;
  std::size_t balls = 0, special = 0;
  bool repaired = false;  // CGAL's refine_balls had to run (and may have changed balls)
  // With verify: balls CGAL's refine_balls, run on a settled layout anyway,
  // added, removed or resized (0 when the layout holds CGAL's rules).
  std::optional<std::size_t> changed_by_cgal;
};

// Inserts the placed balls into an empty complex, as CGAL's insert_point
// does (weight times weight_modifier; dimension, index, corner, special
// mark; the edges between neighbours along a curve), each located from the
// previous one's cell, and runs CGAL's refine_balls unless the layout
// already satisfies its rules.
template <class Tag>
PlacementReport protect_placed(C3t3Of<Tag>& c3t3, const Domain& domain, const EdgeSize& size, double minimal_size,
                               std::size_t max_vertices, CGAL::Mesh_error_code* error, std::atomic<bool>* stop,
                               bool verify, LiveCounts* live) {
  PlacementReport report;
#ifndef GEOTET_OWN_BALL_PLACEMENT
  (void)c3t3, (void)domain, (void)size, (void)minimal_size, (void)max_vertices, (void)error, (void)stop, (void)verify, (void)live;
  return report;
#else
  using C3t3 = C3t3Of<Tag>;
  using Tr = typename C3t3::Triangulation;
  using Vertex_handle = typename C3t3::Vertex_handle;
  BallPlacement placement(domain, size, minimal_size, stop, max_vertices, live);
  std::pair<int, bool> outcome;
  try {
    outcome = placement.place(kPlacementRounds);
  } catch (const PlacementFailed&) {
    return report;
  } catch (const PlacementStopped& stopped) {
    *error = stopped.max_vertices ? CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED : CGAL::CGAL_MESH_3_STOPPED;
    report.placed = true;  // not CGAL's placement instead: the run stops
    return report;
  }
  report.rounds = outcome.first;
  report.balls = placement.balls.size();
  for (const PlacedBall& ball : placement.balls) report.special += ball.special;
  if (max_vertices != 0 && placement.balls.size() >= max_vertices) {
    *error = CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED;
    report.placed = true;
    return report;
  }
  Tr& tr = c3t3.triangulation();
  const auto cwp = tr.geom_traits().construct_weighted_point_3_object();
  std::vector<Vertex_handle> vertex(placement.balls.size());
  typename Tr::Cell_handle hint;
  for (std::size_t b = 0; b < placement.balls.size(); ++b) {
    const PlacedBall& ball = placement.balls[b];
    const auto wp = cwp(ball.center, ball.weight * CGAL::Mesh_3::internal::weight_modifier);
    typename Tr::Locate_type lt;
    int li, lj;
    const auto cell = tr.locate(wp, lt, li, lj, hint);
    const std::size_t before = tr.number_of_vertices();
    const Vertex_handle v = tr.insert(wp, lt, cell, li, lj);
    if (v == Vertex_handle() || tr.number_of_vertices() != before + 1) {  // hidden, or on another centre
      c3t3.clear();
      return report;
    }
    c3t3.set_dimension(v, ball.dimension);
    c3t3.set_index(v, ball.index);
    if (ball.corner >= 0) c3t3.add_to_complex(v, ball.corner);
    if (ball.special) v->set_special();  // after add_to_complex, which sets the dimension (as CGAL)
    vertex[b] = v;
    hint = v->cell();
  }
  for (const auto& [a, b, curve] : placement.edges)
    if (!c3t3.is_in_complex(vertex[a], vertex[b])) c3t3.add_to_complex(vertex[a], vertex[b], curve);
  report.placed = true;
  if (outcome.second && !verify) return report;

  const auto balls_now = [&tr] {
    std::vector<std::pair<K::Point_3, double>> now;
    for (auto v : tr.finite_vertex_handles()) now.emplace_back(tr.point(v).point(), tr.point(v).weight());
    std::sort(now.begin(), now.end());
    return now;
  };
  const auto before = verify ? balls_now() : std::vector<std::pair<K::Point_3, double>>();
  using Protect = ProtectOf<Tag>;
  Protect protect(c3t3, domain, size, minimal_size, max_vertices, error, stop);
  auto& unchecked = protect.*exposed(UncheckedVerticesOf<Protect, VertexSetOf<Tag>>{});
  unchecked.insert(vertex.begin(), vertex.end());  // as after CGAL's own placement: every ball
  if (!protect.forced_stop()) (protect.*exposed(RefineBallsOf<Protect>{}))();
  report.repaired = !outcome.second;
  if (verify) {
    const auto after = balls_now();
    std::vector<std::pair<K::Point_3, double>> differ;
    std::set_symmetric_difference(before.begin(), before.end(), after.begin(), after.end(), std::back_inserter(differ));
    report.changed_by_cgal = differ.size();
  }
  return report;
#endif
}

// The size field of the surface mesh in c3t3 (Grading, above).
template <class C3t3>
std::unique_ptr<SizeField> surface_size_field(const C3t3& c3t3, double rate) {
  constexpr double kRegularCircumradiusPerEdge = 0.6123724356957945;  // sqrt(6) / 4
  std::vector<SizeField::Seed> seeds;
  seeds.reserve(c3t3.number_of_facets_in_complex());
  Point lo{0, 0, 0}, hi{0, 0, 0};
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    std::array<Point, 3> p;
    for (int k = 0; k < 3; ++k) {
      const auto& q = f->first->vertex((f->second + 1 + k) & 3)->point().point();
      p[k] = Point{q.x(), q.y(), q.z()};
    }
    const double edge = (distance(p[0], p[1]) + distance(p[1], p[2]) + distance(p[2], p[0])) / 3;
    const Point centre = (1.0 / 3) * (p[0] + p[1] + p[2]);
    if (seeds.empty()) lo = hi = centre;
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], centre[a]), hi[a] = std::max(hi[a], centre[a]);
    seeds.push_back({centre, kRegularCircumradiusPerEdge * edge});
  }
  return std::make_unique<SizeField>(seeds, lo, hi, rate);
}

template <class Tag>
void mesh_with(const CgalRun& run, const Domain& domain, const SizeTables& sizes, Grading& grading,
               const std::vector<std::size_t>& patch_of_cgal, const Point& offset,
               const std::function<void()>& install_locator, MeshResult& result) {
  using Tr = TriangulationOf<Tag>;
  using C3t3 = C3t3Of<Tag>;
  using Criteria = CGAL::Mesh_criteria_3<Tr>;
  const MeshOptions& options = run.options;

  // On the heap, so that another thread can free it (below).
  auto c3t3_owner = std::make_unique<C3t3>();
  C3t3& c3t3 = *c3t3_owner;
  CGAL::Mesh_error_code error = CGAL::CGAL_MESH_3_NO_ERROR;
  constexpr bool parallel = std::is_same_v<Tag, CGAL::Parallel_tag>;

  // What the progress line shows while CGAL works (live_progress.hpp).
  LiveCounts live;
  const LiveSampler sampler{run.live_progress ? &live : nullptr, [&c3t3](LiveCounts& counts) {
                              const Tr& tr = c3t3.triangulation();
                              if constexpr (parallel)
                                counts.vertices.store(tr.tds().vertices().approximate_size(), std::memory_order_relaxed);
                              else
                                counts.vertices.store(tr.number_of_vertices(), std::memory_order_relaxed);
                              counts.tetrahedra.store(c3t3.number_of_cells_in_complex(), std::memory_order_relaxed);
                            }};
  const auto phase_limit = [&options](const char* phase) {
    const auto it = options.phase_time_limits.find(phase);
    return it != options.phase_time_limits.end() ? it->second : 0.0;
  };

  // 1. Protection of the feature curves, with a floor on the ball sizes (the
  // minimal_size make_mesh_3 does not pass in 5.5), so that it terminates.
  auto start = Clock::now();
  report(run.progress, "protection", 0.0, std::to_string(result.feature_curves) + " curves");
  PlacementReport placement;
  {
    const PhaseTicker ticker(run.live_progress, run.progress, "protection", live, 0, phase_limit("protection"));
    if (!options.cgal_ball_placement)
      placement = protect_placed<Tag>(c3t3, domain, EdgeSize{&sizes}, run.plan.edge_min_size, options.max_vertices,
                                      &error, &run.stop, options.verify_ball_placement, &live);
    if (!placement.placed) {
      ProtectOf<Tag> protect(c3t3, domain, EdgeSize{&sizes}, run.plan.edge_min_size, options.max_vertices, &error,
                             &run.stop);
      protect(true);
    }
  }
  // After CGAL's own ball placement, a radius-edge bound under 3 let CGAL 5.5
  // leave surface triangles with a vertex off the surface (measured on the
  // faulted model, one thread: 2.2 away at 2.5, 2.7 at 2, none at 3; with
  // our placement none): there the bound is 3.
  constexpr double kRadiusEdgeAfterCgalPlacement = 3;
  const double radius_edge =
      placement.placed ? options.radius_edge : std::max(options.radius_edge, kRadiusEdgeAfterCgalPlacement);
  if (radius_edge != options.radius_edge && run.note)
    run.note("refinement: radius-edge bound " + format_number(radius_edge) + " after CGAL's ball placement (not " +
             format_number(options.radius_edge) + ")");
  const Criteria criteria(typename Criteria::Edge_criteria(EdgeSize{&sizes}),
                          typename Criteria::Facet_criteria(options.facet_angle, FacetSize{&sizes, &sampler},
                                                            FacetDistance{&sizes}),
                          typename Criteria::Cell_criteria(radius_edge, CellSize{&sizes, &grading, &sampler}));
  if (run.note) {
    if (!placement.placed)
      run.note(std::string("protection: balls placed by CGAL, one by one") +
               (options.cgal_ball_placement ? "" : " (ours left a ball hidden or a curve without its corner, or this CGAL is not 5.5)"));
    else
      run.note("protection: " + std::to_string(placement.balls) + " balls placed in " +
               std::to_string(placement.rounds) + " rounds, " + std::to_string(placement.special) +
               " of them at the floor " + format_number(run.plan.edge_min_size) +
               (placement.repaired ? "; CGAL's check repaired them to " +
                                         std::to_string(c3t3.triangulation().number_of_vertices())
                : placement.changed_by_cgal
                    ? "; CGAL's rules hold: its check, run to verify, changed " +
                          std::to_string(*placement.changed_by_cgal) + " balls"
                    : "; CGAL's rules hold, its check skipped"));
  }
  install_locator();
  check_guards(run, error, "protection");
  // As make_mesh_3 does: surface points when protection alone gives no 3D triangulation or no facet.
  bool need_more = c3t3.triangulation().dimension() != 3;
  if (!need_more) {
    CGAL::Mesh_3::C3T3_helpers<C3t3, Domain> helper(c3t3, domain);
    helper.update_restricted_facets();
    need_more = c3t3.number_of_facets() == 0;
  }
  if (need_more) CGAL::Mesh_3::internal::init_c3t3(c3t3, domain, criteria, -1);
  record_phase(result, c3t3, "protection", start, run);

  // 2. Delaunay refinement.
  start = Clock::now();
  report(run.progress, "refinement", 0.0);
  CGAL::parameters::internal::Mesh_3_options mesh_options;
  mesh_options.maximal_number_of_vertices = options.max_vertices;
  mesh_options.pointer_to_error_code = &error;
  mesh_options.pointer_to_stop_atomic_boolean = &run.stop;
  auto refine = [&](const Criteria& with) {
    CGAL::refine_mesh_3(c3t3, domain, with, CGAL::parameters::no_exude(), CGAL::parameters::no_perturb(),
                        CGAL::parameters::no_odt(), CGAL::parameters::no_lloyd(), CGAL::parameters::no_reset_c3t3(),
                        mesh_options);
    check_guards(run, error, "refinement");
  };
  // With --grade, two refinements: the surfaces alone (cells unbounded),
  // then everything with the cells graded from the surface triangles made.
  // (Measured on RING A1, radius-edge 2, two threads: --grade 0.4 gave 79k
  // tetrahedra at radius ratio p5 0.58, median 0.78; a field planned before
  // meshing from the facet sizes and protecting balls, in one refinement,
  // 63k at 0.51 / 0.74 with --grade 0.3: it misses the smaller triangles of
  // curved surfaces. The second refinement's rescan costs about a second on
  // A1.)
  live.reset();
  auto refinement_ticker = std::make_unique<PhaseTicker>(run.live_progress, run.progress, "refinement", live, run.plan.expected_vertices,
                                                         phase_limit("refinement"));
  if (grading.rate > 0) {
    refine(Criteria(typename Criteria::Edge_criteria(EdgeSize{&sizes}),
                    typename Criteria::Facet_criteria(options.facet_angle, FacetSize{&sizes, &sampler}, FacetDistance{&sizes}),
                    typename Criteria::Cell_criteria(0, 0.0)));
    grading.field = surface_size_field(c3t3, grading.rate);
  }
  refine(criteria);
  refinement_ticker.reset();  // before the phase's last line
  record_phase(result, c3t3, "refinement", start, run);

  // 3. Optimisers, in CGAL's order, each within its own limit and the budget.
  auto optimise = [&](const char* name, const OptimiserSettings& settings, auto&& call) {
    if (!settings.enabled) return;
    double limit = settings.time_limit;
    const double budget = run.remaining_seconds();
    if (budget <= 0) throw MeshStopped{name, false};
    const bool budget_binds = std::isfinite(budget) && (limit <= 0 || budget < limit);
    if (budget_binds) limit = budget;
    start = Clock::now();
    report(run.progress, name, 0.0);
    live.reset();
    CGAL::Mesh_optimization_return_code code;
    {
      const PhaseTicker ticker(run.live_progress, run.progress, name, live, 0, limit);
      code = call(limit);
    }
    if (code == CGAL::TIME_LIMIT_REACHED && budget_binds) throw MeshStopped{name, false};
    record_phase(result, c3t3, name, start, run, outcome_name(code));
  };
  namespace P = CGAL::parameters;
  optimise("odt", options.odt, [&](double limit) {
    return CGAL::odt_optimize_mesh_3(c3t3, domain, P::time_limit = limit,
                                     P::max_iteration_number = options.odt.max_iterations);
  });
  optimise("lloyd", options.lloyd, [&](double limit) {
    return CGAL::lloyd_optimize_mesh_3(c3t3, domain, P::time_limit = limit,
                                       P::max_iteration_number = options.lloyd.max_iterations);
  });
  // The parallel perturber and exuder call no visitor: without a time limit
  // they get CGAL's default, the refinement time.
  const double refinement_seconds = std::max(1.0, result.phases.back().seconds);
  optimise("perturb", options.perturb, [&](double limit) {
    if constexpr (parallel)
      return CGAL::perturb_mesh_3(c3t3, domain, P::time_limit = limit > 0 ? limit : refinement_seconds,
                                  P::sliver_bound = options.perturb.sliver_bound);
    else
      return perturb_sequential(c3t3, domain, limit, options.perturb, run.note, &live);
  });
  // CGAL 5.5's parallel exuder can run far past its time limit (measured on
  // the faulted testdata model at cell size 4.5: over 10 minutes with a 3 s
  // limit), so with several threads it runs only with an explicit
  // --exude-time; our sliver removal does its work (and did it better there).
  const bool skip_exuder = parallel && options.exude.time_limit <= 0;
  if (skip_exuder && options.exude.enabled && run.note)
    run.note("exude: skipped with several threads (give --exude-time to run CGAL's parallel exuder)");
  optimise("exude", skip_exuder ? OptimiserSettings{} : options.exude, [&](double limit) {
    if constexpr (parallel)
      return CGAL::exude_mesh_3(c3t3, P::time_limit = limit, P::sliver_bound = options.exude.sliver_bound);
    else
      return exude_sequential(c3t3, limit, options.exude, run.note, &live);
  });

  // No remove_isolated_vertices() as make_mesh_3 does in parallel: it took 0.6 s
  // of a 4.5 s run, and to_tet_mesh takes only the vertices the complex uses.
  start = Clock::now();
  report(run.progress, "output", 0.0);
  to_tet_mesh(c3t3, run, patch_of_cgal, offset, result);
  // Freeing the triangulation took 0.025 s at 250k tetrahedra (measured):
  // with several threads, another thread does it while the sliver removal starts.
  if (parallel && run.background)
    run.background->run([c3t3 = std::shared_ptr<C3t3>(std::move(c3t3_owner))]() mutable { c3t3.reset(); });
}

}  // namespace

void run_cgal_mesher(const CgalRun& run, MeshResult& result) {
  // Deterministic random choices (initial points) run after run.
  CGAL::get_default_random() = CGAL::Random(0);
  CGAL::Random random(0);
  const Point offset = round_offset(run.complex);

  auto start = Clock::now();
  report(run.progress, "features", 0.0);
  std::vector<Polyhedron> polyhedra;
  std::vector<std::pair<int, int>> pairs;
  polyhedra.reserve(run.patches.size());
  for (const PatchSource& source : run.patches) {
    polyhedra.push_back(build_patch(run.complex, source, offset));
    // CGAL wants (behind the normal, in front of it) = (back, front), facts.md.
    const SidePair& sides = run.complex.surfaces[source.surface].parts[source.part].sides;
    pairs.emplace_back(sides.back, sides.front);
  }
  Domain domain(polyhedra.begin(), polyhedra.end(), pairs.begin(), pairs.end(), &random);
  polyhedra.clear();
  domain.detect_features(run.options.feature_angle);  // also protects borders; renumbers patches
  const int threads = thread_count(run.options);
  // The voxel locator: with several threads, built on a thread of its own
  // while CGAL protects the curves (which runs on one), installed before the
  // first query that uses it.
  using TimedLocator = std::pair<std::unique_ptr<const VoxelLocator>, double>;
  const auto build_locator = [&domain, voxels = voxel_budget(run.complex)]() -> TimedLocator {
    const auto t0 = Clock::now();
    auto locator = voxels > 0 ? domain.build_locator(voxels) : nullptr;
    return {std::move(locator), seconds_since(t0)};
  };
  std::future<TimedLocator> locator_being_built;
  TimedLocator locator_built;
  if (threads > 1)
    locator_being_built = std::async(std::launch::async, build_locator);
  else
    locator_built = build_locator();
  const auto install_locator = [&] {
    if (locator_being_built.valid()) locator_built = locator_being_built.get();
    const auto& [locator, seconds] = locator_built;
    if (run.note && locator)
      run.note("voxel locator: " + std::to_string(locator->voxels()) + " voxels, " +
               std::to_string(locator->clear_voxels()) + " clear of every surface, " +
               std::to_string(locator->pieces()) + " pieces, " + format_number(seconds) + " s");
    domain.install_locator(std::move(locator_built.first));
  };

  // CGAL patch id -> our patch (detect_features split patches at sharp edges).
  std::vector<std::size_t> patch_of_cgal;
  for (std::size_t p = 0; p < domain.polyhedra().size(); ++p) {
    const Polyhedron& poly = domain.polyhedra()[p];
    const auto ids = get(CGAL::face_patch_id_t<Domain::Surface_patch_index>(), poly);
    for (auto f : faces(poly)) {
      const auto pid = static_cast<std::size_t>(get(ids, f));
      if (pid >= patch_of_cgal.size()) patch_of_cgal.resize(pid + 1, SurfaceIndex::npos);
      patch_of_cgal[pid] = p;
    }
  }
  result.cgal_patches = 0;
  for (std::size_t p : patch_of_cgal) result.cgal_patches += p != SurfaceIndex::npos;

  SizeTables sizes;
  sizes.cell = run.plan.cell_size;
  sizes.fallback = std::numeric_limits<double>::infinity();
  for (double s : run.plan.cell_size) sizes.fallback = s > 0 ? std::min(sizes.fallback, s) : sizes.fallback;
  sizes.facet_size.assign(patch_of_cgal.size(), 0);
  sizes.facet_distance.assign(patch_of_cgal.size(), 0);
  for (std::size_t pid = 0; pid < patch_of_cgal.size(); ++pid) {
    if (patch_of_cgal[pid] == SurfaceIndex::npos) continue;
    sizes.facet_size[pid] = run.plan.patch_facet_size[patch_of_cgal[pid]];
    sizes.facet_distance[pid] = run.plan.patch_facet_distance[patch_of_cgal[pid]];
    sizes.fallback = std::min(sizes.fallback, sizes.facet_size[pid]);
  }
  // Curves: the given edge size, or the smallest facet size of the patches they border.
  std::vector<std::tuple<int, std::pair<K::Point_3, Index>, std::pair<K::Point_3, Index>>> curves;
  domain.get_curves(std::back_inserter(curves));
  result.feature_curves = curves.size();
  for (const auto& curve : curves) {
    const int c = std::get<0>(curve);
    if (c < 0) continue;
    if (static_cast<std::size_t>(c) >= sizes.curve.size()) sizes.curve.resize(c + 1, 0);
    double size = std::numeric_limits<double>::infinity();
    if (run.plan.edge_size) {
      size = *run.plan.edge_size;
    } else {
      for (int pid : domain.get_incidences(c)) size = std::min(size, SizeTables::lookup(sizes.facet_size, pid, sizes.fallback));
      if (!std::isfinite(size)) size = sizes.fallback;
    }
    sizes.curve[c] = size;
  }
  std::vector<std::pair<int, K::Point_3>> corners;
  domain.get_corners(std::back_inserter(corners));
  for (const auto& [corner, point] : corners) {
    std::vector<int> incident;
    domain.get_corner_incident_curves(corner, std::back_inserter(incident));
    double size = std::numeric_limits<double>::infinity();
    for (int c : incident) size = std::min(size, SizeTables::lookup(sizes.curve, c, sizes.fallback));
    sizes.corner[corner] = std::isfinite(size) ? size : sizes.fallback;
  }
  report(run.progress, "features", 1.0,
         std::to_string(result.cgal_patches) + " patches, " + std::to_string(curves.size()) + " curves, " +
             std::to_string(corners.size()) + " corners");
  result.phases.push_back({"features", seconds_since(start), 0, 0, {}});
  if (run.note)
    run.note("CGAL domain: " + std::to_string(run.patches.size()) + " input parts, " +
             std::to_string(result.cgal_patches) + " patches after feature detection, " +
             std::to_string(curves.size()) + " feature curves, " + std::to_string(corners.size()) + " corners");

  Grading grading;
  grading.rate = run.options.grade;

#ifdef CGAL_LINKED_WITH_TBB
  if (threads > 1) {
    tbb::global_control control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    mesh_with<CGAL::Parallel_tag>(run, domain, sizes, grading, patch_of_cgal, offset, install_locator, result);
    return;
  }
#endif
  mesh_with<CGAL::Sequential_tag>(run, domain, sizes, grading, patch_of_cgal, offset, install_locator, result);
}

}  // namespace geotet::detail
