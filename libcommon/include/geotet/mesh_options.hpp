// What geo-mesh can be asked: the sizes, CGAL's criteria and optimisers, our
// sliver removal, threads and budgets, and the check of their values. Shared
// by the mesher's files (mesher.hpp is the entry point). No CGAL here.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "geotet/improve.hpp"

namespace geotet {

// One of CGAL's four optimisers (they always run in the order ODT, Lloyd,
// perturb, exude). A time limit of 0 means none; any other limit makes the
// output depend on the machine's speed when it is reached.
struct OptimiserSettings {
  bool enabled = false;
  double time_limit = 0;  // seconds
  // ODT and Lloyd: iterations. Perturb and exude, sequential: steps, one per
  // vertex or tetrahedron taken from their queue (CGAL 5.5's exuder can cycle
  // for ever, its perturber run for minutes); 0: four per vertex of the mesh
  // (perturb), four per tetrahedron queued at the start (exude), at least 20000.
  int max_iterations = 0;
  // Perturb: the dihedral angle it aims for (0: CGAL's default, 12 degrees).
  // Exude: it works on tetrahedra with a smaller dihedral angle (0: all of them, slow).
  double sliver_bound = 0;
};

struct MeshOptions {
  // Sizes; unset ones are derived from the model (its bounding box and the
  // thickness of its strata). Maps are keyed by stratum or surface name (or id).
  std::optional<double> cell_size;
  std::map<std::string, double> stratum_cell_sizes;
  std::optional<double> facet_size;
  std::map<std::string, double> surface_facet_sizes;
  std::optional<double> facet_distance;
  std::map<std::string, double> surface_facet_distances;
  std::optional<double> edge_size;
  // Lower bound on protecting-ball radii (CGAL 5.6's edge_min_size), so that
  // feature protection terminates where curves nearly touch.
  std::optional<double> edge_min_size;
  double facet_angle = 25;  // degrees, lower bound on surface triangle angles
  // Upper bound on a tetrahedron's circumradius / shortest edge. 2, not
  // CGAL's 3: measured with default sizes, two threads, without the bulk
  // stage (bench/results/bulk-2026-12-20.md), it raised the radius ratio's p5
  // on RING A1 from 0.30 to 0.39 and on the faulted model from 0.29 to 0.38,
  // for 17 to 24 percent more tetrahedra; below 2 CGAL's refinement is not
  // known to terminate.
  double radius_edge = 2;
  double feature_angle = 60;  // degrees: edges sharper than this become protected curves
  // The protecting balls of the curves: CGAL's own insertion one ball at a
  // time (5 times slower; kept to compare), instead of our layout
  // (mesh_cgal.cpp), which falls back to CGAL's where it cannot hold
  // CGAL's rules.
  bool cgal_ball_placement = false;
  // Grading inside strata: the cell size at a point grows from the size of
  // the surface triangles near it (their mean edge as circumradius bound) at
  // this rate with the distance, up to the stratum's cell size; the surfaces
  // are refined first, then the cells. 0: one size per stratum (the paper's
  // method). Not given: kDefaultGrade in the strata whose cell size is a
  // default, none in those the user sized (--cell-size, the complex's SIZE),
  // so that a size asked for is the size made. With one size per stratum
  // three quarters of RING A1's default tetrahedra joined surface vertices
  // to surface vertices, and the bulk's quality was lost there
  // (bench/bench_bulk.sh).
  std::optional<double> grade;
  static constexpr double kDefaultGrade = 0.1;

