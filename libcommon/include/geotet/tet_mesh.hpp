// A tetrahedral mesh with the Medit .mesh contents GeoTet uses: vertices,
// boundary/interface triangles (ref = input surface id), tetrahedra (ref =
// subdomain id), feature edges, and the names carried in comment lines
// ("# subdomain 3 sandstone", "# surface 7 fault_1").
#pragma once

#include <array>
#include <cstdint>
#include <istream>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "geotet/model.hpp"
#include "geotet/progress.hpp"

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

struct MeshReadOptions {
  std::size_t max_elements = 500'000'000;
  ProgressCallback progress;    // "reading", as the share of input_bytes read
  std::uint64_t input_bytes = 0;  // the input's size, when known (read_any_mesh sets it for files)
};

// Medit ASCII .mesh (MeshVersionFormatted 1 or 2). Indices are 1-based in the
// file, 0-based in memory. Unknown sections are skipped; errors name file:line.
TetMesh read_medit(std::istream& in, const std::string& label, const MeshReadOptions& options = {});
TetMesh read_medit_file(const std::string& path, const MeshReadOptions& options = {});
// Writes coordinates losslessly (max_digits10) and the name comments.
void write_medit(std::ostream& out, const TetMesh& mesh, const ProgressCallback& progress = {});

// Signed volume of a tetrahedron: det[p1-p0, p2-p0, p3-p0] / 6.
double signed_volume(const Point& p0, const Point& p1, const Point& p2, const Point& p3);

}  // namespace geotet
