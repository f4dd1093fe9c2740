#include "mesh_order.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Hilbert_policy_tags.h>
#include <CGAL/Hilbert_sort_3.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/property_map.h>

namespace geotet::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Old vertex id -> new, along a Hilbert curve (median policy: no random
// choice, so the same points give the same order; in parallel, the same
// order with any number of threads).
std::vector<std::uint32_t> hilbert_numbers(const std::vector<Point>& vertices) {
  std::vector<K::Point_3> points;
  points.reserve(vertices.size());
  for (const Point& p : vertices) points.emplace_back(p[0], p[1], p[2]);
  std::vector<std::uint32_t> order(vertices.size());
  std::iota(order.begin(), order.end(), 0u);
  const auto map = CGAL::make_property_map(static_cast<const std::vector<K::Point_3>&>(points));
  using Traits = CGAL::Spatial_sort_traits_adapter_3<K, std::remove_const_t<decltype(map)>>;
  const CGAL::Hilbert_sort_3<Traits, CGAL::Hilbert_sort_median_policy, CGAL::Parallel_if_available_tag> sort{
      Traits(map)};
  sort(order.begin(), order.end());
  std::vector<std::uint32_t> number(vertices.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) number[order[i]] = i;
  return number;
}

template <class T>
std::vector<T> permuted(const std::vector<T>& values, const std::vector<std::uint32_t>& number) {
  std::vector<T> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) out[number[i]] = values[i];
  return out;
}

}  // namespace

void order_for_locality(TetMesh& mesh, const std::vector<Point>& sort_by) {
  if (mesh.vertices.empty()) return;
  const std::vector<std::uint32_t> number = hilbert_numbers(sort_by);
  mesh.vertices = permuted(mesh.vertices, number);
  if (mesh.vertex_refs.size() == number.size()) mesh.vertex_refs = permuted(mesh.vertex_refs, number);
  for (Tetrahedron& t : mesh.tetrahedra)
    for (std::uint32_t& v : t) v = number[v];
  for (Triangle& t : mesh.triangles)
    for (std::uint32_t& v : t) v = number[v];

  // Tetrahedra by their smallest vertex, in their old order within one
  // (a counting sort: linear, stable).
  const auto smallest = [](const Tetrahedron& t) { return std::min(std::min(t[0], t[1]), std::min(t[2], t[3])); };
  std::vector<std::uint32_t> start(mesh.vertices.size() + 1, 0);
  for (const Tetrahedron& t : mesh.tetrahedra) ++start[smallest(t) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<Tetrahedron> tetrahedra(mesh.tetrahedra.size());
  std::vector<int> refs(mesh.tetrahedron_refs.size());
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
    const std::uint32_t at = start[smallest(mesh.tetrahedra[i])]++;
    tetrahedra[at] = mesh.tetrahedra[i];
    if (!refs.empty()) refs[at] = mesh.tetrahedron_refs[i];
  }
  mesh.tetrahedra = std::move(tetrahedra);
  mesh.tetrahedron_refs = std::move(refs);

  // Feature edges from their smaller end, sorted (as CGAL's output wrote them).
  std::vector<std::tuple<std::uint32_t, std::uint32_t, int>> edges;
  edges.reserve(mesh.edges.size());
  for (std::size_t i = 0; i < mesh.edges.size(); ++i) {
    const std::uint32_t a = number[mesh.edges[i][0]], b = number[mesh.edges[i][1]];
    edges.emplace_back(std::min(a, b), std::max(a, b), i < mesh.edge_refs.size() ? mesh.edge_refs[i] : 0);
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    mesh.edges[i] = Edge{std::get<0>(edges[i]), std::get<1>(edges[i])};
    if (i < mesh.edge_refs.size()) mesh.edge_refs[i] = std::get<2>(edges[i]);
  }
}

}  // namespace geotet::detail