  OptimiserSettings odt{false, 0, 50, 0};
  OptimiserSettings lloyd{false, 0, 50, 0};
  // CGAL's perturber is off by default: measured, it added 10 s to the faulted
  // testdata model's 12 s and ran over 10 minutes on RING A1, while our sliver
  // removal alone reached a higher minimum angle (11.8 and 12.0 degrees).
  OptimiserSettings perturb{false, 0, 0, 0};
  // CGAL's exuder is off by default too: our sliver removal does its work.
  // Measured with one thread (bench/bench_one_thread.sh on the testdata
  // models and RING A1, A2, A5; bench/results/one-thread-*): without it the
  // smallest angle at most 0.8 degrees lower (higher on some models; the layer
  // cake's 17.4 against 21.1 once), radius ratio p5 and median within 0.02
  // and 0.002, and the run up to 2.2 s (A2) or a quarter (faulted at cell
  // size 2.2) shorter.
  OptimiserSettings exude{false, 0, 0, 15};
  // Our sliver removal after CGAL's optimisers (improve.hpp).
  bool improve = true;
  ImproveOptions improvement;

  // All cores by default. Two threads are 1.2 to 1.7 times faster than one
  // (RING A5 1.2, A1 1.4 and A2 1.6 at default sizes, A1 at 2.6M tetrahedra
  // 1.7: bench/results/ring-2026-12-21-cbc0a91.md, scale-2026-12-21-cbc0a91.md);
  // their output differs run to run and CGAL's parallel exuder is skipped. The sliver removal's edge
  // splits took the parallel meshes to the one-thread minimum: 11.9 to 12.0
  // degrees in 10 runs each of the faulted models, layercake, lens and RING
  // A1 and A2 (9.3 to 11.8 on faulted before them). One thread gives the
  // same bytes run after run.
  int threads = 0;  // 0: all cores; 1: deterministic
  // CGAL's sequential refinement on one thread, instead of its parallel
  // refinement on one thread (mesh_cgal.hpp, parallel_refinement): for the
  // mesh made again when the parallel one leaves flat tetrahedra.
  bool sequential_refinement = false;
  std::size_t max_vertices = 10'000'000;  // 0: no limit
  // The default budget of CGAL's phases, from the model: meshing stops
  // (nothing written) past this many times the vertices its sizes call for
  // (expected_vertex_count, at least kMinExpectedVertices); 0: none. A
  // refinement that does not converge stops here, in seconds, instead of
  // when the memory is full. The sizes' count was 1.1 to 1.7 times the mesh's
  // with uniform sizes, and 0.13 to 0.25 times with the default facet
  // distance on curved surfaces (testdata, RING A1, A2, A5; bench/
  // bench_budget.sh), so 100 leaves a margin of 13 or more.
  double vertex_budget = 100;
  // Tetrahedra the refinement of thinning strata (lenses, pinch-outs) may add,
  // about; 0: as many as the rest of the mesh, at least kDefaultThinBudget.
  std::size_t thin_budget = 0;
  static constexpr std::size_t kDefaultThinBudget = 200'000;
  double time_limit = 0;  // seconds for the whole run, 0: none
  // Seconds for one of CGAL's phases (kBudgetedPhases), 0: none. CGAL 5.5's
  // protection of feature curves takes seconds on the models we have measured
  // and never returns on some (curves meeting at tiny angles), hence a default.
  std::map<std::string, double> phase_time_limits{{"protection", 300}};
  // Resident memory in bytes at which meshing stops; 0: none; negative: three
  // quarters of the machine's physical memory.
  double max_memory = -1;
  bool strict_sizes = false;  // refuse sizes that cannot resolve a stratum
  // Set from outside to stop the mesher (it then throws); may be null.
  std::atomic<bool>* stop = nullptr;
};

// The phases --time-limit PHASE=S applies to (the optimisers have their own limits).
inline const std::vector<std::string> kBudgetedPhases{"protection", "refinement", "improve"};

// The longest time limit taken (seconds; about 30 years): past it a limit is a typo.
constexpr double kLongestTimeLimit = 1e9;
// Throws Error (a usage error, exit 2) naming the option whose value is out
// of its range: the ranges where CGAL's refinement is known to end (facet
// angle at most 30 degrees, radius-edge bound at least 2), positive finite
// sizes, angles in degrees, limits of 0 (none) or more. The sizes against the
// model are checked by plan_sizes. mesh_complex calls it first; geo-mesh
// before it reads its input.
void check_mesh_options(const MeshOptions& options);

using MessageCallback = std::function<void(const std::string&)>;

}  // namespace geotet
