// Mesh improvement of our own, after CGAL's optimisers, in two stages.
//
// The bulk: rounds of flips (edge removals and 2-3 flips inside a stratum
// that raise the worst radius ratio of the tetrahedra they replace) and
// smoothing, each vertex moved towards its optimal-Delaunay (ODT) point
// within its freedom (below) where its star's mean radius ratio rises and its
// worst does not fall; vertices that share no tetrahedron move together, in
// parallel, and the flips run in parallel in blocks of consecutive vertices,
// with the same result on any number of threads.
//
// Then sliver removal: CGAL 5.5's perturber
// and exuder leave tetrahedra with dihedral angles of 1 to 4 degrees (facts.md),
// mostly where a stratum's wedge meets a surface or leans on a feature curve.
// In the spirit of Klingner and Shewchuk's mesh improvement: topological flips
// (edge removal, 2-3 face flips) inside a stratum and vertex smoothing that
// moves a vertex freely inside its stratum, within its plane on a flat surface
// (or back onto a curved one) and along a straight feature curve, edge
// contraction that removes a vertex inside a stratum, and edge splits that add
// one (for slivers that lean on two fixed vertices of a feature curve, which
// CGAL's parallel mesher leaves more of). Surfaces,
// curves and subdomain labels are kept: the triangles and edges of the mesh
// keep their connectivity, and no tetrahedron changes stratum; but for one
// case: a flat tetrahedron on a surface (two of its faces surface triangles,
// its height over them at most a millionth of its size) goes, and the two
// triangles become its other two faces, on the same four surface vertices
// (CGAL's parallel mesher leaves these, and no other flip can take them out).
#pragma once

#include <atomic>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>

#include "geotet/progress.hpp"
#include "geotet/tet_mesh.hpp"

namespace geotet {

class SurfaceIndex;

struct ImproveOptions {
  // Degrees: tetrahedra with a dihedral angle under target_angle or over
  // max_angle are worked on, both objectives on a par (the minimum alone
  // left two 177-degree tetrahedra on the bundled example). With the bulk
  // stage before it, 160 holds on every testdata model but hardcorner and on
  // RING A1 and A2 (bench/bench_bulk.sh).
  double target_angle = 12;
  double max_angle = 160;
  // Passes over the slivers; they stop early when nothing improves. Measured on
  // the faulted model with defaults: 30 passes left 10.4 degrees, 100 left 11.3,
  // for 0.3 s more (each pass visits only the tetrahedra below the target).
  int max_passes = 100;
  // Rounds of the bulk stage, before the sliver removal: flips of the
  // tetrahedra with a radius ratio under 0.6 (0.7 in the last two), then a
  // sweep of smoothing over every vertex that may move (0: none). Measured with default sizes, two
  // threads (bench/results/bulk-2026-12-20.md): radius ratio p5 / median on
  // RING A1 0.39 / 0.68 -> 0.48 / 0.71, on the faulted model 0.38 / 0.67 ->
  // 0.46 / 0.70, for -9 to +45 percent time per model in one run (noise about
  // 30 percent); at size 250 on A1 0.66 / 0.85. Three since the moves may
  // lower a star's worst radius ratio (improve.cpp, kBulkFloor): with the
  // default grading, layercake's median 0.843 in two, 0.851 in three.
  int smoothing_sweeps = 3;
  // Vertices per block of the bulk's parallel flips (improve.cpp,
  // flip_for_bulk); a mesh with no more vertices flips on one thread. The
  // blocks decide which flips are made, not the threads. On RING A1 at cell
  // size 160, 149k vertices, one sweep's flips left to one thread: 8192 31
  // percent, 16384 20, 32768 10. Tests set it small to reach the blocks.
  std::uint32_t flip_block_vertices = 32768;
  // The point the mesh's coordinates are measured from: the input surfaces
  // are queried at a mesh point plus `origin`. geo-mesh improves CGAL's
  // mesh in CGAL's frame, near the origin, and moves it back after, so that
  // a model at UTM coordinates gets the decisions of the same model at the
  // origin rather than those its coordinates' rounding makes.
  Point origin{0, 0, 0};
  // Set from outside (a time limit): improve_mesh throws ImproveStopped
  // between two operations, the mesh half improved; may be null.
  const std::atomic<bool>* stop = nullptr;
  // Where the stage and its steps are published for a progress line; may be null.
  LiveCounts* live = nullptr;
};
struct ImproveStopped {};

struct ImproveReport {
  std::size_t slivers_before = 0, slivers_after = 0;  // tetrahedra with an angle past the target
  double min_dihedral_before = 0, min_dihedral_after = 0;
  double max_dihedral_before = 0, max_dihedral_after = 0;
  std::size_t edge_removals = 0, face_flips = 0, vertex_moves = 0, edge_contractions = 0, edge_splits = 0;
  // Flat tetrahedra on a surface taken out by moving the surface's
  // diagonal under them (counted among the edge removals).
  std::size_t flat_on_surfaces = 0;
  int passes = 0;
  std::size_t bulk_moves = 0, bulk_edge_removals = 0, bulk_face_flips = 0;
  std::size_t bulk_block_flips = 0;  // of the bulk's flips, those made in the parallel blocks
  int bulk_sweeps = 0;
  // Wall seconds of the steps, for -v and bench/: the setup (adjacency,
  // vertex freedoms), the bulk's flips and its smoothing, the sliver passes.
  double setup_seconds = 0, bulk_flip_seconds = 0, smoothing_seconds = 0, sliver_seconds = 0;
};

// Improves `mesh` in place. Vertices on a surface triangle of the mesh are
// kept on the input surface of that triangle's ref (1-based surface index of
// the complex behind `surfaces`); pass null to keep them fixed.
// Deterministic: the same mesh gives the same result.
ImproveReport improve_mesh(TetMesh& mesh, const SurfaceIndex* surfaces, const ImproveOptions& options = {});

// Radius ratio 3r/R of a tetrahedron (1 regular), signed like its volume.
double tet_radius_ratio(const Point& p0, const Point& p1, const Point& p2, const Point& p3);
// Minimum dihedral angle of a tetrahedron in degrees; negative when it is not
// positively oriented (or flat).
double min_dihedral_angle(const Point& p0, const Point& p1, const Point& p2, const Point& p3);
// The smallest and the largest dihedral angle; {-1, 180} when it is not
// positively oriented (or flat).
std::array<double, 2> dihedral_extremes(const Point& p0, const Point& p1, const Point& p2, const Point& p3);

}  // namespace geotet
