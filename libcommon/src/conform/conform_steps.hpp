// The steps of geo-conform over one working model: a shared vertex array and
// one triangle list per surface (the walls last). Each step is its own file;
// conform.cpp runs them in order and fills the report.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "geotet/conform.hpp"
#include "geotet/model.hpp"

namespace geotet::conform {

// The spatial hash of three integers (a grid cell), with the usual primes, in
// unsigned arithmetic: it wraps where signed arithmetic would overflow, which
// is undefined (UBSan found it on cells of random models in the soak).
inline std::size_t hash_cell(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  return static_cast<std::size_t>(x * 73856093u ^ y * 19349663u ^ z * 83492791u);
}
struct CellHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
    return hash_cell(static_cast<std::uint64_t>(c[0]), static_cast<std::uint64_t>(c[1]),
                     static_cast<std::uint64_t>(c[2]));
  }
};

struct Sheet {
  std::string name;
  SurfaceKind kind = SurfaceKind::unknown;
  std::string source;
  int wall = -1;  // 0..5 (Wall) for a wall of the box
  std::vector<Triangle> triangles;
};

struct Work {
  std::vector<Point> vertices;
  std::vector<Sheet> sheets;  // the input surfaces, then the six walls
  std::size_t input_sheets() const;
};

double triangle_area(const Work& work, const Triangle& t);
double sheet_area(const Work& work, const Sheet& sheet);

// clean.cpp: vertices closer than `snap` welded (the first one of a cluster
// stays), then triangles with a repeated vertex or exactly collinear ones and
// duplicated triangles removed, per surface.
// With a box, a cluster keeps a point on a wall plane if it has one; without
// `record` nothing is added to the report (a later pass after the steps'
// own rounding).
void clean(Work& work, double snap, std::vector<SurfaceChanges>& changes, const Box* box = nullptr, bool record = true);
// Closed pieces of a sheet smaller than `max_size` (their bounding-box
// diagonal) or thinner (their mean thickness, twice their volume over their
// area) removed: marching cubes leaves such bubbles where the field barely
// reaches the isovalue, or lies on a grid plane, and each would be a cell of
// its own that no mesh of the model's size can resolve.
void remove_bubbles(Work& work, double max_size, std::vector<SurfaceChanges>& changes);
// Small holes (closed free-border loops of at most `max_edges` edges inside
// a sheet that has another border, as marching cubes leaves them) filled by
// a fan around the loop's centroid: extended, a hole's border would cross
// the sheet itself.
void fill_holes(Work& work, std::size_t max_edges, std::vector<SurfaceChanges>& changes);
// The spacing of single-precision coordinates near the model when every
// coordinate is a float (Float32 exports), else 0.
double float32_spacing(const std::vector<Point>& vertices);

// extend.cpp: the free border of sheet `s` within `distance` of a wall
// (facing it) moved out to `overshoot` past the wall (past every wall it is
// close to, at a corner), along the sheet's tangent plane, or straight along
// the walls' normals (a prism: it cannot cross itself); then free borders
// whose outward tangent meets another surface within `distance`, to
// `overshoot` past it.
enum class WallDirection { tangent, normal };
void extend_to_walls(Work& work, std::size_t s, const Box& box, double distance, double overshoot,
                     WallDirection direction, SurfaceChanges& change);
// Free-border vertices of sheet `s` still inside the box, within `distance` of a wall.
std::size_t left_short_of_walls(const Work& work, std::size_t s, const Box& box, double distance, double overshoot);
void extend_to_surfaces(Work& work, double distance, double overshoot, std::vector<SurfaceChanges>& changes);

// intersect_cgal.cpp: every crossing of two sheets made into shared edges
// by CGAL's autorefinement; equal points are welded in the result. Throws
// RejectedError when CGAL cannot do it.
void intersect(Work& work, std::vector<SurfaceChanges>& changes);
// Triangles with a vertex of the model strictly inside one of their edges
// (exactly) split there: where a crossing runs along existing edges, CGAL
// 5.5's autorefinement can split one side of an edge and not the other.
// Returns the number of triangles split.
std::size_t repair_t_junctions(Work& work);
// Exactly collinear (a zero-area triangle).
bool exactly_collinear(const Point& a, const Point& b, const Point& c);

// trim.cpp: the sheets cut along the six wall planes and what lies outside
// removed (the cut points exactly on the planes); faces of any surface above
// the topography `top` (-1: none) removed. Then pieces of a sheet bounded by
// a free border and by other surfaces that reach less than `trim` past them
// removed, until none is left.
// Free-border vertices closer than `close_to_wall` to a wall are then moved onto it.
void clip_to_box(Work& work, const Box& box, double close_to_wall, std::vector<SurfaceChanges>& changes);
void clip_below_top(Work& work, int top, std::vector<SurfaceChanges>& changes);
void trim(Work& work, double trim, std::vector<SurfaceChanges>& changes);

// walls_cgal.cpp: each wall triangulated in its plane (a constrained
// Delaunay triangulation of its rectangle and of the sheets' traces on it:
// every border edge and vertex of a sheet that lies in the plane). Returns
// the number of points it had to add where two traces cross without a
// shared vertex (0 when the sheets conform).
std::size_t build_walls(Work& work, const Box& box);

// cells.cpp: the working model as a complex (one part per sheet; empty
// sheets left out); and cells smaller than `min_volume` merged into a
// neighbour by removing the largest part between them (never a wall, never
// towards the outside), a few rounds. Returns the number of parts removed.
SurfaceComplex to_complex(const Work& work);
std::size_t merge_small_cells(Work& work, double min_volume, std::vector<SurfaceChanges>& changes);

// Drops vertices no triangle uses (ids renumbered in first-use order).
void compact(Work& work);

}  // namespace geotet::conform
