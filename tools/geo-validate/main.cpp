// geo-validate: is the model a valid surface complex? The gate in front of the mesher.
#include <cmath>
#include <iostream>
#include <limits>

#include "geotet/atomic_output.hpp"
#include "geotet/cli_io.hpp"
#include "geotet/tool.hpp"
#include "geotet/validate.hpp"

int main(int argc, char** argv) {
  geotet::Tool tool("geo-validate",
                    "Check that a model is a valid surface complex (no self-intersection, surfaces disjoint or sharing "
                    "border edges, no isolated points) and report what will hurt meshing.");
  geotet::ModelInputOptions input;
  input.add_to(tool.app(), "Surface model files (several make one model)");
  std::string format = "text";
  bool strict = false;
  std::size_t max_listed = 10;
  std::string problems_file;
  std::string output = "-";
  geotet::ValidateOptions options;
  auto& app = tool.app();
  app.add_option("-o,--output", output, "Write the report to FILE ('-' or none: standard output)")->type_name("FILE");
  app.add_option("--format", format, "Report format: text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->default_val("text");
  app.add_flag("--strict", strict, "Warnings make the model invalid too (exit 1)");
  auto* listed = app.add_option("--max-listed", max_listed,
                                "Problems listed per check (text default 10; JSON lists all unless this is given)")
                     ->type_name("N")
                     ->check(geotet::cli::count_at_least(0));
  app.add_option("--write-problems", problems_file,
                 "Write the offending triangles, edges and vertices to FILE (.vtp with a 'check' cell field, or .obj "
                 "with a group per check)")
      ->type_name("FILE")
      ->check(
          [](const std::string& path) -> std::string {
            auto ends = [&](const std::string& ext) {
              return path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
            };
            return ends(".vtp") || ends(".obj") ? "" : "name the file .vtp (VTK, for ParaView) or .obj";
          },
          "FILE");
  app.add_option("--gap-tolerance", options.gap_tolerance,
                 "Near gaps: free-border vertices closer than this fraction of the bounding-box diagonal to another "
                 "surface")
      ->type_name("R")
      ->check(geotet::cli::number_in(0, 1))
      ->default_val(options.gap_tolerance);
  app.add_option("--short-edge-ratio", options.short_edge_ratio,
                 "Short edges: shorter than this fraction of the median edge")
      ->type_name("R")
      ->check(geotet::cli::number_in(0, 1))
      ->default_val(options.short_edge_ratio);
  app.add_option("--tangent-angle", options.tangent_angle,
                 "Near-tangent junctions: two surfaces meeting at an edge at less than this dihedral angle (degrees)")
      ->type_name("DEGREES")
      ->check(geotet::cli::number_in(0, 180))
      ->default_val(options.tangent_angle);
  app.add_option("--corner-angle", options.corner_angle,
                 "Feature corners: feature curves meeting at a vertex at less than this angle (degrees)")
      ->type_name("DEGREES")
      ->check(geotet::cli::number_in(0, 180))
      ->default_val(options.corner_angle);
  app.add_option("--curve-distance", options.curve_distance,
                 "Close curves: feature curves that do not meet at a corner and come closer than this (0: half the "
                 "median edge length)")
      ->type_name("D")
      ->check(geotet::cli::number_in(0, HUGE_VAL))
      ->default_val(options.curve_distance);
  return tool.run(argc, argv, [&] {
    const geotet::SurfaceComplex complex = input.read(tool);
    const geotet::ValidationReport report = geotet::validate_complex(complex, options, tool.progress());
    if (!problems_file.empty()) geotet::write_problems_file(problems_file, complex, report);
    geotet::AtomicOutput out(output);
    if (format == "json")
      geotet::write_validation_json(out.stream(), complex, report, strict,
                                    listed->count() ? max_listed : std::numeric_limits<std::size_t>::max());
    else
      geotet::write_validation_text(out.stream(), complex, report, strict, max_listed);
    out.commit();
    const bool passed = report.passed(strict);
    tool.detail(passed ? "the model is a valid surface complex" : "the model is not a valid surface complex");
    return passed ? geotet::kExitOk : geotet::kExitRejected;
  });
}
