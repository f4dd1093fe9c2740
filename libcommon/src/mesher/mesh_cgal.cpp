// The one translation unit that includes CGAL's Mesh_3 headers (they take long
// to compile): the phases of make_mesh_3 run one by one (protection with our
// ball placement and a floor on ball sizes, refinement, each optimiser), and
// the result converted to a TetMesh. Its parts are private headers:
// cgal_adapter.hpp (CGAL's undocumented parts, the one door),
// cgal_domain.hpp, cgal_sizes.hpp, ball_placement.hpp, cgal_protection.hpp,
// cgal_optimisers.hpp, cgal_output.hpp.
// CGAL_CONCURRENT_COMPACT_CONTAINER_APPROXIMATE_SIZE comes from CMake
// (src/mesher/CMakeLists.txt), for every file that includes these headers.
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/refine_mesh_3.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <future>
#include <iterator>
#include <limits>
#include <memory>
#include <type_traits>

#include "cgal_adapter.hpp"
#include "cgal_domain.hpp"
#include "cgal_optimisers.hpp"
#include "cgal_output.hpp"
#include "cgal_protection.hpp"
#include "cgal_sizes.hpp"
#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "live_progress.hpp"
#include "mesh_cgal.hpp"
#include "mesh_order.hpp"
#include "message_numbers.hpp"

namespace geotet::detail {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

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

// Throws MeshStopped when a guard stopped CGAL.
void check_guards(const CgalRun& run, CGAL::Mesh_error_code error, const char* phase) {
  if (error == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED) throw MeshStopped{phase, true};
  if (error == CGAL::CGAL_MESH_3_STOPPED || run.stop.load()) throw MeshStopped{phase, false};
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
                                counts.vertices.store(cgal_adapter::approximate_vertex_count(tr),
                                                      std::memory_order_relaxed);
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
      placement = protect_placed(c3t3, domain, EdgeSize{&sizes}, run.plan.edge_min_size, options.max_vertices, &error,
                                 &run.stop, &live);
    if (!placement.placed)
      cgal_adapter::protect_curves(c3t3, domain, EdgeSize{&sizes}, run.plan.edge_min_size, options.max_vertices, &error,
                                   &run.stop);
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
  const Criteria criteria(
      typename Criteria::Edge_criteria(EdgeSize{&sizes}),
      typename Criteria::Facet_criteria(options.facet_angle, FacetSize{&sizes, &sampler}, FacetDistance{&sizes}),
      typename Criteria::Cell_criteria(radius_edge, CellSize{&sizes, &grading, &sampler}));
  if (run.note) {
    const std::string layout = std::to_string(placement.balls) + " balls laid out in " +
                               std::to_string(placement.rounds) + " rounds, " + std::to_string(placement.special) +
                               " of them at the floor " + format_number(run.plan.edge_min_size);
    if (placement.placed)
      run.note("protection: " + layout + "; CGAL's rules hold");
    else if (options.cgal_ball_placement)
      run.note("protection: balls placed by CGAL, one by one");
    else if (placement.balls > 0 && !placement.settled)
      run.note("protection: " + layout + " still broke CGAL's rules; balls placed by CGAL, one by one");
    else
      run.note("protection: balls placed by CGAL, one by one (ours left a ball hidden or a curve without its corner)");
  }
  install_locator();
  check_guards(run, error, "protection");
  cgal_adapter::add_initial_points_if_needed(c3t3, domain, criteria);  // as make_mesh_3 does
  record_phase(result, c3t3, "protection", start, run);

  // 2. Delaunay refinement.
  start = Clock::now();
  report(run.progress, "refinement", 0.0);
  const auto mesh_options = cgal_adapter::refinement_guards(options.max_vertices, &error, &run.stop);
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
  // CGAL's parallel refinement puts its far sphere's points where CGAL's
  // default random generator says; the domain's ray shooting draws from it
  // too, and the voxel locator saves some of those rays: without this reset
  // the far points would depend on how many queries the locator answered.
  CGAL::get_default_random() = CGAL::Random(0);
  live.reset();
  auto refinement_ticker = std::make_unique<PhaseTicker>(run.live_progress, run.progress, "refinement", live,
                                                         run.plan.expected_vertices, phase_limit("refinement"));
  if (grading.rate > 0) {
    refine(Criteria(
        typename Criteria::Edge_criteria(EdgeSize{&sizes}),
        typename Criteria::Facet_criteria(options.facet_angle, FacetSize{&sizes, &sampler}, FacetDistance{&sizes}),
        typename Criteria::Cell_criteria(0, 0.0)));
    grading.field = surface_size_field(c3t3, sizes, grading.rate);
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
  order_for_locality(result.mesh, result.mesh.vertices);
  // Freeing the triangulation took 0.025 s at 250k tetrahedra (measured):
  // with several threads, another thread does it while the sliver removal starts.
  if (parallel && thread_count(options) > 1 && run.background)
    run.background->run([c3t3 = std::shared_ptr<C3t3>(std::move(c3t3_owner))]() mutable { c3t3.reset(); });
}

}  // namespace

bool parallel_refinement(const MeshOptions& options) {
#ifdef CGAL_LINKED_WITH_TBB
  if (thread_count(options) > 1) return true;
  if (const char* tag = std::getenv("GEOTET_CGAL_TAG")) {
    if (std::string(tag) == "parallel") return true;
    if (std::string(tag) == "sequential") return false;
  }
  return !options.sequential_refinement && !options.perturb.enabled && !options.exude.enabled;
#else
  (void)options;
  return false;
#endif
}

Point run_cgal_mesher(const CgalRun& run, MeshResult& result) {
  // Deterministic random choices (initial points) run after run.
  CGAL::get_default_random() = CGAL::Random(0);
  CGAL::Random random(0);
  const Point offset = round_offset(run.complex);

  auto start = Clock::now();
  report(run.progress, "features", 0.0);
  BuiltDomain built = build_domain(run.complex, run.patches, offset, run.options.feature_angle, &random);
  Domain& domain = *built.domain;
  const std::vector<std::size_t>& patch_of_cgal = built.patch_of_cgal;
  const int threads = thread_count(run.options);
  // The voxel locator: with several threads, built on a thread of its own
  // while CGAL protects the curves (which runs on one), installed before the
  // first query that uses it.
  using TimedLocator = std::pair<std::unique_ptr<const Domain::Locator>, double>;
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
      run.note("voxel locator: " + std::to_string(locator->voxels.voxels()) + " voxels, " +
               std::to_string(locator->voxels.clear_voxels()) + " clear of every surface, " +
               std::to_string(locator->voxels.pieces()) + " pieces, " + format_number(seconds) + " s");
    domain.install_locator(std::move(locator_built.first));
  };

