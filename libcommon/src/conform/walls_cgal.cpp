// The walls of the box: each one a constrained Delaunay triangulation (CGAL
// CDT_2, exact predicates and constructions) of its rectangle, constrained by the traces the
// sheets leave on its plane. The sheets were cut exactly along the plane
// (clip_to_box), so their traces have coordinates exactly on it and the wall
// shares their vertices and edges: the walls are split where surfaces meet
// them, and a box edge has the same vertices in both of its walls.
// CGAL's assertions on (a failure becomes an exception, not a crash).
#define CGAL_DEBUG 1

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <limits>
#include <map>

#include "conform_steps.hpp"

namespace geotet::conform {
namespace {

// Exact constructions: where traces cross without a shared vertex the
// intersection is computed exactly (with inexact ones CGAL's CDT can loop
// on nearly overlapping constraints).
using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();
struct VertexId {
  std::uint32_t id = kNoVertex;
};
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<VertexId, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_intersections_tag>;

}  // namespace

std::size_t build_walls(Work& work, const Box& box) {
  const std::size_t inputs = work.input_sheets();
  std::size_t created = 0;
  std::map<int, std::uint32_t> corner_ids;  // corner bits (x, y, z) -> vertex, shared by three walls
  for (int w = 0; w < kWallCount; ++w) {
    const Wall wall = static_cast<Wall>(w);
    const int axis = wall_axis(wall), side = wall_side(wall);
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // counter-clockwise in (u, v) faces +axis
    const double plane = side > 0 ? box.max[axis] : box.min[axis];
    Cdt cdt;
    std::map<std::uint32_t, Cdt::Vertex_handle> handle;
    auto insert = [&](std::uint32_t id) {
      auto it = handle.find(id);
      if (it != handle.end()) return it->second;
      const Point& p = work.vertices[id];
      Cdt::Vertex_handle h = cdt.insert(Kernel::Point_2(p[u], p[v]));
      if (h->info().id == kNoVertex) h->info().id = id;
      handle.emplace(id, h);
      return h;
    };
    std::vector<std::pair<std::uint32_t, std::uint32_t>> traces;
    for (std::size_t s = 0; s < inputs; ++s)
      for (const Triangle& t : work.sheets[s].triangles)
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t a = t[k], b = t[(k + 1) % 3];
          const bool on_a = work.vertices[a][axis] == plane, on_b = work.vertices[b][axis] == plane;
          if (on_a) insert(a);
          if (on_a && on_b) traces.emplace_back(a, b);
        }
    // The rectangle: corners first (reusing a sheet vertex that is one), then its sides.
    Cdt::Vertex_handle corner[4];
    const double lo_u = box.min[u], hi_u = box.max[u], lo_v = box.min[v], hi_v = box.max[v];
    const double cu[4] = {lo_u, hi_u, hi_u, lo_u}, cv[4] = {lo_v, lo_v, hi_v, hi_v};
    for (int c = 0; c < 4; ++c) {
      corner[c] = cdt.insert(Kernel::Point_2(cu[c], cv[c]));
      Point p{0, 0, 0};
      p[axis] = plane;
      p[u] = cu[c];
      p[v] = cv[c];
      const int bits = (p[0] == box.max[0] ? 1 : 0) | (p[1] == box.max[1] ? 2 : 0) | (p[2] == box.max[2] ? 4 : 0);
      auto it = corner_ids.find(bits);
      if (corner[c]->info().id == kNoVertex) {
        if (it != corner_ids.end()) {
          corner[c]->info().id = it->second;
        } else {
          corner[c]->info().id = static_cast<std::uint32_t>(work.vertices.size());
          work.vertices.push_back(p);
        }
      }
      corner_ids.emplace(bits, corner[c]->info().id);
    }
    for (int c = 0; c < 4; ++c) cdt.insert_constraint(corner[c], corner[(c + 1) % 4]);
    for (const auto& [a, b] : traces)
      if (handle.at(a) != handle.at(b)) cdt.insert_constraint(handle.at(a), handle.at(b));

    Sheet& sheet = work.sheets[inputs + static_cast<std::size_t>(w)];
    sheet.triangles.clear();
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      Triangle t{};
      for (int k = 0; k < 3; ++k) {
        Cdt::Vertex_handle h = f->vertex(k);
        if (h->info().id == kNoVertex) {  // where two traces cross without a shared vertex
          Point p{0, 0, 0};
          p[axis] = plane;
          p[u] = CGAL::to_double(h->point().x());
          p[v] = CGAL::to_double(h->point().y());
          h->info().id = static_cast<std::uint32_t>(work.vertices.size());
          work.vertices.push_back(p);
          ++created;
        }
        t[k] = h->info().id;
      }
      if (side < 0) std::swap(t[1], t[2]);
      sheet.triangles.push_back(t);
    }
  }
  return created;
}

}  // namespace geotet::conform
