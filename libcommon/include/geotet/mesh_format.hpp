// What the readers of tetrahedral meshes share: the formats (Medit .mesh,
// Gmsh .msh, VTK .vtu), how a name, a path or the first bytes tell them, the
// options every reader takes and what a reader reports besides the mesh.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "geotet/progress.hpp"

namespace geotet {

enum class MeshFormat { automatic, medit, gmsh, vtu };
const char* to_string(MeshFormat format);
// From a name as given to --input-format: auto, mesh (medit), msh (gmsh), vtu.
MeshFormat mesh_format_from_name(const std::string& name);
// From the extension (.mesh, .msh, .vtu); automatic when unknown.
MeshFormat mesh_format_from_path(const std::string& path);
// From the first bytes; automatic when nothing matches.
MeshFormat mesh_format_from_content(std::string_view head);

// What a reader noticed without failing (elements it skipped and the like).
struct MeshReadReport {
  MeshFormat format = MeshFormat::automatic;
  std::vector<std::string> warnings;
};

struct MeshReadOptions {
  std::size_t max_elements = 500'000'000;
  ProgressCallback progress;      // "reading", as the share of input_bytes read
  std::uint64_t input_bytes = 0;  // the input's size, when known (read_any_mesh sets it for files)
};

}  // namespace geotet
