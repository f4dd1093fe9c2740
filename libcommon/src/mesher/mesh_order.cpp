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
  // The curve's medians split ties by the order they are given: start from
  // the points' own order, so that the numbers depend on the points alone.
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return vertices[a] < vertices[b]; });
  const auto map = CGAL::make_property_map(static_cast<const std::vector<K::Point_3>&>(points));
  using Traits = CGAL::Spatial_sort_traits_adapter_3<K, std::remove_const_t<decltype(map)>>;
  const CGAL::Hilbert_sort_3<Traits, CGAL::Hilbert_sort_median_policy, CGAL::Parallel_if_available_tag> sort{
      Traits(map)};
  sort(order.begin(), order.end());
  std::vector<std::uint32_t> number(vertices.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) number[order[i]] = i;
  return number;
}

// Elements (tetrahedra or triangles, with their refs) by their corners,
// smallest first: a counting sort by the smallest corner (linear), then
// each vertex's few by the rest, so that the order depends on the
// elements alone, not on the order they came in.
template <std::size_t N>
void sort_by_corners(std::vector<std::array<std::uint32_t, N>>& elements, std::vector<int>& refs,
                     std::size_t vertices) {
  using Element = std::array<std::uint32_t, N>;
  std::vector<Element> corners(elements);  // each element's corners, sorted: the smallest first
  for (Element& e : corners) std::sort(e.begin(), e.end());
  std::vector<std::uint32_t> start(vertices + 1, 0);
  for (const Element& e : corners) ++start[e[0] + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> order(elements.size());
  {
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < elements.size(); ++i) order[next[corners[i][0]]++] = i;
  }
  for (std::size_t v = 0; v < vertices; ++v)
    std::sort(order.begin() + start[v], order.begin() + start[v + 1],
              [&](std::uint32_t a, std::uint32_t b) { return std::pair(corners[a], a) < std::pair(corners[b], b); });
  std::vector<Element> sorted(elements.size());
  std::vector<int> sorted_refs(refs.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted[i] = elements[order[i]];
    if (!refs.empty()) sorted_refs[i] = refs[order[i]];
  }
  elements = std::move(sorted);
  refs = std::move(sorted_refs);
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

  sort_by_corners(mesh.tetrahedra, mesh.tetrahedron_refs, mesh.vertices.size());
  sort_by_corners(mesh.triangles, mesh.triangle_refs, mesh.vertices.size());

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
