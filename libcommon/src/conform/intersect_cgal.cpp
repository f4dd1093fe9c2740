// The intersect step: CGAL's autorefinement (Polygon_mesh_processing,
// corefinement.h) on one Surface_mesh holding every sheet as a component of
// its own. The box is not in it: the sheets are already cut exactly along
// the wall planes (trim.cpp), and the walls are triangulated afterwards
// (walls_cgal.cpp); with the box in the autorefinement, every crossing curve
// that ends on a wall is one that "ends exactly on a third surface", where
// CGAL 5.5 fails. Exact predicates, and CGAL's exact intersection points
// rounded once to doubles. A face property carries each face's sheet through
// the splits (a corefinement visitor).
//
// CGAL's assertions are on in this translation unit, even in Release builds:
// where autorefine's preconditions fail (a crossing curve ending exactly on a
// third surface) CGAL 5.5 asserts, and without assertions it would crash.
#define CGAL_DEBUG 1

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "conform_steps.hpp"
#include "geotet/error.hpp"
#include "geotet/geometry.hpp"

namespace geotet::conform {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point3>;
using FaceIndex = Mesh::Face_index;
using VertexIndex = Mesh::Vertex_index;
namespace PMP = CGAL::Polygon_mesh_processing;
using SheetMap = Mesh::Property_map<FaceIndex, std::uint32_t>;

// Gives every face made by splitting a face the sheet of the face it came from.
struct SheetVisitor : PMP::Corefinement::Default_visitor<Mesh> {
  SheetMap* sheet = nullptr;
  std::uint32_t* current = nullptr;
  std::vector<std::size_t>* splits = nullptr;
  void before_subface_creations(FaceIndex old_face, Mesh&) {
    *current = (*sheet)[old_face];
    ++(*splits)[*current];
  }
  void after_subface_created(FaceIndex new_face, Mesh&) { (*sheet)[new_face] = *current; }
};

Point3 to_cgal(const Point& p) { return Point3(p[0], p[1], p[2]); }

// Adds one sheet as a component of its own: its own copies of its vertices,
// oriented coherently (orient_polygon_soup duplicates pinched vertices).
void add_sheet(Mesh& mesh, SheetMap& sheet_of, std::uint32_t sheet, const std::vector<Point>& vertices,
               const std::vector<Triangle>& triangles) {
  if (triangles.empty()) return;
  std::vector<Point3> points;
  std::unordered_map<std::uint32_t, std::size_t> local;
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(triangles.size());
  for (const Triangle& t : triangles) {
    std::vector<std::size_t> polygon;
    for (std::uint32_t v : t) {
      auto [it, added] = local.emplace(v, points.size());
      if (added) points.push_back(to_cgal(vertices[v]));
      polygon.push_back(it->second);
    }
    polygons.push_back(std::move(polygon));
  }
  PMP::orient_polygon_soup(points, polygons);
  Mesh part;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, part);
  std::vector<VertexIndex> to_mesh(part.number_of_vertices());
  for (VertexIndex v : part.vertices()) to_mesh[v] = mesh.add_vertex(part.point(v));
  for (FaceIndex f : part.faces()) {
    std::vector<VertexIndex> corners;
    for (VertexIndex v : CGAL::vertices_around_face(part.halfedge(f), part)) corners.push_back(to_mesh[v]);
    const FaceIndex added = mesh.add_face(corners);
    if (added == Mesh::null_face())
      throw Error("", "internal: a face of a sheet could not be copied into the autorefinement mesh");
    sheet_of[added] = sheet;
  }
}

}  // namespace

bool exactly_collinear(const Point& a, const Point& b, const Point& c) {
  return CGAL::collinear(to_cgal(a), to_cgal(b), to_cgal(c));
}

void intersect(Work& work, std::vector<SurfaceChanges>& changes) {
  Mesh mesh;
  SheetMap sheet_of = mesh.add_property_map<FaceIndex, std::uint32_t>("f:sheet", 0).first;
  const std::size_t inputs = work.input_sheets();
  for (std::size_t s = 0; s < inputs; ++s)
    add_sheet(mesh, sheet_of, static_cast<std::uint32_t>(s), work.vertices, work.sheets[s].triangles);

  std::uint32_t current = 0;
  std::vector<std::size_t> splits(work.sheets.size(), 0);
  SheetVisitor visitor;
  visitor.sheet = &sheet_of;
  visitor.current = &current;
  visitor.splits = &splits;
  try {
    PMP::experimental::autorefine(mesh, CGAL::parameters::visitor(visitor));
  } catch (const std::exception& e) {
    throw RejectedError("", std::string("the surfaces could not be intersected (CGAL's autorefinement stopped: ") +
                                e.what() +
                                "); it happens where a surface crosses itself or a crossing curve ends exactly "
                                "on a third surface: run geo-validate on the input, or try another --snap or --extend");
  }

  // Back to one vertex array, welding equal points: autorefinement leaves a
  // copy of every crossing edge in each sheet that has it.
  std::vector<Point> vertices;
  std::unordered_map<VertexIndex, std::uint32_t> id_of;
  struct PointHash {
    std::size_t operator()(const Point& p) const {
      const std::hash<double> h;
      return hash_cell(h(p[0] + 0.0), h(p[1] + 0.0), h(p[2] + 0.0));
    }
  };
  std::unordered_map<Point, std::uint32_t, PointHash> by_point;
  auto vertex_id = [&](VertexIndex v) {
    auto it = id_of.find(v);
    if (it != id_of.end()) return it->second;
    const Point3& q = mesh.point(v);
    const Point p{q.x() + 0.0, q.y() + 0.0, q.z() + 0.0};
    auto [at, added] = by_point.emplace(p, static_cast<std::uint32_t>(vertices.size()));
    if (added) vertices.push_back(p);
    id_of.emplace(v, at->second);
    return at->second;
  };
  for (Sheet& sheet : work.sheets) sheet.triangles.clear();
  for (FaceIndex f : mesh.faces()) {
    Triangle t{};
    int i = 0;
    for (VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (i == 3) throw Error("", "internal: the autorefinement left a face that is not a triangle");
      t[i++] = vertex_id(v);
    }
    work.sheets[sheet_of[f]].triangles.push_back(t);
  }
  work.vertices = std::move(vertices);
  for (std::size_t s = 0; s < work.sheets.size() && s < changes.size(); ++s) changes[s].triangles_split = splits[s];
  repair_t_junctions(work);
}

