// geo-conform's library call: the steps in order (clean, extend, intersect,
// clip, trim), what is left measured for the report, and the result judged by
// geo-validate's checks before anything is returned.
#include "geotet/conform.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "conform_steps.hpp"
#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/text_reader.hpp"
#include "geotet/topology.hpp"
#include "geotet/validate.hpp"

namespace geotet {

double Box::diagonal() const { return distance(min, max); }

const char* to_string(Wall wall) {
  switch (wall) {
    case Wall::east: return "east";
    case Wall::west: return "west";
    case Wall::north: return "north";
    case Wall::south: return "south";
    case Wall::top: return "top";
    case Wall::bottom: return "bottom";
  }
  return "?";
}
int wall_axis(Wall wall) { return static_cast<int>(wall) / 2; }
int wall_side(Wall wall) { return static_cast<int>(wall) % 2 == 0 ? 1 : -1; }

Box parse_box(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ',')) {
    const std::string_view word = trim(item);
    double v = 0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), v);
    if (word.empty() || error != std::errc() || end != word.data() + word.size() || !std::isfinite(v))
      throw Error(option, "'" + item + "' is not a finite number (give XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX or 'auto')");
    values.push_back(v);
  }
  if (values.size() != 6)
    throw Error(option, "'" + text + "' has " + std::to_string(values.size()) +
                            " numbers; give six: XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX (or 'auto')");
  Box box;
  for (int a = 0; a < 3; ++a) {
    const std::string axis(1, "xyz"[a]);
    box.min[a] = std::min(values[a], values[a + 3]);
    box.max[a] = std::max(values[a], values[a + 3]);
    if (!(box.max[a] > box.min[a]))
      throw Error(option, "the box is flat in " + axis + ": give two different " + axis + " values");
  }
  return box;
}

