// Input and output options the tools share: the surface tools' INPUT... ("-"
// or none = stdin), --input-format, -o OUTPUT ("-" or none = stdout, written
// atomically); the mesh tools' MESH, --input-format and --max-elements.
#pragma once

#include <string>
#include <vector>

#include "geotet/mesh_format.hpp"
#include "geotet/model_io.hpp"
#include "geotet/tet_mesh.hpp"
#include "geotet/tool.hpp"

namespace geotet {

struct ModelInputOptions {
  std::vector<std::string> inputs;
  std::string format = "auto";
  std::size_t max_elements = ReadOptions{}.max_elements;

  void add_to(CLI::App& app, const std::string& help);
  SurfaceComplex read(const Tool& tool) const;
};

// The input of the tools that read a tetrahedral mesh (geo-quality, mesh2flac3d,
// mesh2vtu): one of the formats mesh_io.hpp reads, told by --input-format, the
// extension or the content.
struct MeshInputOptions {
  std::string input = "-";
  std::string format = "auto";
  std::size_t max_elements = MeshReadOptions{}.max_elements;

  void add_to(CLI::App& app);
  // "<stdin>" or the path, as messages name the input.
  std::string label() const;
  // Reads the mesh with the tool's progress; the reader's warnings go to the
  // tool, the counts to -v.
  TetMesh read(const Tool& tool) const;
};

// Writes the complex to `path` ("-" = stdout) atomically.
void write_complex_file(const std::string& path, const SurfaceComplex& complex);

}  // namespace geotet
