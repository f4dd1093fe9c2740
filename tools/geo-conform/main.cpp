// geo-conform: make a modeller's surfaces a valid surface complex (box, clip,
// extend, intersect, trim, clean), reporting every change.
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "geotet/atomic_output.hpp"
#include "geotet/cli_io.hpp"
#include "geotet/conform.hpp"
#include "geotet/model_io.hpp"
#include "geotet/tool.hpp"

int main(int argc, char** argv) {
  geotet::Tool tool("geo-conform",
                    "Make a modeller's surfaces a valid surface complex: box, clip, extend, intersect, trim and clean, "
                    "reporting every change.");
  geotet::ModelInputOptions input;
  input.add_to(tool.app(), "Surface model files (several make one model)");
  auto& app = tool.app();
  std::string output = "-", box_text, box_surface, report_file, format = "text";
  bool dry_run = false;
  geotet::ConformOptions options;
  app.add_option("-o,--output", output, "Output complex (.gtc; '-': standard output)")->default_val("-");
  auto* box_option =
      app.add_option("--box", box_text,
                     "The model box: XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX, or 'auto' (the surfaces' bounding box)")
          ->type_name("BOX");
  app.add_option("--box-surface", box_surface, "The model box as a closed axis-aligned box surface in any input format")
      ->type_name("FILE")
      ->excludes(box_option);
  app.add_option("--top", options.top,
                 "The surface (by name) that is the top of the model where it lies inside the box: everything above "
                 "it is cut away")
      ->type_name("NAME");
  const auto add_distance = [&](const char* name, double& value, const char* help, const char* type = "D") {
    app.add_option(name, value, help)->type_name(type)->check(geotet::cli::number_in(0, HUGE_VAL));
  };
  add_distance("--extend", options.extend,
               "Extend free borders that stop within D of a wall or of another surface (default: 3 percent of the "
               "box diagonal; 0: none)");
  add_distance("--trim", options.trim,
               "Remove pieces that dangle past a surface they cross by less than D (default: 1 percent of the box "
               "diagonal; 0: only the extension's own overshoot)");
  add_distance("--snap", options.snap, "Weld vertices closer than D (default: a millionth of the box diagonal)");
  add_distance("--min-cell", options.min_cell,
               "Merge cells of a smaller volume than V into a neighbour (default: the trim distance cubed; 0: keep "
               "every cell)",
               "V");
  app.add_option("--report", report_file,
                 "Write the report of changes to FILE ('-': standard output) instead of standard error")
      ->type_name("FILE");
  app.add_option("--format", format, "Report format: text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->default_val("text");
  app.add_flag("--dry-run", dry_run, "Report what would change, on standard output, without writing the complex");
  return tool.run(argc, argv, [&] {
    if (!box_text.empty()) {
      if (box_text == "auto")
        options.box_auto = true;
      else
        options.box = geotet::parse_box(box_text, "--box");
    } else if (!box_surface.empty()) {
      options.box_surface = geotet::read_models({box_surface});
      options.box_surface_label = box_surface;
    }
    if (!dry_run && report_file == "-" && output == "-")
      throw geotet::Error("--report -", "the complex already goes to standard output: give -o FILE or --report FILE");
    const geotet::SurfaceComplex model = input.read(tool);
    const geotet::ConformResult result = geotet::conform_surfaces(model, options, tool.progress());
    for (const std::string& w : result.report.warnings) tool.warning(w);
    for (const auto& [step, seconds] : result.report.timings) {
      std::ostringstream line;
      line.precision(3);
      line << step << ": " << std::fixed << seconds << " s";
      tool.detail(line.str());
    }
    if (!dry_run) geotet::write_complex_file(output, result.complex);
    const std::string report_to = !report_file.empty() ? report_file : dry_run ? "-" : "";
    if (!report_to.empty() || tool.verbosity() >= 0) {
      std::ostringstream text;
      if (format == "json")
        geotet::write_conform_json(text, result.report);
      else
        geotet::write_conform_text(text, result.report);
      if (report_to.empty()) {
        std::cerr << text.str();
      } else {
        geotet::AtomicOutput out(report_to);
        out.stream() << text.str();
        out.commit();
      }
    }
    return geotet::kExitOk;
  });
}