namespace {

using conform::Sheet;
using conform::to_complex;
using conform::Work;
using Clock = std::chrono::steady_clock;

Box bounding_box(const std::vector<Point>& vertices) {
  Box box;
  box.min = box.max = vertices.front();
  for (const Point& p : vertices)
    for (int a = 0; a < 3; ++a) {
      box.min[a] = std::min(box.min[a], p[a]);
      box.max[a] = std::max(box.max[a], p[a]);
    }
  return box;
}

// The box given as a closed surface: it must be an axis-aligned box, every
// vertex on the boundary of its bounding box.
Box box_from_surface(const SurfaceComplex& surface, const std::string& label) {
  if (surface.vertices.empty()) throw RejectedError(label, "the box surface has no vertices");
  const Box box = bounding_box(surface.vertices);
  for (std::size_t v = 0; v < surface.vertices.size(); ++v) {
    const Point& p = surface.vertices[v];
    bool on_wall = false;
    for (int a = 0; a < 3; ++a) on_wall = on_wall || p[a] == box.min[a] || p[a] == box.max[a];
    if (!on_wall)
      throw RejectedError(label, "vertex " + std::to_string(v + 1) + " at " + format_point(p) +
                                     " is not on the walls of the surface's bounding box: geo-conform takes an "
                                     "axis-aligned box only; give it with --box");
  }
  for (int a = 0; a < 3; ++a)
    if (!(box.max[a] > box.min[a])) throw RejectedError(label, "the box surface is flat");
  // Every triangle in a wall plane, and together they cover the six walls once.
  double area = 0;
  for (const Surface& s : surface.surfaces)
    for (const Part& part : s.parts)
      for (const Triangle& t : part.triangles) {
        const Point &p = surface.vertices[t[0]], &q = surface.vertices[t[1]], &r = surface.vertices[t[2]];
        bool in_wall = false;
        for (int a = 0; a < 3; ++a)
          for (double plane : {box.min[a], box.max[a]})
            in_wall = in_wall || (p[a] == plane && q[a] == plane && r[a] == plane);
        if (!in_wall)
          throw RejectedError(label, "triangle " + format_point(p) + ", " + format_point(q) + ", " + format_point(r) +
                                         " of surface '" + s.name +
                                         "' is in no wall of the box: geo-conform takes an "
                                         "axis-aligned box only; give it with --box");
        area += 0.5 * norm(area_normal(p, q, r));
      }
  const Point size = box.max - box.min;
  const double walls = 2 * (size[0] * size[1] + size[1] * size[2] + size[2] * size[0]);
  if (std::abs(area - walls) > 1e-9 * walls)
    throw RejectedError(label, "the box surface's area is " + std::to_string(area) + ", its box's walls' " +
                                   std::to_string(walls) + ": it does not cover the box's six walls once");
  return box;
}

// An input surface lying in one wall plane: the box's own wall replaces it.
int wall_of(const Work& work, const Sheet& sheet, const Box& box) {
  for (int w = 0; w < kWallCount; ++w) {
    const int axis = wall_axis(static_cast<Wall>(w));
    const double plane = wall_side(static_cast<Wall>(w)) > 0 ? box.max[axis] : box.min[axis];
    bool all = !sheet.triangles.empty();
    for (const Triangle& t : sheet.triangles)
      for (std::uint32_t v : t) all = all && work.vertices[v][axis] == plane;
    if (all) return w;
  }
  return -1;
}

double smallest_angle_degrees(const Point& a, const Point& b, const Point& c) {
  const Point p[3] = {a, b, c};
  double smallest = 180;
  for (int k = 0; k < 3; ++k) {
    const Point u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
    const double angle = std::atan2(norm(cross(u, v)), dot(u, v)) * 180.0 / M_PI;
    smallest = std::min(smallest, angle);
  }
  return smallest;
}

// What is left after the steps: free borders, crossings, needles.
void measure_result(const Work& work, double needle_angle, ConformReport& report) {
  std::vector<Triangle> all;
  std::vector<std::uint32_t> sheet_of;
  for (std::uint32_t s = 0; s < work.sheets.size(); ++s)
    for (const Triangle& t : work.sheets[s].triangles) {
      all.push_back(t);
      sheet_of.push_back(s);
      const Point &a = work.vertices[t[0]], &b = work.vertices[t[1]], &c = work.vertices[t[2]];
      if (smallest_angle_degrees(a, b, c) < needle_angle) ++report.surfaces[s].needles;
    }
  const EdgeMap edges(all);
  std::map<std::pair<std::uint32_t, std::uint32_t>, CrossingCurve> crossings;
  std::vector<std::vector<std::array<std::uint32_t, 2>>> free_edges(work.sheets.size());
  edges.for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
    const double length = distance(work.vertices[first->lo], work.vertices[first->hi]);
    if (last - first == 1) {
      free_edges[sheet_of[first->triangle]].push_back({first->lo, first->hi});
      return;
    }
    std::vector<std::uint32_t> sheets;
    for (const EdgeUse* u = first; u != last; ++u) sheets.push_back(sheet_of[u->triangle]);
    std::sort(sheets.begin(), sheets.end());
    sheets.erase(std::unique(sheets.begin(), sheets.end()), sheets.end());
    for (std::size_t i = 0; i < sheets.size(); ++i)
      for (std::size_t j = i + 1; j < sheets.size(); ++j) {
        CrossingCurve& c = crossings[{sheets[i], sheets[j]}];
        c.a = work.sheets[sheets[i]].name;
        c.b = work.sheets[sheets[j]].name;
        ++c.edges;
        c.length += length;
      }
  });
  for (auto& [key, curve] : crossings) report.crossings.push_back(curve);
  for (std::size_t s = 0; s < work.sheets.size(); ++s) {
    if (free_edges[s].empty()) continue;  // most sheets: no array of every vertex for them
    SurfaceChanges& change = report.surfaces[s];
    DisjointSets chains(work.vertices.size());
    for (const auto& e : free_edges[s]) {
      chains.join(e[0], e[1]);
      change.free_border_length += distance(work.vertices[e[0]], work.vertices[e[1]]);
    }
    std::vector<std::uint32_t> roots;
    for (const auto& e : free_edges[s]) roots.push_back(chains.find(e[0]));
    std::sort(roots.begin(), roots.end());
    change.free_border_chains = static_cast<std::size_t>(std::unique(roots.begin(), roots.end()) - roots.begin());
    change.free_border_where = work.vertices[free_edges[s].front()[0]];
  }
}

