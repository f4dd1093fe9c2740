// mesh2flac3d: a tetrahedral mesh (Medit, Gmsh, VTK) as a FLAC3D grid.
#include "geotet/atomic_output.hpp"
#include "geotet/cli_io.hpp"
#include "geotet/flac3d.hpp"
#include "geotet/stopwatch.hpp"
#include "geotet/tool.hpp"

int main(int argc, char** argv) {
  geotet::Tool tool("mesh2flac3d",
                    "Convert a tetrahedral mesh (Medit .mesh, Gmsh .msh, VTK .vtu) to a FLAC3D grid (.f3grid).");
  geotet::MeshInputOptions input;
  std::string output = "-";
  geotet::Flac3dOptions options;
  input.add_to(tool.app());
  tool.app().add_option("-o,--output", output, "Output grid (.f3grid; '-' or none: standard output)");
  tool.app()
      .add_option("--slot", options.slot, "Slot of the zone groups and of the surfaces' face groups")
      ->default_val("Default");
  tool.app()
      .add_option("--break-angle", options.break_angle_deg,
                  "Degrees: skin faces whose normals turn by more than this across an edge start a new side")
      ->default_val(45.0)
      ->check(geotet::cli::number_in(0, 180));
  tool.app().add_flag("--legacy", options.legacy,
                      "Write the FLAC3D 5 .flac3d format (zones and zone groups; no faces)");
  return tool.run(argc, argv, [&] {
    geotet::Stopwatch clock;
    const geotet::TetMesh mesh = input.read(tool);
    tool.detail("mesh read in " + clock.elapsed());
    options.progress = tool.progress();
    options.source = input.label();
    clock = geotet::Stopwatch();
    geotet::AtomicOutput out(output);
    const geotet::Flac3dSummary summary = geotet::write_flac3d(out.stream(), mesh, options);
    const double prepared = clock.seconds() - summary.write_seconds;
    const geotet::Stopwatch committing;
    out.commit();
    tool.detail("zones, faces and groups in " + geotet::seconds_text(prepared) + "; grid written in " +
                geotet::seconds_text(summary.write_seconds) + ", committed (fsync, rename) in " +
                geotet::seconds_text(committing.seconds()));
    for (const std::string& w : summary.warnings) tool.warning(w);
    if (summary.unused_vertices)
      tool.detail(std::to_string(summary.unused_vertices) + " vertices used by no tetrahedron were left out");
    if (summary.reoriented_zones)
      tool.detail(std::to_string(summary.reoriented_zones) + " zones reordered to be right-handed");
    tool.detail("wrote " + std::to_string(summary.gridpoints) + " gridpoints, " + std::to_string(summary.zones) +
                " zones, " + std::to_string(summary.faces) + " faces");
    for (const auto& g : summary.zone_groups)
      tool.detail("zone group '" + g.name + "' (slot " + g.slot + "): " + std::to_string(g.size) + " zones");
    for (const auto& g : summary.face_groups)
      tool.detail("face group '" + g.name + "' (slot " + g.slot + "): " + std::to_string(g.size) + " faces");
    return geotet::kExitOk;
  });
}
