// geo-conform: from a modeller's surfaces to a valid surface complex. The
// surfaces are cleaned, extended to the box walls and to the surfaces they
// stop short of, intersected with each other and with the box (CGAL's
// autorefinement, exact predicates), clipped to the box (or below a
// topography), and the pieces that dangle past a surface they cross are
// trimmed. Every change is recorded in the report; nothing is changed
// silently. The result is judged by geo-validate's own checks.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "geotet/model.hpp"
#include "geotet/progress.hpp"

namespace geotet {

// An axis-aligned box.
struct Box {
  Point min{0, 0, 0};
  Point max{0, 0, 0};
  double diagonal() const;
};

// The six walls, in the order of their surfaces in the output: +x, -x, +y, -y, +z, -z.
enum class Wall { east, west, north, south, top, bottom };
constexpr int kWallCount = 6;
const char* to_string(Wall wall);
// The wall's axis (0 x, 1 y, 2 z) and side (+1 the maximum, -1 the minimum).
int wall_axis(Wall wall);
int wall_side(Wall wall);

struct ConformOptions {
  // The box; none with box_auto means the surfaces' bounding box.
  std::optional<Box> box;
  bool box_auto = false;
  // A closed surface used as the box instead (its bounding box, which it must fill: an axis-aligned box).
  std::optional<SurfaceComplex> box_surface;
  std::string box_surface_label;
  // The surface that is the top of the model where it lies inside the box (empty: the box's top wall).
  std::string top;
  // Distances; negative means "from the model" (a fraction of the box diagonal, below).
  double extend = -1;    // free borders this close to a wall or surface are extended to it
  double trim = -1;      // pieces dangling past a surface by less than this are removed
  double snap = -1;      // vertices closer than this are welded
  double min_cell = -1;  // cells of a smaller volume are merged into a neighbour (default: trim distance cubed)
  double extend_fraction = 0.03;
  double trim_fraction = 0.01;
  double snap_fraction = 1e-6;
  // Triangles with an angle below this (degrees) after conforming are reported as needles.
  double needle_angle = 0.1;
};

// One kind of change to one surface.
struct SurfaceChanges {
  std::string name;
  std::string source;
  std::size_t triangles_in = 0, triangles_out = 0;
  double area_in = 0, area_out = 0;
  // clean
  std::size_t degenerate_removed = 0, duplicates_removed = 0, holes_filled = 0, bubbles_removed = 0;
  double area_bubbles = 0;
  Point bubble_where{0, 0, 0};  // the first one's lowest corner
  std::size_t vertices_snapped = 0;
  double max_snap = 0;
  // extend
  std::size_t border_edges_extended = 0;
  double border_length_extended = 0, area_added = 0, max_extension = 0;
  Point extension_where{0, 0, 0};
  std::vector<std::string> extended_to;  // walls and surfaces, in order
  // intersect
  std::size_t triangles_split = 0;
  // clip
  double area_clipped = 0;
  // cells smaller than the minimum merged into a neighbour through this surface
  std::size_t cells_merged = 0;
  double area_merged = 0;
  Point merge_where{0, 0, 0};
  // trim
  std::size_t pieces_trimmed = 0;
  double area_trimmed = 0;
  Point trim_where{0, 0, 0};
  // left
  std::size_t free_border_chains = 0;
  double free_border_length = 0;
  Point free_border_where{0, 0, 0};
  std::size_t needles = 0;
  bool removed = false;  // nothing of it is left inside the box
};

// Where two surfaces cross, after conforming.
struct CrossingCurve {
  std::string a, b;
  std::size_t edges = 0;
  double length = 0;
};

struct ConformReport {
  Box box;
  double extend = 0, trim = 0, snap = 0, overshoot = 0, min_cell = 0;
  // Coordinates stored in single precision (Float32 exports): their spacing near the model.
  double input_precision = 0;
  std::vector<SurfaceChanges> surfaces;  // input surfaces first, then the walls
  std::vector<CrossingCurve> crossings;
  std::size_t triangles_out = 0, vertices_out = 0;
  std::vector<std::string> warnings;
  std::vector<std::pair<std::string, double>> timings;  // step, seconds
};

struct ConformResult {
  SurfaceComplex complex;
  ConformReport report;
};

// Throws RejectedError (exit 1, located) when the surfaces cannot be made a
// valid complex, Error for bad options.
ConformResult conform_surfaces(const SurfaceComplex& input, const ConformOptions& options,
                               const ProgressCallback& progress = {});

// "X0,Y0,Z0,X1,Y1,Z1" (either corner first); throws Error naming `option`.
Box parse_box(const std::string& text, const std::string& option);

void write_conform_text(std::ostream& out, const ConformReport& report);
void write_conform_json(std::ostream& out, const ConformReport& report);

}  // namespace geotet
