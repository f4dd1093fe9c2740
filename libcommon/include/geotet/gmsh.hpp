// Gmsh ASCII .msh meshes (physical groups give the subdomain and surface ids,
// $PhysicalNames their names).
#pragma once

#include <istream>
#include <string>

#include "geotet/mesh_format.hpp"
#include "geotet/tet_mesh.hpp"

namespace geotet {

// Gmsh ASCII .msh, versions 2.2 and 4.1. Tetrahedra become TetMesh
// tetrahedra with the first physical tag of their element (2.2) or entity
// (4.1) as ref, or the elementary tag when there is no physical group;
// triangles likewise (once per physical surface they belong to). Second-order
// elements keep their corner nodes; points, lines and quadrangles are
// skipped; other volume elements are rejected. Names of physical groups of
// dimension 3 go to subdomain_names, of dimension 2 to surface_names.
TetMesh read_gmsh(std::istream& in, const std::string& label, const MeshReadOptions& options = {},
                  MeshReadReport* report = nullptr);

}  // namespace geotet
