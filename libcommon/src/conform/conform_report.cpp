// geo-conform's report: every change per surface, as text for people and as
// JSON for programs (the same numbers).
#include <cmath>
#include <cstdio>
#include <ostream>

#include "../json_writer.hpp"
#include "../report_format.hpp"
#include "geotet/conform.hpp"

namespace geotet {
namespace {

using Layout = JsonWriter::Layout;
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
  out << "distances: extend " << num(r.extend) << ", trim " << num(r.trim) << ", snap " << num(r.snap) << ", overshoot "
      << num(r.overshoot) << ", smallest cell " << num(r.min_cell) << "\n";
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
      out << "  clean: " << s.bubbles_removed
          << " closed pieces smaller or thinner than the trim distance removed (area " << num(s.area_bubbles)
          << "), the first at " << point_text(s.bubble_where) << "\n";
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
    if (s.needles)
      out << "  needles: " << s.needles << " triangles with an angle under 0.1 degrees (the mesher remeshes them)\n";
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
  JsonWriter j(out, 17);
  j.begin_object();
  j.key("box");
  j.begin_object(Layout::one_line);
  j.field("min", r.box.min);
  j.field("max", r.box.max);
  j.end_object();
  j.key("distances");
  j.begin_object(Layout::one_line);
  j.field("extend", r.extend);
  j.field("trim", r.trim);
  j.field("snap", r.snap);
  j.field("overshoot", r.overshoot);
  j.field("min_cell", r.min_cell);
  j.end_object();
  j.field("input_precision", r.input_precision);
  j.key("surfaces");
  j.begin_array();
  for (const SurfaceChanges& s : r.surfaces) {
    j.begin_object(Layout::one_line);
    j.field("name", s.name);
    j.field("source", s.source);
    j.field("triangles_in", s.triangles_in);
    j.field("triangles_out", s.triangles_out);
    j.field("area_in", s.area_in);
    j.field("area_out", s.area_out);
    j.wrap();
    j.key("clean");
    j.begin_object(Layout::one_line);
    j.field("vertices_welded", s.vertices_snapped);
    j.field("max_weld_distance", s.max_snap);
    j.field("degenerate_removed", s.degenerate_removed);
    j.field("duplicates_removed", s.duplicates_removed);
    j.field("holes_filled", s.holes_filled);
    j.field("bubbles_removed", s.bubbles_removed);
    j.field("bubble_area", s.area_bubbles);
    j.field("bubble_where", s.bubble_where);
    j.end_object();
    j.wrap();
    j.key("extend");
    j.begin_object(Layout::one_line);
    j.field("border_edges", s.border_edges_extended);
    j.field("border_length", s.border_length_extended);
    j.field("area_added", s.area_added);
    j.field("max_distance", s.max_extension);
    j.field("where", s.extension_where);
    j.key("to");
    j.begin_array(Layout::one_line);
    for (const std::string& name : s.extended_to) j.value(name);
    j.end_array();
    j.end_object();
    j.wrap();
    j.key("intersect");
    j.begin_object(Layout::one_line);
    j.field("triangles_split", s.triangles_split);
    j.end_object();
    j.key("clip");
    j.begin_object(Layout::one_line);
    j.field("area", s.area_clipped);
    j.end_object();
    j.key("cells");
    j.begin_object(Layout::one_line);
    j.field("parts_removed", s.cells_merged);
    j.field("area", s.area_merged);
    j.field("where", s.merge_where);
    j.end_object();
    j.key("trim");
    j.begin_object(Layout::one_line);
    j.field("pieces", s.pieces_trimmed);
    j.field("area", s.area_trimmed);
    j.field("where", s.trim_where);
    j.end_object();
    j.wrap();
    j.key("free_borders");
    j.begin_object(Layout::one_line);
    j.field("chains", s.free_border_chains);
    j.field("length", s.free_border_length);
    j.field("where", s.free_border_where);
    j.end_object();
    j.field("needles", s.needles);
    j.field("removed", s.removed);
    j.end_object();
  }
  j.end_array();
  j.key("crossings");
  j.begin_array();
  for (const CrossingCurve& c : r.crossings) {
    j.begin_object(Layout::one_line);
    j.field("a", c.a);
    j.field("b", c.b);
    j.field("edges", c.edges);
    j.field("length", c.length);
    j.end_object();
  }
  j.end_array();
  j.key("warnings");
  j.begin_array(Layout::one_line);
  for (const std::string& w : r.warnings) j.value(w);
  j.end_array();
  j.field("triangles_out", r.triangles_out);
  j.field("vertices_out", r.vertices_out);
  j.end_object();
}

}  // namespace geotet
