// Tetrahedral meshes from other tools into a TetMesh, in any format GeoTet
// reads: Medit .mesh (ours, with names, or anyone's; medit.hpp), Gmsh .msh
// ASCII 2.2 and 4.1 (gmsh.hpp) and VTK .vtu (vtu.hpp).
#pragma once

#include <string>

#include "geotet/mesh_format.hpp"
#include "geotet/tet_mesh.hpp"

namespace geotet {

// Reads `path` ("-" is standard input) in `format`, or by extension and then
// by content when automatic.
TetMesh read_any_mesh(const std::string& path, MeshFormat format = MeshFormat::automatic,
                      const MeshReadOptions& options = {}, MeshReadReport* report = nullptr);

}  // namespace geotet
