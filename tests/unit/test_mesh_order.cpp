// The mesh renumbered for locality (mesher/mesh_order.hpp): a jittered grid of
// tetrahedra, numbered at random, keeps every tetrahedron (as the same
// points, in the same corner order, with its ref), triangle and feature edge;
// the vertex numbers follow space, the tetrahedra their smallest vertex, and
// the result does not depend on the order the mesh came in.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "geotet/geometry.hpp"
#include "mesher/mesh_order.hpp"

namespace geotet {
namespace {

// n^3 cubes, six tetrahedra each, vertices shuffled; the ref is the cube's layer.
TetMesh shuffled_grid(int n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  const int m = n + 1;
  std::vector<std::uint32_t> number(static_cast<std::size_t>(m * m * m));
  std::iota(number.begin(), number.end(), 0u);
  std::shuffle(number.begin(), number.end(), random);
  TetMesh mesh;
  mesh.vertices.resize(number.size());
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i)
        mesh.vertices[number[static_cast<std::size_t>((k * m + j) * m + i)]] =
            Point{i + jitter(random), j + jitter(random), k + jitter(random)};
  mesh.vertex_refs.assign(mesh.vertices.size(), 0);
  const auto at = [&](int i, int j, int k) { return number[static_cast<std::size_t>((k * m + j) * m + i)]; };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::uint32_t c[8] = {at(i, j, k),     at(i + 1, j, k),     at(i + 1, j + 1, k),     at(i, j + 1, k),
                                    at(i, j, k + 1), at(i + 1, j, k + 1), at(i + 1, j + 1, k + 1), at(i, j + 1, k + 1)};
        // Kuhn's six tetrahedra around the diagonal 0-6.
        const int path[6][2] = {{1, 2}, {2, 3}, {3, 7}, {7, 4}, {4, 5}, {5, 1}};
        for (const auto& p : path) {
          mesh.tetrahedra.push_back(Tetrahedron{c[0], c[p[0]], c[p[1]], c[6]});
          mesh.tetrahedron_refs.push_back(k + 1);
        }
      }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {  // the bottom, as triangles with ref 1
      mesh.triangles.push_back(Triangle{at(i, j, 0), at(i + 1, j, 0), at(i + 1, j + 1, 0)});
      mesh.triangle_refs.push_back(1);
    }
  for (int i = 0; i < n; ++i) {  // an edge along x, written from its larger end
    mesh.edges.push_back(Edge{std::max(at(i, 0, 0), at(i + 1, 0, 0)), std::min(at(i, 0, 0), at(i + 1, 0, 0))});
    mesh.edge_refs.push_back(7);
  }
  return mesh;
}

using PointTet = std::tuple<std::array<Point, 4>, int>;
std::vector<PointTet> tets_as_points(const TetMesh& mesh) {
  std::vector<PointTet> r;
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    std::array<Point, 4> p;
    for (int i = 0; i < 4; ++i) p[i] = mesh.vertices[mesh.tetrahedra[t][i]];
    r.emplace_back(p, mesh.tetrahedron_refs[t]);
  }
  std::sort(r.begin(), r.end());
  return r;
}

TEST(MeshOrder, KeepsTheMeshAndNumbersAlongSpace) {
  TetMesh mesh = shuffled_grid(12, 1);
  const std::vector<PointTet> before = tets_as_points(mesh);
  std::set<std::array<Point, 3>> triangles_before;
  for (const Triangle& t : mesh.triangles)
    triangles_before.insert({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
  const std::vector<Point> frame = mesh.vertices;
  detail::order_for_locality(mesh, frame);

  EXPECT_EQ(tets_as_points(mesh), before) << "a tetrahedron, its corner order or its ref changed";
  std::set<std::array<Point, 3>> triangles_after;
  for (const Triangle& t : mesh.triangles)
    triangles_after.insert({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
  EXPECT_EQ(triangles_after, triangles_before) << "a triangle or its facing changed";
  ASSERT_EQ(mesh.edges.size(), 12u);
  for (std::size_t e = 0; e < mesh.edges.size(); ++e) {
    EXPECT_LT(mesh.edges[e][0], mesh.edges[e][1]);
    if (e > 0) EXPECT_LT(mesh.edges[e - 1], mesh.edges[e]);
    EXPECT_EQ(mesh.edge_refs[e], 7);
    EXPECT_NEAR(distance(mesh.vertices[mesh.edges[e][0]], mesh.vertices[mesh.edges[e][1]]), 1.0, 0.6);
  }
  // Along the curve, consecutive vertices are neighbours in space: the mean
  // step is about a grid spacing, where the shuffled order's is a third of
  // the grid's width.
  double step = 0;
  for (std::size_t v = 1; v < mesh.vertices.size(); ++v) step += distance(mesh.vertices[v - 1], mesh.vertices[v]);
  step /= static_cast<double>(mesh.vertices.size() - 1);
  EXPECT_LT(step, 1.6);
  for (std::size_t t = 1; t < mesh.tetrahedra.size(); ++t) {
    const auto smallest = [&](std::size_t i) {
      return *std::min_element(mesh.tetrahedra[i].begin(), mesh.tetrahedra[i].end());
    };
    ASSERT_LE(smallest(t - 1), smallest(t)) << "tetrahedra not sorted by their smallest vertex at " << t;
  }
}

TEST(MeshOrder, TheSameMeshInAnotherOrderGetsTheSameNumbers) {
  const TetMesh a = shuffled_grid(6, 2);
  // b: a's mesh with its vertices renumbered and its elements reordered.
  TetMesh b = a;
  std::mt19937 random(5);
  std::vector<std::uint32_t> number(a.vertices.size());
  std::iota(number.begin(), number.end(), 0u);
  std::shuffle(number.begin(), number.end(), random);
  for (std::size_t v = 0; v < number.size(); ++v) b.vertices[number[v]] = a.vertices[v];
  for (Tetrahedron& t : b.tetrahedra)
    for (std::uint32_t& v : t) v = number[v];
  for (Triangle& t : b.triangles)
    for (std::uint32_t& v : t) v = number[v];
  for (Edge& e : b.edges)
    for (std::uint32_t& v : e) v = number[v];
  std::reverse(b.tetrahedra.begin(), b.tetrahedra.end());
  std::reverse(b.tetrahedron_refs.begin(), b.tetrahedron_refs.end());
  std::reverse(b.triangles.begin(), b.triangles.end());
  std::reverse(b.edges.begin(), b.edges.end());

  TetMesh ordered_a = a;
  detail::order_for_locality(ordered_a, ordered_a.vertices);
  detail::order_for_locality(b, b.vertices);
  EXPECT_EQ(b.vertices, ordered_a.vertices);
  EXPECT_EQ(b.tetrahedra, ordered_a.tetrahedra);
  EXPECT_EQ(b.tetrahedron_refs, ordered_a.tetrahedron_refs);
  EXPECT_EQ(b.triangles, ordered_a.triangles);
  EXPECT_EQ(b.edges, ordered_a.edges);
  // And ordering again changes nothing.
  TetMesh again = ordered_a;
  detail::order_for_locality(again, again.vertices);
  EXPECT_EQ(again.vertices, ordered_a.vertices);
  EXPECT_EQ(again.tetrahedra, ordered_a.tetrahedra);
  EXPECT_EQ(again.triangles, ordered_a.triangles);
}

}  // namespace
}  // namespace geotet
