// geo-mesh: a tetrahedral mesh of a labelled surface complex (CGAL Mesh_3 on a
// polyhedral complex), faithful to every stratum, thin layers included.
//
// This header has no CGAL in it: CGAL's Mesh_3 headers live in one translation
// unit (src/mesher/mesh_cgal.cpp), the AABB tree behind SurfaceIndex in
// another (src/mesher/surface_index.cpp).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geotet/improve.hpp"
#include "geotet/model.hpp"
#include "geotet/progress.hpp"
#include "geotet/quality.hpp"
#include "geotet/tet_mesh.hpp"
#include "geotet/topology.hpp"

namespace geotet {

// One of CGAL's four optimisers (they always run in the order ODT, Lloyd,
// perturb, exude). A time limit of 0 means none; any other limit makes the
// output depend on the machine's speed when it is reached.
struct OptimiserSettings {
  bool enabled = false;
  double time_limit = 0;    // seconds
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
  double facet_angle = 25;   // degrees, lower bound on surface triangle angles
  // Upper bound on a tetrahedron's circumradius / shortest edge. 2, not
  // CGAL's 3: measured with default sizes, two threads, without the bulk
  // stage (bench/results/bulk-2026-12-20.md), it raised the radius ratio's p5
  // on RING A1 from 0.30 to 0.39 and on the faulted model from 0.29 to 0.38,
  // for 17 to 24 percent more tetrahedra; below 2 CGAL's refinement is not
  // known to terminate.
  double radius_edge = 2;
  double feature_angle = 60; // degrees: edges sharper than this become protected curves
  // The first placement of the protecting balls on the curves: CGAL's sizes
  // and spacing computed apart and inserted at once (mesh_cgal.cpp), or CGAL's
  // own insertion one ball at a time (5 times slower; kept to compare).
  // CGAL's repair of the balls runs after either.
  bool cgal_ball_placement = false;
  // For tests: run CGAL's repair on our placement even when it holds CGAL's
  // rules, and say (-v) how many balls it changed.
  bool verify_ball_placement = false;
  // Grading inside strata: the cell size at a point grows from the size of
  // the surface triangles near it (the circumradius of a regular tetrahedron
  // on their edges) at this rate with the distance, up to the stratum's cell
  // size; the surfaces are refined first, then the cells. 0: one size per
  // stratum (the paper's method).
  double grade = 0;

  OptimiserSettings odt{false, 0, 50, 0};
  OptimiserSettings lloyd{false, 0, 50, 0};
  // CGAL's perturber is off by default: measured, it added 10 s to the faulted
  // testdata model's 12 s and ran over 10 minutes on RING A1, while our sliver
  // removal alone reached a higher minimum angle (11.8 and 12.0 degrees).
  OptimiserSettings perturb{false, 0, 0, 0};
  OptimiserSettings exude{true, 0, 0, 15};
  // Our sliver removal after CGAL's optimisers (improve.hpp).
  bool improve = true;
  ImproveOptions improvement;