std::size_t repair_t_junctions(Work& work) {
  std::size_t repaired = 0;
  // Flat triangles first (a crossing along an edge leaves some): each is a
  // T-junction of its own, and splitting one only makes more.
  for (Sheet& sheet : work.sheets)
    sheet.triangles.erase(std::remove_if(sheet.triangles.begin(), sheet.triangles.end(),
                                         [&](const Triangle& t) {
                                           return exactly_collinear(work.vertices[t[0]], work.vertices[t[1]],
                                                                    work.vertices[t[2]]);
                                         }),
                          sheet.triangles.end());
  for (int round = 0; round < 4; ++round) {
    // Vertices in a grid of cells about an edge long.
    double total = 0;
    std::size_t edges = 0;
    for (const Sheet& sheet : work.sheets)
      for (const Triangle& t : sheet.triangles)
        for (int k = 0; k < 3; ++k, ++edges) total += distance(work.vertices[t[k]], work.vertices[t[(k + 1) % 3]]);
    if (edges == 0) return repaired;
    const double cell = std::max(total / static_cast<double>(edges), 1e-300);
    using Key = std::array<std::int64_t, 3>;
    std::map<Key, std::vector<std::uint32_t>> grid;
    auto key = [&](const Point& p) {
      return Key{static_cast<std::int64_t>(std::floor(p[0] / cell)), static_cast<std::int64_t>(std::floor(p[1] / cell)),
                 static_cast<std::int64_t>(std::floor(p[2] / cell))};
    };
    for (std::uint32_t v = 0; v < work.vertices.size(); ++v) grid[key(work.vertices[v])].push_back(v);
    // The vertices strictly inside each edge, exactly.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> inside;
    for (const Sheet& sheet : work.sheets)
      for (const Triangle& t : sheet.triangles)
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t a = std::min(t[k], t[(k + 1) % 3]), b = std::max(t[k], t[(k + 1) % 3]);
          if (inside.count({a, b})) continue;
          std::vector<std::uint32_t>& on = inside[{a, b}];
          const Point &pa = work.vertices[a], &pb = work.vertices[b];
          const Key lo = key({std::min(pa[0], pb[0]), std::min(pa[1], pb[1]), std::min(pa[2], pb[2])});
          const Key hi = key({std::max(pa[0], pb[0]), std::max(pa[1], pb[1]), std::max(pa[2], pb[2])});
          if ((hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1) > 4096) continue;  // a huge edge: skip
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
            for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
              for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
                auto it = grid.find({x, y, z});
                if (it == grid.end()) continue;
                for (std::uint32_t v : it->second)
                  if (v != a && v != b && !std::count(t.begin(), t.end(), v) &&
                      CGAL::are_strictly_ordered_along_line(to_cgal(pa), to_cgal(work.vertices[v]), to_cgal(pb)))
                    on.push_back(v);
              }
        }
    std::size_t split = 0;
    for (Sheet& sheet : work.sheets) {
      std::vector<Triangle> out;
      for (const Triangle& t : sheet.triangles) {
        std::vector<std::uint32_t> polygon;
        bool any = false;
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t a = t[k], b = t[(k + 1) % 3];
          polygon.push_back(a);
          std::vector<std::uint32_t> on = inside.at({std::min(a, b), std::max(a, b)});
          const Point pa = work.vertices[a];
          std::sort(on.begin(), on.end(), [&](std::uint32_t u, std::uint32_t w) {
            return distance(pa, work.vertices[u]) < distance(pa, work.vertices[w]);
          });
          polygon.insert(polygon.end(), on.begin(), on.end());
          any = any || !on.empty();
        }
        if (!any) {
          out.push_back(t);
          continue;
        }
        // A fan around the centroid: every triangle has a corner strictly inside.
        const Point centre = (1.0 / 3.0) * (work.vertices[t[0]] + work.vertices[t[1]] + work.vertices[t[2]]);
        const std::uint32_t c = static_cast<std::uint32_t>(work.vertices.size());
        work.vertices.push_back(centre);
        for (std::size_t i = 0; i < polygon.size(); ++i)
          out.push_back({polygon[i], polygon[(i + 1) % polygon.size()], c});
        ++split;
      }
      sheet.triangles = std::move(out);
    }
    repaired += split;
    if (split == 0) break;
  }
  return repaired;
}

}  // namespace geotet::conform
