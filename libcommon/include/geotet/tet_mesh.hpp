// A tetrahedral mesh with the contents GeoTet uses: vertices,
// boundary/interface triangles (ref = input surface id), tetrahedra (ref =
// subdomain id), feature edges, and the names of subdomains and surfaces.
// Read and written by the mesh formats (mesh_io.hpp, medit.hpp, vtu.hpp, ...).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "geotet/model.hpp"

namespace geotet {

using Tetrahedron = std::array<std::uint32_t, 4>;
using Edge = std::array<std::uint32_t, 2>;

struct TetMesh {
  std::vector<Point> vertices;
  std::vector<int> vertex_refs;
  std::vector<Triangle> triangles;
  std::vector<int> triangle_refs;
  std::vector<Tetrahedron> tetrahedra;
  std::vector<int> tetrahedron_refs;
  std::vector<Edge> edges;
  std::vector<int> edge_refs;
  std::map<int, std::string> subdomain_names;
  std::map<int, std::string> surface_names;
};

}  // namespace geotet