// Whether sheet `s`, cut to the box, crosses itself or folds onto itself (geo-validate's checks, on it alone).
bool crosses_itself_in_box(const Work& work, std::size_t s, const Box& box) {
  Work alone;
  alone.vertices = work.vertices;
  alone.sheets.push_back(work.sheets[s]);
  std::vector<SurfaceChanges> ignored(1);
  conform::clip_to_box(alone, box, 0, ignored);
  conform::clean(alone, 0, ignored);
  conform::compact(alone);
  if (alone.sheets.front().triangles.empty()) return false;
  const ValidationReport check = validate_complex(to_complex(alone));
  return check[Check::self_intersection].count + check[Check::non_manifold_edge].count > 0;
}

// Each sheet extended to the walls along its tangent plane; where that
// makes it cross itself inside the box (two strips of a folded or pointed
// sheet meeting), straight along the walls' normals instead.
// `prism` marks the sheets extended along the normals, and is kept for a later call.
void extend_sheets_to_walls(Work& work, const Box& box, double distance_limit, double overshoot, ConformReport& report,
                            std::vector<char>& prism) {
  prism.resize(work.input_sheets(), 0);
  for (std::size_t s = 0; s < work.input_sheets(); ++s) {
    if (prism[s]) {
      conform::extend_to_walls(work, s, box, distance_limit, overshoot, conform::WallDirection::normal,
                               report.surfaces[s]);
      continue;
    }
    const std::size_t vertices = work.vertices.size();
    const std::vector<Triangle> triangles = work.sheets[s].triangles;
    const SurfaceChanges before = report.surfaces[s];
    conform::extend_to_walls(work, s, box, distance_limit, overshoot, conform::WallDirection::tangent,
                             report.surfaces[s]);
    if (work.sheets[s].triangles.size() == triangles.size()) continue;
    const bool tangent_crosses = crosses_itself_in_box(work, s, box);
    const std::size_t tangent_short = conform::left_short_of_walls(work, s, box, distance_limit, overshoot);
    if (!tangent_crosses && tangent_short == 0) continue;
    // Try the prism, and keep whichever does not cross itself and leaves less short of the walls.
    Work prism_work;
    prism_work.vertices.assign(work.vertices.begin(), work.vertices.begin() + static_cast<std::ptrdiff_t>(vertices));
    prism_work.sheets = {work.sheets[s]};
    prism_work.sheets.front().triangles = triangles;
    SurfaceChanges prism_change = before;
    conform::extend_to_walls(prism_work, 0, box, distance_limit, overshoot, conform::WallDirection::normal,
                             prism_change);
    const bool prism_crosses = crosses_itself_in_box(prism_work, 0, box);
    const std::size_t prism_short = conform::left_short_of_walls(prism_work, 0, box, distance_limit, overshoot);
    if (prism_crosses || (!tangent_crosses && prism_short >= tangent_short)) continue;
    work.vertices = std::move(prism_work.vertices);
    work.sheets[s].triangles = std::move(prism_work.sheets.front().triangles);
    report.surfaces[s] = prism_change;
    prism[s] = 1;
    report.warnings.push_back("surface '" + work.sheets[s].name +
                              "': extended to the walls along their normals, not along its tangent plane (which " +
                              (tangent_crosses ? std::string("made it cross itself") : std::string("left gaps")) + ")");
  }
}

// The first error geo-validate finds in the result, located, as a sentence.
std::string first_error(const SurfaceComplex& complex, const ValidationReport& validation) {
  for (const CheckResult& check : validation.checks) {
    if (severity_of(check.check) != Severity::error || check.count == 0) continue;
    std::string text = std::to_string(check.count) + " " + to_string(check.check) + " problem(s)";
    if (!check.problems.empty()) {
      const Problem& p = check.problems.front();
      text += ", the first at " + format_point(p.where);
      if (!p.surfaces.empty()) {
        text += " (";
        for (std::size_t i = 0; i < p.surfaces.size(); ++i)
          text += (i ? ", '" : "'") + complex.surfaces[p.surfaces[i]].name + "'";
        text += ")";
      }
    }
    return text;
  }
  return "no error";
}

}  // namespace

