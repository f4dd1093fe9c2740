// Step 1 of the method: is the model a valid surface complex? No surface
// intersects itself, two surfaces are disjoint or share a subset of their
// border edges, no isolated points; plus the features that will hurt meshing.
// Every decision that makes a model invalid uses CGAL's exact predicates.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "geotet/model.hpp"
#include "geotet/progress.hpp"

namespace geotet {

enum class Severity { error, warning, info };
const char* to_string(Severity severity);

// The checks, in the order they are reported: errors, warnings, information.
enum class Check {
  self_intersection,     // two triangles of one surface meet beyond what they share
  surface_intersection,  // two triangles of different surfaces meet beyond what they share
  t_junction,            // a vertex inside an edge: borders not shared exactly
  degenerate_triangle,   // repeated vertex or zero area (exactly collinear)
  duplicate_triangle,    // same three vertices as another triangle
  non_manifold_edge,     // three or more triangles of ONE surface at an edge
  non_orientable,        // a surface that cannot be oriented coherently
  isolated_vertex,       // a vertex no triangle uses
  near_gap,              // a free border within the gap tolerance of another surface, not welded
  non_manifold_vertex,   // the triangles of one surface around a vertex form several fans
  short_edge,            // an edge far shorter than the median edge
  short_feature_edge,    // the same on a feature curve (junction, free border, part border)
  near_tangent,          // two surfaces meeting at an edge at a dihedral angle below the limit
  feature_corner,        // two feature curves meeting at a vertex at an angle below the limit
  close_curves,          // two feature curves (not meeting at a corner) closer than the curve distance
  free_border,           // a chain of edges used by one triangle only (fault tip or leak)
};
constexpr std::size_t kCheckCount = static_cast<std::size_t>(Check::free_border) + 1;
const char* to_string(Check check);  // "self-intersection", ...
Severity severity_of(Check check);

struct ValidateOptions {
  double gap_tolerance = 1e-4;     // near gaps: relative to the bounding-box diagonal
  double short_edge_ratio = 1e-2;  // short edges: relative to the median edge length
  double tangent_angle = 5.0;      // near-tangent junctions: degrees
  double corner_angle = 5.0;       // small-angle feature corners: degrees
  double curve_distance = 0;       // close feature curves: absolute; 0: half the median edge length
  // Problems kept per check (all are counted), so that a hopeless model cannot exhaust memory.
  std::size_t max_stored = 1'000'000;
  // Only the checks of edges, vertices and feature curves, without the
  // triangle pairs and near gaps (the costly part): what geo-mesh looks at
  // before meshing, on a complex geo-validate has passed.
  bool topology_only = false;
};

// A triangle of the complex, named for the user.
struct TriangleSite {
  std::uint32_t surface = 0;
  std::uint32_t part = 0;
  std::uint32_t index = 0;     // within the part
  std::uint32_t triangle = 0;  // within the surface, over all its parts in order
  std::uint32_t line = 0;      // line of the source file, 0 when unknown
};

struct Problem {
  std::vector<std::uint32_t> surfaces;  // involved surfaces, most relevant first
  std::vector<TriangleSite> triangles;
  std::vector<std::array<std::uint32_t, 2>> edges;  // vertex ids
  std::vector<std::uint32_t> vertices;
  Point where{0, 0, 0};  // a coordinate to look at
  double value = 0;      // check-dependent: length, gap, angle in degrees, fan count
  std::string detail;    // check-dependent kind: "crossing", "point", "repeated vertex", ...
};

struct CheckResult {
  Check check = Check::self_intersection;
  std::size_t count = 0;          // problems found
  std::vector<Problem> problems;  // the first ValidateOptions::max_stored of them
};

// Intersecting triangle pairs between two surfaces (a == b: self-intersections).
struct IntersectionSummary {
  std::uint32_t a = 0, b = 0;
  std::size_t pairs = 0;
  std::size_t crossing = 0;     // a segment through the inside of both triangles
  std::size_t points = 0;       // a single point (often a crossing curve passing through edges)
  std::size_t touching = 0;     // a segment on the border of one of them (unwelded contact)
  std::size_t overlapping = 0;  // coplanar overlap with an area
  double length = 0;            // of the intersection segments
};

// Free-border vertices of surface `a` within the tolerance of surface `b`.
struct GapSummary {
  std::uint32_t a = 0, b = 0;
  std::size_t vertices = 0;
  double max_gap = 0;
};

struct FreeBorderSummary {
  std::uint32_t surface = 0;
  std::size_t chains = 0, edges = 0;
  double length = 0;
};

struct ValidationReport {
  std::size_t surfaces = 0, triangles = 0, vertices = 0, edges = 0;
  Point box_min{0, 0, 0}, box_max{0, 0, 0};
  double diagonal = 0;
  double median_edge = 0;
  double gap_tolerance = 0;  // absolute
  double short_edge = 0;     // absolute
  ValidateOptions options;
  std::array<CheckResult, kCheckCount> checks;
  std::vector<IntersectionSummary> intersections;
  std::vector<GapSummary> gaps;
  std::vector<FreeBorderSummary> free_borders;

  const CheckResult& operator[](Check c) const { return checks[static_cast<std::size_t>(c)]; }
  CheckResult& operator[](Check c) { return checks[static_cast<std::size_t>(c)]; }
  std::size_t count(Severity severity) const;
  // A valid surface complex: no errors (and, when strict, no warnings either).
  bool passed(bool strict) const;
};

// Runs every check. Cost: sorting, plus CGAL's box_intersection_d over the
// triangles' bounding boxes, with exact predicates only on candidate pairs.
ValidationReport validate_complex(const SurfaceComplex& complex, const ValidateOptions& options = {},
                                  const ProgressCallback& progress = {});

// The report for people: a summary line per check, then the first `max_listed`
// problems of each check that found any (validate_report.cpp).
void write_validation_text(std::ostream& out, const SurfaceComplex& complex, const ValidationReport& report,
                           bool strict, std::size_t max_listed = 10);
// The same as JSON; problems listed up to `max_listed` per check.
void write_validation_json(std::ostream& out, const SurfaceComplex& complex, const ValidationReport& report,
                           bool strict, std::size_t max_listed = std::numeric_limits<std::size_t>::max());
// The offending triangles, edges and vertices for a viewer: .vtp (cell data
// "check" with the check's code, field data "check_names") or .obj (a group
// per check). Written atomically; throws Error.
void write_problems_file(const std::string& path, const SurfaceComplex& complex, const ValidationReport& report);

// "surface 'h1' triangle 12 (model.ts:345)"
std::string describe(const SurfaceComplex& complex, const TriangleSite& site);

}  // namespace geotet
