// geo-conform's report: every change per surface, as text for people and as
// JSON for programs (the same numbers).
#include <cmath>
#include <cstdio>
#include <ostream>

#include "geotet/conform.hpp"
#include "../report_format.hpp"

namespace geotet {
namespace {

using report_format::json_point;
using report_format::json_string;
using report_format::num;
using report_format::point_text;

std::string joined(const std::vector<std::string>& items) {
  std::string text;
  for (std::size_t i = 0; i < items.size(); ++i) text += (i ? ", " : "") + items[i];
  return text;
}

}  // namespace

void write_conform_text(std::ostream& out, const ConformReport& r) {
  const Box& b = r.box;
  out << "box: x " << num(b.min[0], 10) << " .. " << num(b.max[0], 10) << ", y " << num(b.min[1], 10) << " .. "
      << num(b.max[1], 10) << ", z " << num(b.min[2], 10) << " .. " << num(b.max[2], 10) << " (diagonal "
      << num(b.diagonal()) << ")\n";
  out << "distances: extend " << num(r.extend) << ", trim " << num(r.trim) << ", snap " << num(r.snap)
      << ", overshoot " << num(r.overshoot) << ", smallest cell " << num(r.min_cell) << "\n";
  if (r.input_precision > 0)
    out << "input: single-precision coordinates (spacing " << num(r.input_precision)
        << " near the model); vertices closer than the snap distance are welded\n";
  for (const SurfaceChanges& s : r.surfaces) {
    out << "\nsurface '" << s.name << "'" << (s.source.empty() ? "" : " (" + s.source + ")") << ": " << s.triangles_in
        << " -> " << s.triangles_out << " triangles, area " << num(s.area_in) << " -> " << num(s.area_out)
        << (s.removed ? ", nothing left inside the box" : "") << "\n";
    if (s.vertices_snapped || s.degenerate_removed || s.duplicates_removed || s.holes_filled)
      out << "  clean: " << s.vertices_snapped << " vertices welded (moved at most " << num(s.max_snap) << "), "
          << s.degenerate_removed << " degenerate and " << s.duplicates_removed << " duplicated triangles removed, "
          << s.holes_filled << " small holes filled\n";
    if (s.bubbles_removed)
      out << "  clean: " << s.bubbles_removed << " closed pieces smaller or thinner than the trim distance removed (area "
          << num(s.area_bubbles) << "), the first at " << point_text(s.bubble_where) << "\n";
    if (s.border_edges_extended)
      out << "  extend: " << s.border_edges_extended << " border edges (length " << num(s.border_length_extended)
          << ") extended to " << joined(s.extended_to) << ", area " << num(s.area_added) << " added, at most "
          << num(s.max_extension) << " from " << point_text(s.extension_where) << "\n";
    if (s.triangles_split) out << "  intersect: " << s.triangles_split << " triangles split along crossings\n";
    if (s.area_clipped > 0) out << "  clip: area " << num(s.area_clipped) << " outside the model removed\n";
    if (s.cells_merged)
      out << "  cells: " << s.cells_merged << " part(s) removed (area " << num(s.area_merged)
          << ") to merge cells smaller than " << num(r.min_cell) << " into a neighbour, the first at "
          << point_text(s.merge_where) << "\n";
    if (s.pieces_trimmed)
      out << "  trim: " << s.pieces_trimmed << " dangling pieces removed (area " << num(s.area_trimmed)
          << "), the first reaching to " << point_text(s.trim_where) << "\n";
    if (s.free_border_chains)
      out << "  left: " << s.free_border_chains << " free border chain(s), length " << num(s.free_border_length)
          << ", one at " << point_text(s.free_border_where) << " (a tip inside the model, or a border farther than "
          << num(r.extend) << " from anything)\n";
    if (s.needles) out << "  needles: " << s.needles << " triangles with an angle under 0.1 degrees (the mesher remeshes them)\n";
  }
  if (!r.crossings.empty()) {
    out << "\ncrossings and contacts (edges shared by two surfaces):\n";
    for (const CrossingCurve& c : r.crossings)
      out << "  '" << c.a << "' x '" << c.b << "': " << c.edges << " edges, length " << num(c.length) << "\n";
  }
  if (!r.warnings.empty()) {
    out << "\nwarnings:\n";
    for (const std::string& w : r.warnings) out << "  " << w << "\n";
  }
  out << "\nresult: " << r.triangles_out << " triangles, " << r.vertices_out << " vertices\n";
}

void write_conform_json(std::ostream& out, const ConformReport& r) {
  out << "{\n  \"box\": {\"min\": " << json_point(r.box.min) << ", \"max\": " << json_point(r.box.max) << "},\n";
  out << "  \"distances\": {\"extend\": " << num(r.extend, 17) << ", \"trim\": " << num(r.trim, 17)
      << ", \"snap\": " << num(r.snap, 17) << ", \"overshoot\": " << num(r.overshoot, 17) << ", \"min_cell\": " << num(r.min_cell, 17) << "},\n";
  out << "  \"input_precision\": " << num(r.input_precision, 17) << ",\n  \"surfaces\": [";
  for (std::size_t i = 0; i < r.surfaces.size(); ++i) {
    const SurfaceChanges& s = r.surfaces[i];
    out << (i ? ",\n" : "\n") << "    {\"name\": " << json_string(s.name) << ", \"source\": " << json_string(s.source)
        << ", \"triangles_in\": " << s.triangles_in << ", \"triangles_out\": " << s.triangles_out
        << ", \"area_in\": " << num(s.area_in, 17) << ", \"area_out\": " << num(s.area_out, 17)
        << ",\n     \"clean\": {\"vertices_welded\": " << s.vertices_snapped << ", \"max_weld_distance\": "
        << num(s.max_snap, 17) << ", \"degenerate_removed\": " << s.degenerate_removed
        << ", \"duplicates_removed\": " << s.duplicates_removed << ", \"holes_filled\": " << s.holes_filled
        << ", \"bubbles_removed\": " << s.bubbles_removed << ", \"bubble_area\": " << num(s.area_bubbles, 17) << ", \"bubble_where\": " << json_point(s.bubble_where) << "},\n     \"extend\": {\"border_edges\": "
        << s.border_edges_extended << ", \"border_length\": " << num(s.border_length_extended, 17)
        << ", \"area_added\": " << num(s.area_added, 17) << ", \"max_distance\": " << num(s.max_extension, 17)
        << ", \"where\": " << json_point(s.extension_where) << ", \"to\": [";
    for (std::size_t k = 0; k < s.extended_to.size(); ++k) out << (k ? ", " : "") << json_string(s.extended_to[k]);
    out << "]},\n     \"intersect\": {\"triangles_split\": " << s.triangles_split << "}, \"clip\": {\"area\": "
        << num(s.area_clipped, 17) << "}, \"cells\": {\"parts_removed\": " << s.cells_merged << ", \"area\": "
        << num(s.area_merged, 17) << ", \"where\": " << json_point(s.merge_where) << "}, \"trim\": {\"pieces\": " << s.pieces_trimmed << ", \"area\": "
        << num(s.area_trimmed, 17) << ", \"where\": " << json_point(s.trim_where) << "},\n     \"free_borders\": {\"chains\": "
        << s.free_border_chains << ", \"length\": " << num(s.free_border_length, 17) << ", \"where\": "
        << json_point(s.free_border_where) << "}, \"needles\": " << s.needles << ", \"removed\": "
        << (s.removed ? "true" : "false") << "}";
  }
  out << "\n  ],\n  \"crossings\": [";
  for (std::size_t i = 0; i < r.crossings.size(); ++i) {
    const CrossingCurve& c = r.crossings[i];
    out << (i ? ",\n" : "\n") << "    {\"a\": " << json_string(c.a) << ", \"b\": " << json_string(c.b)
        << ", \"edges\": " << c.edges << ", \"length\": " << num(c.length, 17) << "}";
  }
  out << "\n  ],\n  \"warnings\": [";
  for (std::size_t i = 0; i < r.warnings.size(); ++i) out << (i ? ", " : "") << json_string(r.warnings[i]);
  out << "],\n  \"triangles_out\": " << r.triangles_out << ",\n  \"vertices_out\": " << r.vertices_out << "\n}\n";
}

}  // namespace geotet
