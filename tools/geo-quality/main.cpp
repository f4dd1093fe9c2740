// geo-quality: element quality of a tetrahedral mesh, gates for make and CI,
// and the mesh's fidelity to the labelled model it came from.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "geotet/atomic_output.hpp"
#include "geotet/cli_io.hpp"
#include "geotet/model_io.hpp"
#include "geotet/quality.hpp"
#include "geotet/stopwatch.hpp"
#include "geotet/tool.hpp"

int main(int argc, char** argv) {
  geotet::Tool tool(
      "geo-quality",
      "Report the element quality of a tetrahedral mesh (Medit .mesh, Gmsh .msh, VTK .vtu), check it against "
      "gates and against the model it came from.");
  geotet::MeshInputOptions input;
  std::string output = "-";
  std::string format = "text";
  std::string plot;
  std::string against;
  std::vector<std::string> requires_;
  geotet::QualityOptions options;
  geotet::FidelityOptions fidelity;
  auto& app = tool.app();
  input.add_to(app);
  app.add_option("-o,--output", output, "Write the report to this file instead of standard output")->default_val("-");
  app.add_option("--format", format, "Report format: text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->default_val("text");
  app.add_option("--plot", plot, "Write one SVG histogram per metric into this folder");
  app.add_option("--bins", options.bins, "Histogram bins")->check(CLI::Range(1, 1000))->default_val(20);
  app.add_option("--require", requires_,
                 "Gate: [SUBDOMAIN:]METRIC[.STAT] OP NUMBER, e.g. 'min_dihedral>=10', 'skew.p99<0.9' (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--against", against,
                 "The labelled model the mesh came from (.gtc or any model format): check volumes "
                 "and distances per stratum");
  app.add_option("--max-volume-error", fidelity.max_volume_error,
                 "With --against: largest relative volume error of a stratum")
      ->check(geotet::cli::number_in(0, HUGE_VAL))
      ->default_val(0.01);
  app.add_option(
         "--max-distance", fidelity.max_distance,
         "With --against: largest distance of a boundary vertex to the model, relative to its bounding-box diagonal")
      ->check(geotet::cli::number_in(0, HUGE_VAL))
      ->default_val(0.01);
  app.add_option("--max-surface-distance", fidelity.max_surface_distance,
                 "With --against: largest distance of a point of a surface triangle (vertex, centroid, edge midpoint) "
                 "to its own surface of the model, relative to the diagonal (default: reported, no limit)")
      ->check(geotet::cli::number_in(0, HUGE_VAL));
  return tool.run(argc, argv, [&] {
    const std::vector<geotet::Requirement> requirements = geotet::parse_requirements(requires_);
    for (const geotet::Requirement& r : requirements)
      if (r.percentile >= 0 &&
          std::find(options.percentiles.begin(), options.percentiles.end(), r.percentile) == options.percentiles.end())
        options.percentiles.push_back(r.percentile);
    geotet::Stopwatch clock;
    options.progress = tool.progress();
    const geotet::TetMesh mesh = input.read(tool);
    tool.detail("mesh read in " + clock.elapsed());
    clock = geotet::Stopwatch();
    geotet::QualityReport report = geotet::compute_quality(mesh, options, input.label());
    tool.detail("metrics and summaries in " + clock.elapsed());
    if (!against.empty()) {
      clock = geotet::Stopwatch();
      const geotet::SurfaceComplex model = geotet::read_models({against});
      report.fidelity = geotet::check_fidelity(mesh, model, fidelity);
      report.fidelity->model = against;
      tool.detail("fidelity check in " + clock.elapsed());
    }
    report.requirements = geotet::evaluate(requirements, report);
    geotet::collect_failures(report);

    geotet::AtomicOutput out(output);
    if (format == "json")
      geotet::write_quality_json(out.stream(), report);
    else
      geotet::write_quality_text(out.stream(), report);
    out.commit();
    if (!plot.empty()) geotet::write_quality_svgs(plot, report);

    for (const auto& r : report.requirements)
      if (r.passed) tool.detail("--require '" + r.requirement.text + "': ok, " + r.message);
    if (report.fidelity)
      for (const std::string& note : report.fidelity->notes) tool.warning(note);
    for (const std::string& f : report.failures) std::cerr << tool.name() << ": error: " << f << '\n';
    return report.failures.empty() ? geotet::kExitOk : geotet::kExitRejected;
  });
}
