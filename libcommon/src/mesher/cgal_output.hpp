// CGAL's complex to a TetMesh: only the vertices used, tetrahedra
// positively oriented, surface triangles facing the front of their input
// part, feature edges along the curves. Private to the mesher.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "cgal_domain.hpp"
#include "geotet/geometry.hpp"
#include "mesh_cgal.hpp"

namespace geotet::detail {

// Fills result.mesh from the complex: only the vertices used, tetrahedra
// positively oriented, triangles facing the front of their input part. The
// coordinates are CGAL's, the model's minus the domain's offset (the same
// for a model and the model moved); run_cgal_mesher's caller moves them back.
template <class C3t3>
void to_tet_mesh(const C3t3& c3t3, const CgalRun& run, const std::vector<std::size_t>& patch_of_cgal,
                 const Point& offset, MeshResult& result) {
  using Vertex_handle = typename C3t3::Vertex_handle;
  TetMesh& mesh = result.mesh;
  // Our vertex ids by CGAL's time stamps (unique per vertex, about as many as
  // there are vertices), numbered in the order the cells first use them; a
  // vector, not a hash map: this runs once per corner of every tetrahedron.
  constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
  std::size_t last_stamp = 0;
  for (auto v : c3t3.triangulation().finite_vertex_handles()) last_stamp = std::max(last_stamp, v->time_stamp());
  std::vector<std::uint32_t> ids(last_stamp + 1, kUnset);
  mesh.vertices.reserve(c3t3.triangulation().number_of_vertices());
  mesh.tetrahedra.reserve(c3t3.number_of_cells_in_complex());
  mesh.tetrahedron_refs.reserve(c3t3.number_of_cells_in_complex());
  auto id = [&](Vertex_handle v) {
    std::uint32_t& slot = ids[v->time_stamp()];
    if (slot == kUnset) {
      slot = static_cast<std::uint32_t>(mesh.vertices.size());
      const auto& p = v->point();
      mesh.vertices.push_back(Point{p.x(), p.y(), p.z()});
      mesh.vertex_refs.push_back(0);
    }
    return slot;
  };
  auto cgal_point = [&](std::uint32_t v) {
    const Point& p = mesh.vertices[v];
    return K::Point_3(p[0], p[1], p[2]);
  };
  // The triangle of facet i of `cell`, facing the front of its input part,
  // and its ref (1-based surface index; 0: a patch of no input surface).
  auto surface_triangle = [&](typename C3t3::Cell_handle cell, int i) -> std::pair<Triangle, int> {
    Triangle tri{id(cell->vertex((i + 1) & 3)), id(cell->vertex((i + 2) & 3)), id(cell->vertex((i + 3) & 3))};
    const int cgal_patch = static_cast<int>(cell->surface_patch_index(i));
    const std::size_t patch = cgal_patch >= 0 && static_cast<std::size_t>(cgal_patch) < patch_of_cgal.size()
                                  ? patch_of_cgal[cgal_patch]
                                  : SurfaceIndex::npos;
    if (patch == SurfaceIndex::npos) return {tri, 0};
    const PatchSource& source = run.patches[patch];
    const SidePair& sides = run.complex.surfaces[source.surface].parts[source.part].sides;
    const Point& pa = mesh.vertices[tri[0]];
    const Point normal = area_normal(pa, mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
    bool flip = false;
    if (sides.front != sides.back) {
      // Which side of the triangle the cell is on, and which stratum it is.
      const auto mirror = cell->neighbor(i);
      const int here = c3t3.is_in_complex(cell) ? static_cast<int>(c3t3.subdomain_index(cell)) : 0;
      const int there = c3t3.is_in_complex(mirror) ? static_cast<int>(c3t3.subdomain_index(mirror)) : 0;
      const auto& q = cell->vertex(i)->point();
      const Point opposite{q.x(), q.y(), q.z()};
      const bool cell_in_front = dot(normal, opposite - pa) > 0;
      if (here == sides.front || there == sides.back)
        flip = !cell_in_front;
      else if (here == sides.back || there == sides.front)
        flip = cell_in_front;
    } else {
      // One stratum on both sides (a fault tip): face like the nearest input triangle.
      const Point centre = (1.0 / 3) * (pa + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]);
      const SurfaceIndex::Hit near = run.index.closest(centre + offset);
      const TriangleRef& r = run.index.triangles()[near.triangle];
      const Triangle& input = triangle_at(run.complex, r);
      const Point input_normal =
          area_normal(run.complex.vertices[input[0]], run.complex.vertices[input[1]], run.complex.vertices[input[2]]);
      flip = dot(normal, input_normal) < 0;
    }
    if (flip) std::swap(tri[1], tri[2]);
    return {tri, static_cast<int>(source.surface) + 1};
  };
  std::size_t unmatched = 0;
  auto add = [&](const std::pair<Triangle, int>& facet) {
    if (facet.second == 0) {
      ++unmatched;
    } else {
      mesh.triangles.push_back(facet.first);
      mesh.triangle_refs.push_back(facet.second);
    }
  };
  // One pass over the cells of the complex, in CGAL's order: the
  // tetrahedron, checked on the coordinates as written, then the surface
  // facets the cell writes: the facet's only cell in the complex, or of two
  // the one made first. A facet of CGAL's complex with no cell in the
  // complex on either side bounds no tetrahedron (seen on the faulted
  // model's side planes, 8-20 of them at 250k tetrahedra with two threads);
  // written, it would be a stray triangle that FLAC3D's face groups cannot
  // take, so it is left out.
  std::size_t surface_facets = 0;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    Tetrahedron t{id(c->vertex(0)), id(c->vertex(1)), id(c->vertex(2)), id(c->vertex(3))};
    if (CGAL::orientation(cgal_point(t[0]), cgal_point(t[1]), cgal_point(t[2]), cgal_point(t[3])) == CGAL::NEGATIVE) {
      std::swap(t[0], t[1]);
      ++result.flipped_tetrahedra;
    }
    mesh.tetrahedra.push_back(t);
    mesh.tetrahedron_refs.push_back(static_cast<int>(c3t3.subdomain_index(c)));
    for (int i = 0; i < 4; ++i) {
      if (!c->is_facet_on_surface(i)) continue;
      const auto mirror = c->neighbor(i);
      if (c3t3.is_in_complex(mirror) && mirror->time_stamp() < c->time_stamp()) continue;
      ++surface_facets;
      add(surface_triangle(c, i));
    }
  }
  if (const std::size_t facets = c3t3.number_of_facets_in_complex(); facets != surface_facets && run.note)
    run.note(std::to_string(facets - surface_facets) +
             " surface triangles of CGAL's complex bound no tetrahedron; left out");
  if (unmatched > 0 && run.note)
    run.note(std::to_string(unmatched) + " boundary triangles had a patch id of no input surface and were left out");
  // Feature edges from each curve vertex's neighbours along its curves, not
  // edges_in_complex: that visits every edge of the triangulation, circling
  // around each, and looks it up in the complex's map (0.25 s of 0.3 s here
  // at 250k tetrahedra). Each edge once, from its end with the smaller id,
  // neighbours in id order: the same order whatever the handles' addresses.
  // Only edges between vertices of the tetrahedra: a curve can run through a
  // pocket no cell of the complex fills (seen on Claudius, where a horizon
  // meets a fault at a small angle), and its vertices would be isolated.
  std::vector<std::pair<Vertex_handle, typename C3t3::Curve_index>> along;
  std::vector<std::pair<std::uint32_t, int>> ends;
  std::size_t edges_off_the_mesh = 0;
  for (auto v : c3t3.triangulation().finite_vertex_handles()) {
    if (v->in_dimension() > 1 || v->in_dimension() < 0) continue;
    along.clear();
    c3t3.adjacent_vertices_in_complex(v, std::back_inserter(along));
    if (along.empty()) continue;
    const std::uint32_t here = ids[v->time_stamp()];
    ends.clear();
    for (const auto& [w, curve] : along) {
      const std::uint32_t there = ids[w->time_stamp()];
      if (here == kUnset || there == kUnset)
        edges_off_the_mesh += v->time_stamp() < w->time_stamp();  // each edge once
      else if (here < there)
        ends.emplace_back(there, static_cast<int>(curve));
    }
    std::sort(ends.begin(), ends.end());
    for (const auto& [there, curve] : ends) {
      mesh.edges.push_back(Edge{here, there});
      mesh.edge_refs.push_back(curve);
    }
  }
  if (edges_off_the_mesh > 0 && run.note)
    run.note(std::to_string(edges_off_the_mesh) + " feature edges with an end on no tetrahedron left out");
  for (const Subdomain& s : run.complex.subdomains)
    if (!s.name.empty()) mesh.subdomain_names[s.id] = s.name;
  for (std::size_t s = 0; s < run.complex.surfaces.size(); ++s)
    mesh.surface_names[static_cast<int>(s) + 1] = run.complex.surfaces[s].name;
}

}  // namespace geotet::detail