  // All cores by default. Two threads are 1.9 to 2.0 times faster than one
  // (faulted at 250k tetrahedra, bench/results/); their output differs run to
  // run and CGAL's parallel exuder is skipped. The sliver removal's edge
  // splits took the parallel meshes to the one-thread minimum: 11.9 to 12.0
  // degrees in 10 runs each of the faulted models, layercake, lens and RING
  // A1 and A2 (9.3 to 11.8 on faulted before them). One thread gives the
  // same bytes run after run.
  int threads = 0;                       // 0: all cores; 1: sequential and deterministic
  std::size_t max_vertices = 10'000'000; // 0: no limit
  // The default budget of CGAL's phases, from the model: meshing stops
  // (nothing written) past this many times the vertices its sizes call for
  // (expected_vertex_count, at least kMinExpectedVertices); 0: none. A
  // refinement that does not converge stops here, in seconds, instead of
  // when the memory is full. The sizes' count was 1.1 to 1.7 times the mesh's
  // with uniform sizes, and 0.13 to 0.25 times with the default facet
  // distance on curved surfaces (testdata, RING A1, A2, A5; bench/
  // bench_budget.sh), so 100 leaves a margin of 13 or more.
  double vertex_budget = 100;
  double time_limit = 0;                 // seconds for the whole run, 0: none
  // Seconds for one of CGAL's phases (kBudgetedPhases), 0: none. CGAL 5.5's
  // protection of feature curves takes seconds on the models we have measured
  // and never returns on some (curves meeting at tiny angles), hence a default.
  std::map<std::string, double> phase_time_limits{{"protection", 300}};
  // Resident memory in bytes at which meshing stops; 0: none; negative: three
  // quarters of the machine's physical memory.
  double max_memory = -1;
  bool strict_sizes = false;             // refuse sizes that cannot resolve a stratum
  // Set from outside to stop the mesher (it then throws); may be null.
  std::atomic<bool>* stop = nullptr;
};

// The least count the budget assumes the sizes call for: small models'
// curved surfaces can ask for many times what their sizes say.
constexpr double kMinExpectedVertices = 2000;
// The vertex limit of a run: --max-vertices, or the budget where it is lower.
struct SizingPlan;
std::size_t vertex_limit(const MeshOptions& options, const SizingPlan& plan);

// The phases --time-limit PHASE=S applies to (the optimisers have their own limits).
inline const std::vector<std::string> kBudgetedPhases{"protection", "refinement", "improve"};
// The memory budget in bytes that `max_memory` stands for (0: none).
double memory_budget(double max_memory);

using MessageCallback = std::function<void(const std::string&)>;

// ---------------------------------------------------------------------------
// Geometric queries on the input triangles (AABB tree of the complex).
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

// ---------------------------------------------------------------------------
// Sizing.

// Thickness of a stratum: ray lengths from sample points on its bounding
// parts, along the normal into the stratum, to the next surface; a low
// area-weighted percentile of them.
struct StratumThickness {
  int subdomain = 0;
  double thickness = std::numeric_limits<double>::infinity();  // the percentile
  double minimum = std::numeric_limits<double>::infinity();
  double median = std::numeric_limits<double>::infinity();
  std::size_t samples = 0;
};
constexpr double kThicknessPercentile = 0.10;
// One thickness sample: a ray from a point of a part, along its normal into
// the stratum on that side, to the next surface.
struct ThicknessSample {
  int stratum;
  std::uint32_t surface, part;  // where the ray starts
  Point from;
  double distance, weight;      // weight: the area the sample stands for
  std::size_t hit;              // the triangle it ends on (SurfaceIndex order)
};
// The samples of every part's sides (the rays that hit a surface).
std::vector<ThicknessSample> thickness_samples(const SurfaceComplex& complex, const SurfaceIndex& index);
// Per subdomain id 1..max (index 0 unused).
std::vector<StratumThickness> measure_thickness(const SurfaceComplex& complex,
                                               const std::vector<ThicknessSample>& samples);
std::vector<StratumThickness> measure_thickness(const SurfaceComplex& complex, const SurfaceIndex& index);

// Where each CGAL patch comes from: one patch per part of the complex.
struct PatchSource {
  std::uint32_t surface;
  std::uint32_t part;
};
std::vector<PatchSource> patch_sources(const SurfaceComplex& complex);

// The sizes the mesher uses, per subdomain and per patch.
struct SizingPlan {
  double diagonal = 0;                     // of the bounding box
  std::vector<double> cell_size;           // by subdomain id (index 0 unused)
  std::vector<double> patch_facet_size;    // by patch (patch_sources order)
  std::vector<double> patch_facet_distance;
  std::optional<double> edge_size;         // when given: every curve; else per curve from its patches
  double edge_min_size = 0;
  std::vector<StratumThickness> thickness; // by subdomain id
  // Sizes refined because they could not resolve a stratum (facet distance
  // above a fifth of its thickness, facet size above four times): one message
  // per stratum and size, with its thickness, the size requested and used.
  std::vector<std::string> refined_requested;  // the user's sizes
  std::vector<std::string> refined_defaults;   // derived defaults
  double expected_vertices = 0;  // expected_vertex_count: what the sizes call for, roughly
};
// Pieces of a stratum thinner than the plan's facet distance there (a wedge
// between two faults inside one stratum, which the thin-layer rule, measuring
// whole strata, does not see), where the mesh cannot separate the two
// surfaces: a warning per stratum and pair of surfaces where such thickness
// samples make at least 1 percent of its boundary; the thinnest for its
// facet distance first.
std::vector<std::string> thin_pieces(const SurfaceComplex& complex, const SurfaceIndex& index,
                                     const std::vector<ThicknessSample>& samples, const SizingPlan& plan);

// The vertices a mesh with the plan's cell and facet sizes has, roughly
// (from the strata's volumes and the surfaces' areas; curved surfaces, whose
// facet distance asks for more, and --grade are not counted): the scale of the
// refinement's default budget (MeshOptions::vertex_budget).
double expected_vertex_count(const SurfaceComplex& complex, const SizingPlan& plan);

// Throws RejectedError for unknown names, non-positive sizes and, with
// strict_sizes, for a requested size that cannot resolve a stratum.
SizingPlan plan_sizes(const SurfaceComplex& complex, const MeshOptions& options,
                      std::vector<StratumThickness> thickness);

// The places that make meshing hard, found before it (geo-validate's checks of
// feature corners, near-tangent junctions and short feature edges), each with
// its location, surfaces and the size it forces; geo-mesh warns with them.
constexpr std::size_t kHardPlacesListed = 3;  // per kind, the worst; the rest are counted
struct HardPlaces {
  // Warnings, one per kind of place: the count, the worst places and what
  // they do to the mesh (close curves the mesh resolves: one in all).
  std::vector<std::string> messages;
  std::vector<std::string> notes;  // every place, one each (-v)
  // The places that can keep CGAL's protection from finishing (small-angle
  // corners, close curves), in a line for a stop message; empty when none.
  std::string protection_summary;
  double closest_curves = std::numeric_limits<double>::infinity();  // smallest gap of close curves
  // Where the input's own angles bound the tetrahedra (small-angle corners,
  // near-tangent junctions): a centre and the distance within which the two
  // curves or surfaces are closer than the size there.
  struct Zone {
    Point centre;
    double radius;
  };
  std::vector<Zone> angle_bound;
  bool bounds_angles_at(const Point& p) const;
};
HardPlaces hard_places(const SurfaceComplex& complex, const SizingPlan& plan);

// Checks a complex can be meshed: every part labelled, ids in range.
// Throws RejectedError naming the surface.
void check_meshable(const SurfaceComplex& complex);

// ---------------------------------------------------------------------------
// Meshing.

struct MeshPhase {
  std::string name;      // "protection", "refinement", "odt", ...
  double seconds = 0;
  std::size_t vertices = 0;
  std::size_t cells = 0;  // cells in the complex after the phase
  std::string outcome;    // optimiser return code, or empty
};

struct MeshResult {
  TetMesh mesh;
  SizingPlan sizing;
  std::vector<MeshPhase> phases;
  std::size_t cgal_patches = 0;   // after detect_features
  std::size_t feature_curves = 0;
  std::size_t flipped_tetrahedra = 0;  // negatively oriented ones swapped on output
  ImproveReport improvement;           // of the sliver removal, when it ran
  FidelityReport fidelity;             // volumes per stratum against the input, distances
  double min_dihedral = 0, max_dihedral = 0;  // degrees
  std::size_t below_5_degrees = 0, below_10_degrees = 0;  // tetrahedra with a smaller dihedral angle
  std::size_t below_5_at_hard_places = 0;  // of those under 5, centroids where the input's angles bound them
  double seconds = 0;
};

// The longest time limit taken (seconds; about 30 years): past it a limit is a typo.
constexpr double kLongestTimeLimit = 1e9;
// Throws Error (a usage error, exit 2) naming the option whose value is out
// of its range: the ranges where CGAL's refinement is known to end (facet
// angle at most 30 degrees, radius-edge bound at least 2), positive finite
// sizes, angles in degrees, limits of 0 (none) or more. The sizes against the
// model are checked by plan_sizes. mesh_complex calls it first; geo-mesh
// before it reads its input.
void check_mesh_options(const MeshOptions& options);

// Meshes the complex. Warnings (refined sizes, a stratum whose mesh volume is
// off by more than 1 percent) go to `warn` as they happen; detail to `note`.
// Throws RejectedError when the input cannot be meshed or a guard stops the
// mesher (nothing is returned then). Checks of a mesh against its input:
// check_fidelity and compute_quality (quality.hpp).
MeshResult mesh_complex(const SurfaceComplex& complex, const MeshOptions& options,
                        const ProgressCallback& progress = {}, const MessageCallback& warn = {},
                        const MessageCallback& note = {});

}  // namespace geotet
