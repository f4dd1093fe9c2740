// geo-mesh: a tetrahedral mesh (Medit .mesh) of a labelled surface complex.
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "geotet/atomic_output.hpp"
#include "geotet/cli_io.hpp"
#include "geotet/medit.hpp"
#include "geotet/mesher.hpp"
#include "geotet/tool.hpp"

namespace {

double parse_size(const std::string& text, const std::string& option) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw geotet::Error(option, "expected a number, got '" + text + "'");
  return v;
}

// "S" sets `all`, "NAME=S" one entry of `named`.
void parse_sizes(const std::vector<std::string>& texts, const std::string& option, std::optional<double>& all,
                 std::map<std::string, double>& named) {
  for (const std::string& text : texts) {
    const auto eq = text.rfind('=');
    if (eq == std::string::npos)
      all = parse_size(text, option);
    else if (eq == 0)
      throw geotet::Error(option, "expected SIZE or NAME=SIZE, got '" + text + "'");
    else
      named[text.substr(0, eq)] = parse_size(text.substr(eq + 1), option + " " + text.substr(0, eq));
  }
}

// "4G", "512M", "800K", "1.5T" (powers of 1024); a plain number is megabytes; 0: none.
double parse_memory(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const std::string unit(end);
  double scale = 0;
  if (unit.empty() || unit == "M" || unit == "m")
    scale = 1024.0 * 1024;
  else if (unit == "K" || unit == "k")
    scale = 1024.0;
  else if (unit == "G" || unit == "g")
    scale = 1024.0 * 1024 * 1024;
  else if (unit == "T" || unit == "t")
    scale = 1024.0 * 1024 * 1024 * 1024;
  if (text.empty() || end == text.c_str() || scale == 0 || !std::isfinite(v) || v < 0)
    throw geotet::Error("--max-memory", "expected a size such as 4G, 512M or 0 (none), got '" + text + "'");
  return v * scale;
}

