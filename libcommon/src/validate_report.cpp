// geo-validate's outputs: the text report, the JSON report and the file of
// offending elements (.vtp for ParaView, or .obj).
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <sstream>

#include "geotet/atomic_output.hpp"
#include "geotet/error.hpp"
#include "geotet/validate.hpp"
#include "json_writer.hpp"
#include "report_format.hpp"

namespace geotet {

namespace {

using Layout = JsonWriter::Layout;
using report_format::num;
using report_format::point_text;

std::string surface_name(const SurfaceComplex& c, std::uint32_t s) { return "'" + c.surfaces[s].name + "'"; }

std::string edge_text(const std::array<std::uint32_t, 2>& e) {
  return "(" + std::to_string(e[0]) + ", " + std::to_string(e[1]) + ")";
}

std::string surface_list(const SurfaceComplex& c, const std::vector<std::uint32_t>& surfaces) {
  std::string text;
  for (std::size_t i = 0; i < surfaces.size(); ++i) text += (i ? ", " : "") + surface_name(c, surfaces[i]);
  return text;
}

// What each check means, for the report's section headers.
const char* meaning(Check check) {
  switch (check) {
    case Check::self_intersection: return "pairs of triangles of one surface that meet beyond a shared vertex or edge";
    case Check::surface_intersection:
      return "pairs of triangles of two surfaces that meet beyond a shared vertex or edge";
    case Check::t_junction: return "vertices lying inside an edge: the borders are not shared exactly";
    case Check::degenerate_triangle: return "triangles with a repeated vertex or zero area";
    case Check::duplicate_triangle: return "triangles with the same three vertices as another";
    case Check::non_manifold_edge: return "edges with three or more triangles of one surface";
    case Check::non_orientable: return "surfaces that cannot be oriented coherently";
    case Check::isolated_vertex: return "vertices that no triangle uses";
    case Check::non_manifold_vertex: return "vertices where the triangles of one surface form several fans";
    case Check::near_gap: return "free-border vertices close to another surface but not welded to it";
    case Check::short_edge: return "edges far shorter than the median edge";
    case Check::short_feature_edge: return "feature-curve edges far shorter than the median edge";
    case Check::near_tangent: return "edges where two surfaces meet at a small dihedral angle";
    case Check::feature_corner: return "vertices where feature curves meet at a small angle";
    case Check::close_curves: return "feature curves closer to each other than the curve distance, away from corners";
    case Check::free_border: return "chains of edges with one triangle (a fault tip, or a leak between strata)";
  }
  return "";
}

std::string problem_text(const SurfaceComplex& c, Check check, const Problem& p) {
  const std::string at = " at " + point_text(p.where);
  auto tri = [&](std::size_t i) { return i < p.triangles.size() ? describe(c, p.triangles[i]) : std::string("?"); };
  auto vertex = [&] { return p.vertices.empty() ? std::string("?") : std::to_string(p.vertices.front()); };
  auto edge = [&] { return p.edges.empty() ? std::string("?") : edge_text(p.edges.front()); };
  switch (check) {
    case Check::self_intersection:
    case Check::surface_intersection:
      return tri(0) + " x " + tri(1) + ": " + p.detail + at + (p.value > 0 ? ", length " + num(p.value) : "");
    case Check::t_junction:
      return "vertex " + vertex() + " of " + surface_name(c, p.surfaces[0]) + " lies inside edge " + edge() + " of " +
             tri(1) + at;
    case Check::degenerate_triangle: return tri(0) + ": " + p.detail + at;
    case Check::duplicate_triangle: return tri(1) + " repeats " + tri(0) + " (" + p.detail + ")" + at;
    case Check::non_manifold_edge:
      return "edge " + edge() + " of " + surface_name(c, p.surfaces[0]) + " has " + num(p.value) + " triangles" + at;
    case Check::non_orientable: return "surface " + surface_name(c, p.surfaces[0]) + " turns over near " + tri(0) + at;
    case Check::isolated_vertex: return "vertex " + vertex() + at;
    case Check::non_manifold_vertex:
      return "vertex " + vertex() + " of " + surface_name(c, p.surfaces[0]) + " joins " + num(p.value) + " fans" + at;
    case Check::near_gap:
      return "vertex " + vertex() + " on the free border of " + surface_name(c, p.surfaces[0]) + " is " + num(p.value) +
             " from " + tri(1) + at;
    case Check::short_edge:
    case Check::short_feature_edge:
      return "edge " + edge() + " of " + surface_list(c, p.surfaces) + ", length " + num(p.value) + at;
    case Check::near_tangent:
      return surface_name(c, p.surfaces[0]) + " and " + surface_name(c, p.surfaces[1]) + " meet at " + num(p.value, 3) +
             " degrees along edge " + edge() + at;
    case Check::feature_corner:
      return "feature curves meet at " + num(p.value, 3) + " degrees at vertex " + vertex() + " (" +
             surface_list(c, p.surfaces) + ")" + at;
    case Check::close_curves:
      return "feature curves " + num(p.value) + " apart at edges " + edge_text(p.edges[0]) + " and " +
             edge_text(p.edges[1]) + " (" + surface_list(c, p.surfaces) + ")" + at;
    case Check::free_border:
      return surface_name(c, p.surfaces[0]) + ": " + p.detail + " chain of " + std::to_string(p.edges.size()) +
             " edges, length " + num(p.value) + ", from vertex " + vertex() + at;
  }
  return at;
}

// A check's line in the summary table.
std::string result_text(const CheckResult& r) {
  if (r.count == 0) return "OK";
  const char* unit =
      r.check == Check::free_border ? (r.count == 1 ? " chain" : " chains") : (r.count == 1 ? " problem" : " problems");
  return std::to_string(r.count) + unit;
}

// JSON ----------------------------------------------------------------------

void json_names(JsonWriter& j, const SurfaceComplex& c, const std::vector<std::uint32_t>& surfaces) {
  j.begin_array(Layout::one_line);
  for (std::uint32_t s : surfaces) j.value(c.surfaces[s].name);
  j.end_array();
}

std::string source_of(const SurfaceComplex& c, const TriangleSite& t) {
  const std::string& file = c.surfaces[t.surface].source;
  if (file.empty()) return {};
  return t.line ? file + ":" + std::to_string(t.line) : file;
}

void json_problem(JsonWriter& j, const SurfaceComplex& c, const Problem& p) {
  j.begin_object(Layout::one_line);
  j.key("surfaces");
  json_names(j, c, p.surfaces);
  j.key("triangles");
  j.begin_array(Layout::one_line);
  for (const TriangleSite& t : p.triangles) {
    j.begin_object(Layout::one_line);
    j.field("surface", c.surfaces[t.surface].name);
    j.field("triangle", t.triangle);
    j.field("part", t.part);
    const std::string source = source_of(c, t);
    if (!source.empty()) j.field("source", source);
    j.end_object();
  }
  j.end_array();
  j.key("edges");
  j.begin_array(Layout::one_line);
  for (const auto& e : p.edges) {
    j.begin_array(Layout::one_line);
    j.value(e[0]);
    j.value(e[1]);
    j.end_array();
  }
  j.end_array();
  j.key("vertices");
  j.begin_array(Layout::one_line);
  for (const auto v : p.vertices) j.value(v);
  j.end_array();
  j.field("at", p.where);
  j.field("value", p.value);
  j.field("detail", p.detail);
  j.end_object();
}

// The problem file ------------------------------------------------------------

// Every element to draw, with what it belongs to.
struct ProblemCells {
  struct Cell {
    std::vector<std::uint32_t> points;  // indices into `vertices`
    int check, problem, surface, triangle;
  };
  std::vector<std::uint32_t> vertices;  // complex vertex ids, in first-use order
  std::map<std::uint32_t, std::uint32_t> index;
  std::vector<Cell> verts, lines, polys;

