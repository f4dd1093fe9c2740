// geo-label: the pair of subdomains on both sides of every surface, from seeds.
#include <iomanip>
#include <sstream>

#include "geotet/cli_io.hpp"
#include "geotet/label.hpp"
#include "geotet/text_reader.hpp"
#include "geotet/tool.hpp"

int main(int argc, char** argv) {
  geotet::Tool tool("geo-label",
                    "Compute the subdomain pair on both sides of every surface and name the strata from seed points.");
  geotet::ModelInputOptions input;
  input.add_to(tool.app(), "Surface model files (several make one model)");
  std::string output = "-";
  std::vector<std::string> seeds;
  std::string seeds_file;
  geotet::LabelOptions options;
  tool.app()
      .add_option("-o,--output", output, "Output labelled complex (.gtc; '-': standard output)")
      ->default_val("-");
  tool.app()
      .add_option("--seed", seeds, "NAME=X,Y,Z: a point inside stratum NAME (repeatable; one per piece of a stratum)")
      ->allow_extra_args(false);
  tool.app().add_option("--seeds", seeds_file, "File of seeds, one 'name x y z' a line");
  tool.app().add_flag("--auto-name", options.auto_name, "Name cells that have no seed (cell_N) instead of failing");
  tool.app()
      .add_option("--seed-clearance", options.seed_clearance,
                  "Smallest distance from a seed to a surface, relative to the model's diagonal")
      ->check(geotet::cli::number_in(0, 1))
      ->default_val(options.seed_clearance);
  return tool.run(argc, argv, [&] {
    if (!seeds_file.empty()) options.seeds = geotet::read_seeds_file(seeds_file);
    for (const std::string& s : seeds) options.seeds.push_back(geotet::parse_named_point(s, "--seed"));
    if (seeds_file == "-" && (input.inputs.empty() || input.inputs == std::vector<std::string>{"-"}))
      throw geotet::Error("--seeds -", "the model and the seeds cannot both come from standard input");
    geotet::SurfaceComplex complex = input.read(tool);
    const geotet::LabelResult result = geotet::label_subdomains(complex, options, tool.progress());
    for (const std::string& w : result.warnings) tool.warning(w);
    if (result.from_input_pairs) tool.info("no seeds: checked and completed the subdomains the input carries");
    for (const auto& s : result.subdomains) {
      std::ostringstream line;
      line << "subdomain " << s.id << " '" << s.name << "': volume " << std::setprecision(10) << s.volume << ", "
           << s.cells << " cell(s), bounded by";
      for (const std::string& name : s.surfaces) line << ' ' << name;
      tool.info(line.str());
    }
    geotet::write_complex_file(output, complex);
    return geotet::kExitOk;
  });
}