  result.cgal_patches = 0;
  for (std::size_t p : patch_of_cgal) result.cgal_patches += p != SurfaceIndex::npos;

  SizeTables sizes = make_size_tables(domain, run.plan, patch_of_cgal);
  sizes.thinning = thinning_field(run.complex, run.plan, offset);
  std::vector<std::tuple<int, std::pair<K::Point_3, Index>, std::pair<K::Point_3, Index>>> curves;
  domain.get_curves(std::back_inserter(curves));
  result.feature_curves = curves.size();
  std::vector<std::pair<int, K::Point_3>> corners;
  domain.get_corners(std::back_inserter(corners));
  report(run.progress, "features", 1.0,
         std::to_string(result.cgal_patches) + " patches, " + std::to_string(curves.size()) + " curves, " +
             std::to_string(corners.size()) + " corners");
  result.phases.push_back({"features", seconds_since(start), 0, 0, {}});
  if (run.note)
    run.note("CGAL domain: " + std::to_string(run.patches.size()) + " input parts, " +
             std::to_string(result.cgal_patches) + " patches after feature detection, " +
             std::to_string(curves.size()) + " feature curves, " + std::to_string(corners.size()) + " corners");

  // One rate for the field (the user's, or the default); the strata whose
  // plan says 0 keep one size.
  Grading grading;
  grading.graded.assign(run.plan.grade.size(), false);
  for (std::size_t id = 0; id < run.plan.grade.size(); ++id) {
    grading.rate = std::max(grading.rate, run.plan.grade[id]);
    grading.graded[id] = run.plan.grade[id] > 0;
  }

#ifdef CGAL_LINKED_WITH_TBB
  if (parallel_refinement(run.options)) {
    tbb::global_control control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    mesh_with<CGAL::Parallel_tag>(run, domain, sizes, grading, patch_of_cgal, offset, install_locator, result);
    return offset;
  }
#endif
  mesh_with<CGAL::Sequential_tag>(run, domain, sizes, grading, patch_of_cgal, offset, install_locator, result);
  return offset;
}

}  // namespace geotet::detail
