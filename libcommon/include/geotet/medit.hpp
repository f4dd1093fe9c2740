// Medit ASCII .mesh, GeoTet's own mesh format: TetMesh's contents, the names
// in comment lines ("# subdomain 3 sandstone", "# surface 7 fault_1").
#pragma once

#include <istream>
#include <ostream>
#include <string>

#include "geotet/mesh_format.hpp"
#include "geotet/progress.hpp"
#include "geotet/tet_mesh.hpp"

namespace geotet {

// Medit ASCII .mesh (MeshVersionFormatted 1 or 2). Indices are 1-based in the
// file, 0-based in memory. Unknown sections are skipped; errors name file:line.
TetMesh read_medit(std::istream& in, const std::string& label, const MeshReadOptions& options = {});
TetMesh read_medit_file(const std::string& path, const MeshReadOptions& options = {});
// Writes coordinates losslessly (max_digits10) and the name comments.
void write_medit(std::ostream& out, const TetMesh& mesh, const ProgressCallback& progress = {});

}  // namespace geotet
