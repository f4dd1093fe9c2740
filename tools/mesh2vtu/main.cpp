// mesh2vtu: a tetrahedral mesh (Medit, Gmsh, VTK) as a VTK XML unstructured grid.
#include "geotet/atomic_output.hpp"
#include "geotet/cli_io.hpp"
#include "geotet/quality.hpp"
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
  return tool.run(argc, argv, [&] {
    if (is_stdout_name(output) || is_stdout_name(surfaces))
      throw geotet::Error(is_stdout_name(output) ? "-o" : "--surfaces",
                          "VTK writes files: give a file name, not '-' (standard output)");
    const geotet::TetMesh mesh = input.read(tool);
    if (mesh.tetrahedra.empty()) throw geotet::RejectedError(input.input, "the mesh has no tetrahedra");
    geotet::VtuWriteOptions options;
    options.names = !no_names;
    options.progress = tool.progress();
    if (quality) options.cell_arrays = quality_arrays(mesh);
    geotet::AtomicOutput out(output, true);
    std::unique_ptr<geotet::AtomicOutput> surface_out;
    if (!surfaces.empty()) surface_out = std::make_unique<geotet::AtomicOutput>(surfaces, true);
    const geotet::VtuSummary summary = geotet::write_vtu(out.temporary_path(), mesh, options);
    if (surface_out) {
      const geotet::VtpSummary s =
          geotet::write_surfaces_vtp(surface_out->temporary_path(), mesh, options.names, break_angle);
      for (const std::string& w : s.warnings) tool.warning(w);
      if (s.from_skin)
        tool.info("the mesh has no triangles: " + surfaces + " holds its boundary, one surface per skin side");
      tool.detail("wrote " + std::to_string(s.triangles) + " triangles to " + surfaces);
    }
    out.commit();
    if (surface_out) surface_out->commit();
    for (const std::string& w : summary.warnings) tool.warning(w);
    if (summary.flat_cells) tool.warning(std::to_string(summary.flat_cells) + " tetrahedra have zero volume");
    if (summary.reoriented_cells)
      tool.detail(std::to_string(summary.reoriented_cells) + " cells reordered to be right-handed");
    tool.detail("wrote " + std::to_string(summary.points) + " points and " + std::to_string(summary.cells) + " cells");
    return geotet::kExitOk;
  });
}