  std::uint32_t point(std::uint32_t v) {
    auto [it, inserted] = index.emplace(v, static_cast<std::uint32_t>(vertices.size()));
    if (inserted) vertices.push_back(v);
    return it->second;
  }

  ProblemCells(const SurfaceComplex& c, const ValidationReport& report) {
    for (const CheckResult& r : report.checks) {
      const int check = static_cast<int>(r.check);
      for (std::size_t i = 0; i < r.problems.size(); ++i) {
        const Problem& p = r.problems[i];
        const int problem = static_cast<int>(i + 1);  // numbered as in the text report
        const int surface = p.surfaces.empty() ? -1 : static_cast<int>(p.surfaces.front());
        for (const TriangleSite& t : p.triangles) {
          const Triangle& tri = c.surfaces[t.surface].parts[t.part].triangles[t.index];
          polys.push_back({{point(tri[0]), point(tri[1]), point(tri[2])},
                           check,
                           problem,
                           static_cast<int>(t.surface),
                           static_cast<int>(t.triangle)});
        }
        for (const auto& e : p.edges) lines.push_back({{point(e[0]), point(e[1])}, check, problem, surface, -1});
        for (std::uint32_t v : p.vertices) verts.push_back({{point(v)}, check, problem, surface, -1});
      }
    }
  }
};

void write_problems_vtp(const std::string& path, const SurfaceComplex& c, const ValidationReport& report) {
  if (path == "-") throw Error("--write-problems", "a .vtp file cannot go to standard output; give a file name");
  const ProblemCells cells(c, report);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (std::uint32_t v : cells.vertices) points->InsertNextPoint(c.vertices[v].data());
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  vtkNew<vtkIntArray> check, problem, surface, triangle;
  check->SetName("check");
  problem->SetName("problem");
  surface->SetName("surface");
  triangle->SetName("triangle");
  // VTK numbers cells verts first, then lines, then polygons: the data follow that order.
  auto fill = [&](const std::vector<ProblemCells::Cell>& list) {
    vtkNew<vtkCellArray> array;
    for (const auto& cell : list) {
      array->InsertNextCell(static_cast<vtkIdType>(cell.points.size()));
      for (std::uint32_t p : cell.points) array->InsertCellPoint(p);
      check->InsertNextValue(cell.check);
      problem->InsertNextValue(cell.problem);
      surface->InsertNextValue(cell.surface);
      triangle->InsertNextValue(cell.triangle);
    }
    return array;
  };
  auto verts = fill(cells.verts);
  auto lines = fill(cells.lines);
  auto polys = fill(cells.polys);
  poly->SetVerts(verts);
  poly->SetLines(lines);
  poly->SetPolys(polys);
  poly->GetCellData()->AddArray(check);
  poly->GetCellData()->AddArray(problem);
  poly->GetCellData()->AddArray(surface);
  poly->GetCellData()->AddArray(triangle);
  vtkNew<vtkStringArray> check_names, surface_names;
  check_names->SetName("check_names");
  for (std::size_t i = 0; i < kCheckCount; ++i) check_names->InsertNextValue(to_string(static_cast<Check>(i)));
  surface_names->SetName("surface_names");
  for (const Surface& s : c.surfaces) surface_names->InsertNextValue(s.name);
  poly->GetFieldData()->AddArray(check_names);
  poly->GetFieldData()->AddArray(surface_names);

  AtomicOutput out(path, true);
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(poly);
  writer->SetFileName(out.temporary_path().c_str());
  writer->SetDataModeToBinary();
  if (writer->Write() != 1) throw Error(path, "VTK could not write the file (is the disk full?)");
  out.commit();
}

void write_problems_obj(const std::string& path, const SurfaceComplex& c, const ValidationReport& report) {
  const ProblemCells cells(c, report);
  AtomicOutput out(path);
  std::ostream& o = out.stream();
  o << "# geo-validate: offending elements, one group per check\n";
  for (std::uint32_t v : cells.vertices)
    o << "v " << num(c.vertices[v][0], 17) << ' ' << num(c.vertices[v][1], 17) << ' ' << num(c.vertices[v][2], 17)
      << '\n';
  for (std::size_t k = 0; k < kCheckCount; ++k) {
    const int check = static_cast<int>(k);
    bool header = false;
    auto emit = [&](const std::vector<ProblemCells::Cell>& list, const char* keyword) {
      for (const auto& cell : list) {
        if (cell.check != check) continue;
        if (!header) o << "g " << to_string(static_cast<Check>(k)) << '\n';
        header = true;
        o << keyword;
        for (std::uint32_t p : cell.points) o << ' ' << p + 1;
        o << '\n';
      }
    };
    emit(cells.polys, "f");
    emit(cells.lines, "l");
    emit(cells.verts, "p");
  }
  out.commit();
}

}  // namespace

std::string describe(const SurfaceComplex& complex, const TriangleSite& site) {
  std::string text = surface_name(complex, site.surface) + " triangle " + std::to_string(site.triangle);
  const std::string source = source_of(complex, site);
  if (site.line && !source.empty()) text += " (" + source + ")";
  return text;
}

void write_validation_text(std::ostream& out, const SurfaceComplex& c, const ValidationReport& r, bool strict,
                           std::size_t max_listed) {
  out << "model: " << r.surfaces << " surfaces, " << r.triangles << " triangles, " << r.vertices << " vertices, "
      << r.edges << " edges\n";
  out << "bounding box: " << point_text(r.box_min) << " .. " << point_text(r.box_max) << ", diagonal "
      << num(r.diagonal) << "\n";
  out << "median edge " << num(r.median_edge) << "; short edges below " << num(r.short_edge) << " (ratio "
      << num(r.options.short_edge_ratio) << "); gap tolerance " << num(r.gap_tolerance) << " ("
      << num(r.options.gap_tolerance) << " of the diagonal)\n\n";

  out << "check                  severity  result\n";
  for (const CheckResult& check : r.checks) {
    std::string name = to_string(check.check);
    std::string severity = to_string(severity_of(check.check));
    if (strict && severity_of(check.check) == Severity::warning) severity = "error";
    name.resize(std::max<std::size_t>(name.size() + 1, 23), ' ');
    severity.resize(10, ' ');
    out << name << severity << result_text(check) << '\n';
  }

  for (const CheckResult& check : r.checks) {
    if (check.count == 0) continue;
    out << '\n' << to_string(check.check) << " (" << check.count << "): " << meaning(check.check) << '\n';
    if (check.check == Check::self_intersection || check.check == Check::surface_intersection) {
      for (const IntersectionSummary& s : r.intersections) {
        if ((s.a == s.b) != (check.check == Check::self_intersection)) continue;
        std::string kinds;
        for (const auto& [n, kind] :
             {std::pair{s.crossing, "crossing"}, std::pair{s.points, "at a single point"},
              std::pair{s.touching, "touching along an edge"}, std::pair{s.overlapping, "overlapping"}})
          if (n) kinds += (kinds.empty() ? "" : ", ") + std::to_string(n) + " " + kind;
        out << "  " << (s.a == s.b ? surface_name(c, s.a) : surface_name(c, s.a) + " x " + surface_name(c, s.b)) << ": "
            << s.pairs << " pairs (" << kinds << "), intersection length " << num(s.length) << '\n';
      }
    } else if (check.check == Check::near_gap) {
      for (const GapSummary& s : r.gaps)
        out << "  " << surface_name(c, s.a) << " near " << surface_name(c, s.b) << ": " << s.vertices
            << " vertices, largest gap " << num(s.max_gap) << '\n';
    } else if (check.check == Check::free_border) {
      for (const FreeBorderSummary& s : r.free_borders)
        out << "  " << surface_name(c, s.surface) << ": " << s.chains << (s.chains == 1 ? " chain, " : " chains, ")
            << s.edges << " edges, length " << num(s.length) << '\n';
    }
    const std::size_t listed = std::min(max_listed, check.problems.size());
    for (std::size_t i = 0; i < listed; ++i)
      out << "  " << i + 1 << ". " << problem_text(c, check.check, check.problems[i]) << '\n';
    if (listed < check.count) out << "  ... and " << check.count - listed << " more (--max-listed, --format json)\n";
  }

  const std::size_t errors = r.count(Severity::error), warnings = r.count(Severity::warning);
  out << '\n';
  if (r.passed(strict)) {
    out << "result: VALID surface complex (" << warnings << (warnings == 1 ? " warning" : " warnings") << ")\n";
  } else {
    out << "result: INVALID:";
    bool first = true;
    for (const CheckResult& check : r.checks) {
      const Severity s = severity_of(check.check);
      if (check.count == 0 || s == Severity::info || (s == Severity::warning && !strict)) continue;
      out << (first ? " " : ", ") << to_string(check.check);
      first = false;
    }
    out << " (" << errors << (errors == 1 ? " error, " : " errors, ") << warnings
        << (warnings == 1 ? " warning" : " warnings") << ")\n";
  }
}

void write_validation_json(std::ostream& out, const SurfaceComplex& c, const ValidationReport& r, bool strict,
                           std::size_t max_listed) {
  JsonWriter j(out, 17);
  j.begin_object();
  j.field("valid", r.passed(strict));
  j.field("strict", strict);
  j.field("errors", r.count(Severity::error));
  j.field("warnings", r.count(Severity::warning));
  j.key("model");
  j.begin_object(Layout::one_line);
  j.key("surfaces");
  j.begin_array(Layout::one_line);
  for (const Surface& s : c.surfaces) {
    j.begin_object(Layout::one_line);
    j.field("name", s.name);
    j.field("kind", to_string(s.kind));
    j.field("source", s.source);
    j.field("triangles", s.triangle_count());
    j.end_object();
  }
  j.end_array();
  j.wrap();
  j.field("triangles", r.triangles);
  j.field("vertices", r.vertices);
  j.field("edges", r.edges);
  j.field("box_min", r.box_min);
  j.field("box_max", r.box_max);
  j.field("diagonal", r.diagonal);
  j.field("median_edge", r.median_edge);
  j.field("short_edge", r.short_edge);
  j.field("gap_tolerance", r.gap_tolerance);
  j.end_object();
  j.key("summary");
  j.begin_object(Layout::one_line);
  for (const CheckResult& check : r.checks) j.field(to_string(check.check), check.count);
  j.end_object();
  j.key("checks");
  j.begin_array();
  for (const CheckResult& check : r.checks) {
    const std::size_t listed = std::min(max_listed, check.problems.size());
    j.begin_object(Layout::one_line);
    j.field("name", to_string(check.check));
    j.field("severity", to_string(severity_of(check.check)));
    j.field("count", check.count);
    j.field("listed", listed);
    j.key("problems");
    j.begin_array();
    for (std::size_t k = 0; k < listed; ++k) json_problem(j, c, check.problems[k]);
    j.end_array();
    j.end_object();
  }
  j.end_array();
  j.key("intersections");
  j.begin_array();
  for (const IntersectionSummary& s : r.intersections) {
    j.begin_object(Layout::one_line);
    j.key("surfaces");
    json_names(j, c, {s.a, s.b});
    j.field("pairs", s.pairs);
    j.field("crossing", s.crossing);
    j.field("points", s.points);
    j.field("touching", s.touching);
    j.field("overlapping", s.overlapping);
    j.field("length", s.length);
    j.end_object();
  }
  j.end_array();
  j.key("near_gaps");
  j.begin_array();
  for (const GapSummary& s : r.gaps) {
    j.begin_object(Layout::one_line);
    j.key("surfaces");
    json_names(j, c, {s.a, s.b});
    j.field("vertices", s.vertices);
    j.field("max_gap", s.max_gap);
    j.end_object();
  }
  j.end_array();
  j.key("free_borders");
  j.begin_array();
  for (const FreeBorderSummary& s : r.free_borders) {
    j.begin_object(Layout::one_line);
    j.field("surface", c.surfaces[s.surface].name);
    j.field("chains", s.chains);
    j.field("edges", s.edges);
    j.field("length", s.length);
    j.end_object();
  }
  j.end_array();
  j.end_object();
}

void write_problems_file(const std::string& path, const SurfaceComplex& complex, const ValidationReport& report) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? std::string() : path.substr(dot + 1);
  if (ext == "vtp")
    write_problems_vtp(path, complex, report);
  else if (ext == "obj" || path == "-")
    write_problems_obj(path, complex, report);
  else
    throw Error("--write-problems " + path, "unknown file type; name the file .vtp (VTK, for ParaView) or .obj");
}

}  // namespace geotet
