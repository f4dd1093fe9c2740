#include "geotet/cli_io.hpp"

#include "geotet/atomic_output.hpp"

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

void write_complex_file(const std::string& path, const SurfaceComplex& complex) {
  AtomicOutput out(path);
  write_complex(out.stream(), complex);
  out.commit();
}

}  // namespace geotet
