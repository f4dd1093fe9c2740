// mesh2vtu: a tetrahedral mesh (Medit, Gmsh, VTK) as a VTK XML unstructured grid.
#include "geotet/atomic_output.hpp"
#include "geotet/cli_io.hpp"
#include "geotet/quality.hpp"
#include "geotet/stopwatch.hpp"
#include "geotet/tool.hpp"
#include "geotet/vtu.hpp"

namespace {

// geo-quality's per-tetrahedron metrics, one cell array each, on the input tetrahedra.
std::vector<geotet::CellArray> quality_arrays(const geotet::TetMesh& mesh) {
  std::vector<geotet::CellArray> arrays;
  for (const geotet::MetricInfo& info : geotet::all_metrics()) arrays.push_back({info.name, {}});
  for (auto& a : arrays) a.values.reserve(mesh.tetrahedra.size());
  for (const geotet::Tetrahedron& t : mesh.tetrahedra) {
    const geotet::TetQuality q =
        geotet::tet_quality(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], mesh.vertices[t[3]]);
    for (std::size_t m = 0; m < arrays.size(); ++m) arrays[m].values.push_back(q.values[m]);
  }
  return arrays;
}

bool is_stdout_name(const std::string& name) { return name == "-"; }

}  // namespace

int main(int argc, char** argv) {
  geotet::Tool tool(
      "mesh2vtu",
      "Convert a tetrahedral mesh (Medit .mesh, Gmsh .msh, VTK .vtu) to a VTK XML unstructured grid (.vtu).");
  geotet::MeshInputOptions input;
  std::string output;
  std::string surfaces;
  bool quality = false;
  bool no_names = false;
  double break_angle = 45.0;
  std::string compression = "zlib";
  geotet::VtuWriteOptions options;
  input.add_to(tool.app());
  tool.app().add_option("-o,--output", output, "Output grid (.vtu; a file, not standard output)")->required();
  tool.app().add_option("--surfaces", surfaces, "Also write the boundary and interface triangles to this .vtp file");
  tool.app().add_flag("--quality", quality, "Add geo-quality's per-tetrahedron metrics as cell arrays");
  tool.app().add_flag("--no-names", no_names, "Leave out the SubdomainNames/SurfaceNames arrays (the ids stay)");
  tool.app()
      .add_option("--break-angle", break_angle,
                  "Degrees: for --surfaces of a mesh without triangles, where skin sides break")
      ->default_val(45.0)
      ->check(geotet::cli::number_in(0, 180));
  tool.app()
      .add_option("--compression", compression,
                  "How VTK compresses the data: zlib (VTK's default), lz4 (a third of the time, files 2.5 times "
                  "larger; meshio 5 cannot read it), lzma (smallest, slowest), none")
      ->check(CLI::IsMember({"zlib", "lz4", "lzma", "none"}))
      ->default_val("zlib");
  tool.app()
      .add_option("--compression-level", options.compression.level,
                  "1 (fastest) to 9 (smallest); zlib at 1 is about as small as at 5 in half the time")
      ->check(CLI::Range(1, 9))
      ->default_val(5);
  return tool.run(argc, argv, [&] {
    if (is_stdout_name(output) || is_stdout_name(surfaces))
      throw geotet::Error(is_stdout_name(output) ? "-o" : "--surfaces",
                          "VTK writes files: give a file name, not '-' (standard output)");
    geotet::Stopwatch clock;
    const geotet::TetMesh mesh = input.read(tool);
    tool.detail("mesh read in " + clock.elapsed());
    if (mesh.tetrahedra.empty()) throw geotet::RejectedError(input.input, "the mesh has no tetrahedra");
    options.compression.method = compression == "lz4"    ? geotet::VtkCompression::lz4
                                 : compression == "lzma" ? geotet::VtkCompression::lzma
                                 : compression == "none" ? geotet::VtkCompression::none
                                                         : geotet::VtkCompression::zlib;
    options.names = !no_names;
    options.progress = tool.progress();
    clock = geotet::Stopwatch();
    if (quality) options.cell_arrays = quality_arrays(mesh);
    if (quality) tool.detail("metrics in " + clock.elapsed());
    geotet::AtomicOutput out(output, true);
    std::unique_ptr<geotet::AtomicOutput> surface_out;
    if (!surfaces.empty()) surface_out = std::make_unique<geotet::AtomicOutput>(surfaces, true);
    clock = geotet::Stopwatch();
    const geotet::VtuSummary summary = geotet::write_vtu(out.temporary_path(), mesh, options);
    tool.detail("grid written in " + clock.elapsed());
    if (surface_out) {
      clock = geotet::Stopwatch();
      const geotet::VtpSummary s = geotet::write_surfaces_vtp(surface_out->temporary_path(), mesh, options.names,
                                                              break_angle, options.compression);
      for (const std::string& w : s.warnings) tool.warning(w);
      if (s.from_skin)
        tool.info("the mesh has no triangles: " + surfaces + " holds its boundary, one surface per skin side");
      tool.detail("wrote " + std::to_string(s.triangles) + " triangles to " + surfaces + " in " + clock.elapsed());
    }
    clock = geotet::Stopwatch();
    out.commit();
    if (surface_out) surface_out->commit();
    tool.detail("committed (fsync, rename) in " + geotet::seconds_text(clock.seconds()));
    for (const std::string& w : summary.warnings) tool.warning(w);
    if (summary.flat_cells) tool.warning(std::to_string(summary.flat_cells) + " tetrahedra have zero volume");
    if (summary.reoriented_cells)
      tool.detail(std::to_string(summary.reoriented_cells) + " cells reordered to be right-handed");
    tool.detail("wrote " + std::to_string(summary.points) + " points and " + std::to_string(summary.cells) + " cells");
    return geotet::kExitOk;
  });
}