std::string fixed(double v, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  geotet::Tool tool("geo-mesh",
                    "Mesh a labelled surface complex into tetrahedra (CGAL Mesh_3), keeping every stratum.");
  geotet::ModelInputOptions input;
  input.add_to(tool.app(), "Labelled surface complex (.gtc from geo-label, or a GOCAD Model3d with regions)");
  std::string output = "-";
  std::vector<std::string> cell_sizes, facet_sizes, facet_distances;
  geotet::MeshOptions o;
  bool paper = false;
  std::optional<double> edge_size, edge_min_size, grade;
  CLI::App& app = tool.app();
  app.add_option("-o,--output", output, "Output mesh (Medit .mesh; '-': standard output)")->default_val("-");
  // Repeatable, one value each time (so that INPUT is not taken for a size).
  auto repeatable = [](CLI::Option* option) {
    option->expected(1)->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  };
  repeatable(app.add_option("--cell-size", cell_sizes, "SIZE for every stratum, or NAME=SIZE for one (repeatable)"));
  repeatable(app.add_option("--facet-size", facet_sizes,
                            "SIZE of surface triangles, or NAME=SIZE for one surface (repeatable)"));
  repeatable(
      app.add_option("--facet-distance", facet_distances,
                     "Largest distance of surface triangles to the input, or NAME=DIST for one surface (repeatable)"));
  app.add_option("--facet-angle", o.facet_angle, "Smallest surface triangle angle, degrees")
      ->default_val(o.facet_angle);
  app.add_option("--edge-size", edge_size, "Size along the protected feature curves");
  app.add_option("--edge-min-size", edge_min_size, "Smallest protecting-ball radius on the curves (0: none)");
  app.add_option("--radius-edge", o.radius_edge, "Largest circumradius / shortest edge of a tetrahedron")
      ->default_val(o.radius_edge);
  app.add_option("--grade", grade,
                 "Grow the cell size away from the surfaces at this rate, from the size of their triangles up to the "
                 "stratum's (0: one size per stratum; default 0.1 where the cell size is a default, 0 where it is "
                 "given)");
  app.add_option("--feature-angle", o.feature_angle, "Edges sharper than this (degrees) become protected curves")
      ->default_val(o.feature_angle);
  app.add_flag("--odt", o.odt.enabled, "Run CGAL's ODT smoother");
  app.add_flag("--lloyd", o.lloyd.enabled, "Run CGAL's Lloyd smoother");
  app.add_flag("--perturb,!--no-perturb", o.perturb.enabled,
               "Run (or not) CGAL's sliver perturber (default off: slow, and our sliver removal does better)");
  app.add_flag("--exude,!--no-exude", o.exude.enabled,
               "Run (or not) CGAL's sliver exuder (default off: our sliver removal does its work; with several threads "
               "only when --exude-time is given)");
  app.add_flag("--improve,!--no-improve", o.improve,
               "Run (or not) our mesh improvement after CGAL's optimisers: the bulk's flips and smoothing, then the "
               "sliver removal (default on)");
  app.add_option("--improve-angle", o.improvement.target_angle,
                 "Sliver removal works on tetrahedra with a dihedral angle below this, degrees")
      ->default_val(o.improvement.target_angle);
  app.add_option("--improve-max-angle", o.improvement.max_angle,
                 "Sliver removal also works on tetrahedra with a dihedral angle above this, degrees")
      ->default_val(o.improvement.max_angle);
  app.add_option("--improve-passes", o.improvement.max_passes, "Most sliver-removal passes")
      ->default_val(o.improvement.max_passes);
  app.add_option(
         "--smooth", o.improvement.smoothing_sweeps,
         "Sweeps of the bulk smoothing (every vertex towards its ODT point, within its surface or curve; 0: none)")
      ->default_val(o.improvement.smoothing_sweeps);
  app.add_flag("--paper", paper, "The paper's optimisers: ODT, Lloyd, perturb and exude");
  app.add_option("--odt-time", o.odt.time_limit, "ODT time limit, seconds (0: none)")->default_val(o.odt.time_limit);
  app.add_option("--lloyd-time", o.lloyd.time_limit, "Lloyd time limit, seconds (0: none)")
      ->default_val(o.lloyd.time_limit);
  app.add_option("--perturb-time", o.perturb.time_limit, "Perturber time limit, seconds (0: none)")
      ->default_val(o.perturb.time_limit);
  app.add_option("--exude-time", o.exude.time_limit, "Exuder time limit, seconds (0: none)")
      ->default_val(o.exude.time_limit);
  app.add_option("--odt-iterations", o.odt.max_iterations, "Most ODT iterations")->default_val(o.odt.max_iterations);
  app.add_option("--lloyd-iterations", o.lloyd.max_iterations, "Most Lloyd iterations")
      ->default_val(o.lloyd.max_iterations);
  app.add_option("--perturb-steps", o.perturb.max_iterations,
                 "Most perturber steps, one per vertex it takes up (0: four per vertex of the mesh)")
      ->default_val(o.perturb.max_iterations);
  app.add_option("--exude-steps", o.exude.max_iterations,
                 "Most exuder steps, one per tetrahedron it takes up (0: four per tetrahedron queued at the start)")
      ->default_val(o.exude.max_iterations);
  app.add_option("--perturb-bound", o.perturb.sliver_bound, "Perturber's target dihedral angle, degrees (0: CGAL's 12)")
      ->default_val(o.perturb.sliver_bound);
  app.add_option("--exude-bound", o.exude.sliver_bound,
                 "Exuder works on tetrahedra below this dihedral angle, degrees (0: all, slow)")
      ->default_val(o.exude.sliver_bound);
  app.add_option("--threads", o.threads,
                 "Threads (0: all cores; 1: the same output every run; two are about 1.5x faster than one at millions "
                 "of tetrahedra, their output differs run to run)")
      ->default_val(o.threads);
  app.add_option("--max-vertices", o.max_vertices, "Stop (and write nothing) past this many vertices (0: no limit)")
      ->check(geotet::cli::count_at_least(0))
      ->default_val(o.max_vertices);
  app.add_option("--vertex-budget", o.vertex_budget,
                 "Stop (and write nothing) past FACTOR times the vertices the sizes call for (taken as at least "
                 "2000; 0: no budget): catches a refinement that does not converge")
      ->check(geotet::cli::number_in(0, 1e6))
      ->default_val(o.vertex_budget);
  app.add_option("--thin-budget", o.thin_budget,
                 "Tetrahedra the facet sizes of strata that thin out (lenses, pinch-outs) may add, as estimated "
                 "from their thickness (0: as many as the rest of the mesh, at least 200000; the refinement of "
                 "thin wedges adds several times the estimate); past it the thinnest parts stay unresolved, with "
                 "a warning that says where and what budget resolves them")
      ->check(geotet::cli::count_at_least(0))
      ->default_val(o.thin_budget);
  std::vector<std::string> time_limits;
  repeatable(
      app.add_option("--time-limit", time_limits,
                     "Stop (and write nothing) after SECONDS for the whole run, or PHASE=SECONDS for the "
                     "protection, refinement or improve phase (0: none; default: none, protection=300; repeatable)"));
  std::string max_memory;
  app.add_option("--max-memory", max_memory,
                 "Stop (and write nothing) when memory use passes SIZE (4G, 512M; 0: none; default: three quarters of "
                 "the machine's memory)");
  app.add_flag("--strict-sizes", o.strict_sizes,
               "Refuse sizes too coarse for a stratum's thickness instead of refining them");

  // A hard stop a while after --time-limit, in case CGAL does not return.
  std::mutex writing_mutex;
  bool writing = false;

  return tool.run(argc, argv, [&] {
    parse_sizes(cell_sizes, "--cell-size", o.cell_size, o.stratum_cell_sizes);
    parse_sizes(facet_sizes, "--facet-size", o.facet_size, o.surface_facet_sizes);
    parse_sizes(facet_distances, "--facet-distance", o.facet_distance, o.surface_facet_distances);
    std::optional<double> whole_run_limit;
    parse_sizes(time_limits, "--time-limit", whole_run_limit, o.phase_time_limits);
    o.time_limit = whole_run_limit.value_or(0);
    if (!max_memory.empty()) o.max_memory = parse_memory(max_memory);
    o.edge_size = edge_size;
    o.edge_min_size = edge_min_size;
    o.grade = grade;
    if (paper) o.odt.enabled = o.lloyd.enabled = o.perturb.enabled = o.exude.enabled = true;
    geotet::check_mesh_options(o);  // before any work: a usage error names the option
    // Opened before the work, so that an output that cannot be written is
    // known before minutes of meshing; its temporary file waits beside it.
    geotet::AtomicOutput out(output);
    if (o.time_limit > 0) {
      const double grace = std::max(30.0, o.time_limit / 4);
      std::thread([&, grace, limit = o.time_limit] {
        std::this_thread::sleep_for(std::chrono::duration<double>(limit + grace));
        std::lock_guard<std::mutex> lock(writing_mutex);
        if (writing) return;
        std::cerr << tool.name() << ": error: meshing did not stop within " << fixed(grace, 0)
                  << " s of the time limit; nothing was written\n";
        geotet::discard_temporary_outputs();
        std::_Exit(geotet::kExitRejected);
      }).detach();
    }

    const geotet::SurfaceComplex complex = input.read(tool);
    const geotet::MeshResult result = geotet::mesh_complex(
        complex, o, tool.progress(), [&](const std::string& m) { tool.warning(m); },
        [&](const std::string& m) { tool.detail(m); });
    {
      std::lock_guard<std::mutex> lock(writing_mutex);
      writing = true;
    }
    geotet::write_medit(out.stream(), result.mesh, tool.progress());
    out.commit();

    for (const geotet::MeshPhase& p : result.phases)
      tool.detail(p.name + ": " + fixed(p.seconds, 2) + " s, " + std::to_string(p.vertices) + " vertices, " +
                  std::to_string(p.cells) + " tetrahedra" + (p.outcome.empty() ? "" : " (" + p.outcome + ")"));
    for (const geotet::StratumFidelity& s : result.fidelity.strata)
      tool.detail("stratum " + std::to_string(s.id) + (s.name.empty() ? "" : " '" + s.name + "'") + ": volume " +
                  fixed(s.mesh_volume, 6) + ", enclosed " + fixed(s.model_volume, 6) + ", error " +
                  fixed(100 * s.relative_error, 3) + " percent");
    const geotet::TetMesh& m = result.mesh;
    tool.info(std::to_string(m.vertices.size()) + " vertices, " + std::to_string(m.tetrahedra.size()) +
              " tetrahedra, " + std::to_string(m.triangles.size()) + " triangles, " + std::to_string(m.edges.size()) +
              " feature edges in " + fixed(result.seconds, 1) + " s; dihedral angles " + fixed(result.min_dihedral, 2) +
              " to " + fixed(result.max_dihedral, 2) + " degrees, " + std::to_string(result.below_10_degrees) +
              " tetrahedra under 10");
    return geotet::kExitOk;
  });
}