ConformResult conform_surfaces(const SurfaceComplex& input, const ConformOptions& options,
                               const ProgressCallback& progress) {
  if (input.vertices.empty()) throw RejectedError("", "the input has no vertices");
  ConformReport report;
  auto t0 = Clock::now();
  Work work;
  auto lap = [&](const std::string& step) {
    const auto now = Clock::now();
    report.timings.emplace_back(step, std::chrono::duration<double>(now - t0).count());
    t0 = now;
  };

  // The box.
  if (options.box)
    report.box = *options.box;
  else if (options.box_surface)
    report.box = box_from_surface(*options.box_surface, options.box_surface_label);
  else if (options.box_auto)
    report.box = bounding_box(input.vertices);
  else
    throw Error("--box", "no box given: give --box XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX, --box auto or --box-surface FILE");
  const Box& box = report.box;
  for (int a = 0; a < 3; ++a)
    if (!(box.max[a] > box.min[a]))
      throw RejectedError("--box auto", "the surfaces' bounding box is flat in " + std::string(1, "xyz"[a]) +
                                            ": give the box with --box");
  const double diagonal = box.diagonal();
  report.input_precision = conform::float32_spacing(input.vertices);
  report.extend = options.extend >= 0 ? options.extend : options.extend_fraction * diagonal;
  report.trim = options.trim >= 0 ? options.trim : options.trim_fraction * diagonal;
  report.snap = options.snap >= 0 ? options.snap : std::max(options.snap_fraction * diagonal, 0.0);
  // Past the wall or surface a border is extended to: enough to cross it
  // cleanly, well within the trim distance (what dangles is trimmed).
  report.overshoot = std::max({1e-3 * diagonal, 4 * report.snap, 1e-9 * diagonal});
  if (report.trim > 0) report.overshoot = std::min(report.overshoot, 0.25 * report.trim);
  const double trim_distance = std::max(report.trim, 2 * report.overshoot);
  report.min_cell = options.min_cell >= 0 ? options.min_cell : report.trim * report.trim * report.trim;

  // The working model: input surfaces as sheets, then the six walls.
  work.vertices = input.vertices;
  int top = -1;
  for (const Surface& surface : input.surfaces) {
    for (int w = 0; w < kWallCount; ++w)
      if (surface.name == to_string(static_cast<Wall>(w)))
        throw RejectedError("surface '" + surface.name + "'",
                            "an input surface has the name of a wall of the box; rename it (the walls are east, "
                            "west, north, south, top and bottom)");
    Sheet sheet;
    sheet.name = surface.name;
    sheet.kind = surface.kind;
    sheet.source = surface.source;
    for (const Part& part : surface.parts)
      sheet.triangles.insert(sheet.triangles.end(), part.triangles.begin(), part.triangles.end());
    if (surface.name == options.top) top = static_cast<int>(work.sheets.size());
    work.sheets.push_back(std::move(sheet));
  }
  if (!options.top.empty() && top < 0)
    throw Error("--top", "no surface is named '" + options.top + "'; the surfaces are named in the input");
  for (std::size_t s = 0; s < work.sheets.size(); ++s) {
    SurfaceChanges change;
    change.name = work.sheets[s].name;
    change.source = work.sheets[s].source;
    change.triangles_in = work.sheets[s].triangles.size();
    change.area_in = conform::sheet_area(work, work.sheets[s]);
    report.surfaces.push_back(change);
  }
  // Input walls are replaced by the box's own.
  for (std::size_t s = 0; s < work.sheets.size(); ++s) {
    const int w = wall_of(work, work.sheets[s], box);
    if (w < 0) continue;
    report.warnings.push_back("surface '" + work.sheets[s].name + "' lies in the " + to_string(static_cast<Wall>(w)) +
                              " wall of the box: the box's wall replaces it");
    report.surfaces[s].area_clipped = report.surfaces[s].area_in;
    work.sheets[s].triangles.clear();
  }
  for (int w = 0; w < kWallCount; ++w) {
    Sheet wall;
    wall.name = to_string(static_cast<Wall>(w));
    wall.kind = SurfaceKind::boundary;
    wall.wall = w;
    work.sheets.push_back(std::move(wall));
    SurfaceChanges change;
    change.name = to_string(static_cast<Wall>(w));
    change.source = "box";
    report.surfaces.push_back(change);
  }
  if (!input.subdomains.empty())
    report.warnings.push_back("the input's subdomains and side pairs are dropped: label the result with geo-label");

  geotet::report(progress, "clean");
  conform::clean(work, report.snap, report.surfaces);
  conform::remove_bubbles(work, trim_distance, report.surfaces);
  conform::fill_holes(work, 20, report.surfaces);
  lap("clean");
  geotet::report(progress, "extend");
  std::vector<char> prism;
  extend_sheets_to_walls(work, box, report.extend, report.overshoot, report, prism);
  conform::extend_to_surfaces(work, report.extend, report.overshoot, report.surfaces);
  extend_sheets_to_walls(work, box, report.extend, report.overshoot, report, prism);
  conform::clean(work, 0, report.surfaces, nullptr, false);  // strips over very short border edges can be flat
  lap("extend");
  geotet::report(progress, "clip");
  conform::clip_to_box(work, box, report.overshoot, report.surfaces);
  conform::clean(work, 0, report.surfaces, nullptr, false);  // a cut through a vertex repeats it
  lap("clip");
  geotet::report(progress, "intersect");
  conform::intersect(work, report.surfaces);
  // Exact intersection points rounded to doubles can land an ulp apart where
  // the exact ones are equal (a crossing through a vertex): weld those.
  conform::clean(work, 1e-12 * diagonal, report.surfaces, &box, false);
  lap("intersect");
  geotet::report(progress, "walls");
  if (const std::size_t added = conform::build_walls(work, box))
    report.warnings.push_back(std::to_string(added) +
                              " point(s) added on the walls where the traces of two surfaces cross without a shared "
                              "vertex (rounding); geo-validate's check below decides whether that is harmless");
  conform::clip_below_top(work, top, report.surfaces);
  lap("walls");
  geotet::report(progress, "trim");
  conform::trim(work, trim_distance, report.surfaces);
  lap("trim");
  if (report.min_cell > 0) {
    geotet::report(progress, "cells");
    if (conform::merge_small_cells(work, report.min_cell, report.surfaces) > 0)
      conform::trim(work, trim_distance, report.surfaces);  // a merge can leave a piece dangling
    lap("cells");
  }
  conform::compact(work);

  for (std::size_t s = 0; s < work.sheets.size(); ++s) {
    SurfaceChanges& change = report.surfaces[s];
    change.triangles_out = work.sheets[s].triangles.size();
    change.area_out = conform::sheet_area(work, work.sheets[s]);
    change.removed = change.triangles_out == 0;
    if (change.removed && s < work.input_sheets())
      report.warnings.push_back("surface '" + change.name + "' has nothing left inside the box");
  }
  measure_result(work, options.needle_angle, report);
  report.vertices_out = work.vertices.size();
  for (const Sheet& sheet : work.sheets) report.triangles_out += sheet.triangles.size();

  ConformResult result;
  result.complex = to_complex(work);
  geotet::report(progress, "check");
  ValidateOptions check;
  const ValidationReport validation = validate_complex(result.complex, check);
  lap("check");
  if (validation.count(Severity::error) > 0)
    throw RejectedError("",
                        "the conformed surfaces are not a valid complex: " + first_error(result.complex, validation) +
                            "; try a larger --snap or --trim, or fix the input surfaces there");
  result.report = std::move(report);
  return result;
}

}  // namespace geotet
