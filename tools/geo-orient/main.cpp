// geo-orient: orient every surface coherently and decide its sides.
#include "geotet/cli_io.hpp"
#include "geotet/orient.hpp"
#include "geotet/text_reader.hpp"
#include "geotet/tool.hpp"

int main(int argc, char** argv) {
  geotet::Tool tool("geo-orient",
                    "Orient every surface of a model coherently, and decide its sides by a point or a convention.");
  geotet::ModelInputOptions input;
  input.add_to(tool.app(), "Surface model files (several make one model)");
  std::string output = "-";
  std::vector<std::string> points;
  geotet::OrientOptions options;
  tool.app().add_option("-o,--output", output, "Output complex (.gtc; '-': standard output)")->default_val("-");
  tool.app()
      .add_option("--point", points,
                  "X,Y,Z: flip surfaces so the point lies behind them (on their negative side); NAME=X,Y,Z for one "
                  "surface (repeatable)")
      ->allow_extra_args(false);
  tool.app().add_flag("--up", options.up, "Horizons and faults face +z; vertical surfaces face +x, then +y");
  tool.app().add_flag("--outward", options.outward, "Closed surfaces face outward");
  return tool.run(argc, argv, [&] {
    for (const std::string& p : points) options.points.push_back(geotet::parse_named_point(p, "--point"));
    geotet::SurfaceComplex complex = input.read(tool);
    const geotet::OrientResult result = geotet::orient_surfaces(complex, options, tool.progress());
    for (const std::string& w : result.warnings) tool.warning(w);
    for (const auto& s : result.surfaces)
      tool.detail("surface '" + s.name + "': " + std::to_string(s.pieces) + " piece(s), " +
                  std::to_string(s.flipped_triangles) + " triangle(s) flipped (" + s.rule + ")" +
                  (s.split_parts ? ", " + std::to_string(s.split_parts) + " labelled part(s) split" : ""));
    geotet::write_complex_file(output, complex);
    return geotet::kExitOk;
  });
}
