#include "geotet/cli_io.hpp"

#include "geotet/atomic_output.hpp"
#include "geotet/mesh_io.hpp"

namespace geotet {

void ModelInputOptions::add_to(CLI::App& app, const std::string& help) {
  app.add_option("INPUT", inputs, help + " ('-' or none: standard input)");
  app.add_option("--input-format", format,
                 "Format of the inputs when their names do not tell: auto, gtc, ts, ml, off, obj, stl, ply, vtp, vtk")
      ->default_val("auto");
  app.add_option("--max-elements", max_elements, "Refuse inputs with more vertices or triangles than this")
      ->check(cli::count_at_least(1))
      ->default_val(max_elements);
}

SurfaceComplex ModelInputOptions::read(const Tool& tool) const {
  ReadOptions options;
  options.format = model_format_from_name(format);
  options.max_elements = max_elements;
  std::vector<std::string> paths = inputs.empty() ? std::vector<std::string>{"-"} : inputs;
  SurfaceComplex complex = read_models(paths, options);
  tool.detail("read " + std::to_string(complex.surfaces.size()) + " surfaces, " + std::to_string(complex.part_count()) +
              " parts, " + std::to_string(complex.triangle_count()) + " triangles, " +
              std::to_string(complex.vertices.size()) + " vertices");
  if (complex.surfaces.empty()) throw RejectedError(paths.front(), "no surfaces in the input");
  return complex;
}

void MeshInputOptions::add_to(CLI::App& app) {
  app.add_option("MESH", input, "Input mesh: .mesh, .msh or .vtu ('-' or none: standard input)");
  app.add_option("--input-format", format, "Format of the input when its name does not tell: auto, mesh, msh, vtu")
      ->default_val("auto");
  app.add_option("--max-elements", max_elements, "Refuse inputs that declare more vertices or elements than this")
      ->check(cli::count_at_least(1))
      ->default_val(max_elements);
}

std::string MeshInputOptions::label() const { return input == "-" ? "<stdin>" : input; }

TetMesh MeshInputOptions::read(const Tool& tool) const {
  MeshReadOptions options;
  options.max_elements = max_elements;
  options.progress = tool.progress();
  MeshReadReport report;
  TetMesh mesh = read_any_mesh(input, mesh_format_from_name(format), options, &report);
  for (const std::string& w : report.warnings) tool.warning(w);
  tool.detail("read " + std::to_string(mesh.vertices.size()) + " vertices, " + std::to_string(mesh.tetrahedra.size()) +
              " tetrahedra, " + std::to_string(mesh.triangles.size()) + " triangles (" + to_string(report.format) +
              ")");
  return mesh;
}

void write_complex_file(const std::string& path, const SurfaceComplex& complex) {
  AtomicOutput out(path);
  write_complex(out.stream(), complex);
  out.commit();
}

}  // namespace geotet
