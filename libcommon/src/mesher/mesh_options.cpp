// The check of every option value before work starts: the ranges where
// CGAL's refinement is known to end, positive finite sizes, limits.
#include "geotet/mesh_options.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "geotet/error.hpp"
#include "message_numbers.hpp"

namespace geotet {

using detail::format_number;

void check_mesh_options(const MeshOptions& options) {
  // A finite number from lo to hi, or the option's error saying why.
  auto within = [](const std::string& option, double value, double lo, double hi, const std::string& why) {
    if (!(value >= lo && value <= hi))
      throw Error(option,
                  "got " + format_number(value) + ", expected " + format_number(lo) + " to " + format_number(hi) + why);
  };
  auto size = [](const std::string& option, double value) {
    if (!(value > 0) || !std::isfinite(value))
      throw Error(option, "got " + format_number(value) + ", expected a positive size");
  };
  if (options.cell_size) size("--cell-size", *options.cell_size);
  for (const auto& [name, v] : options.stratum_cell_sizes) size("--cell-size " + name, v);
  if (options.facet_size) size("--facet-size", *options.facet_size);
  for (const auto& [name, v] : options.surface_facet_sizes) size("--facet-size " + name, v);
  if (options.facet_distance) size("--facet-distance", *options.facet_distance);
  for (const auto& [name, v] : options.surface_facet_distances) size("--facet-distance " + name, v);
  if (options.edge_size) size("--edge-size", *options.edge_size);
  if (options.edge_min_size && *options.edge_min_size != 0) size("--edge-min-size", *options.edge_min_size);
  within("--facet-angle", options.facet_angle, 0, 30,
         " degrees (0: no bound; CGAL's refinement is known to end only up to 30)");
  within("--radius-edge", options.radius_edge, 2, 1000,
         " (below 2 CGAL's refinement is not known to end; 2 is the default)");
  within("--feature-angle", options.feature_angle, 0, 180, " degrees");
  if (options.grade)
    within("--grade", *options.grade, 0, 100, " (0: no grading; 0.3 grows the cells by 30 percent of the distance)");
  if (!(options.improvement.target_angle > 0 && options.improvement.target_angle < 70))
    throw Error("--improve-angle", "must be between 0 and 70 degrees (a regular tetrahedron has 70.5), such as 12");
  if (!(options.improvement.max_angle > 70.6 && options.improvement.max_angle < 180))
    throw Error("--improve-max-angle",
                "must be between 70.6 and 180 degrees (a regular tetrahedron has 70.5), such as 160");
  within("--improve-passes", options.improvement.max_passes, 0, 1e6, "");
  within("--smooth", options.improvement.smoothing_sweeps, 0, 1000, " sweeps (0: no bulk stage)");
  for (const auto& [name, o] : {std::pair<const char*, const OptimiserSettings*>{"odt", &options.odt},
                                {"lloyd", &options.lloyd},
                                {"perturb", &options.perturb},
                                {"exude", &options.exude}}) {
    const std::string option = std::string("--") + name;
    within(option + "-time", o->time_limit, 0, kLongestTimeLimit, " seconds (0: none)");
    within(option + (o == &options.odt || o == &options.lloyd ? "-iterations" : "-steps"), o->max_iterations, 0,
           std::numeric_limits<int>::max(), "");
    if (o == &options.perturb || o == &options.exude)
      within(option + "-bound", o->sliver_bound, 0, 70, " degrees (a regular tetrahedron has 70.5)");
  }
  within("--threads", options.threads, 0, 4096, " (0: all cores)");
  if (options.vertex_budget != 0)
    within("--vertex-budget", options.vertex_budget, 1, 1e6,
           " times the vertices the sizes call for (0: no budget; the default is 100)");
  within("--time-limit", options.time_limit, 0, kLongestTimeLimit, " seconds (0: none)");
  for (const auto& [phase, limit] : options.phase_time_limits) {
    if (std::find(kBudgetedPhases.begin(), kBudgetedPhases.end(), phase) == kBudgetedPhases.end())
      throw Error("--time-limit " + phase,
                  "no such phase; the phases with a time limit are protection, "
                  "refinement and improve (the optimisers have --odt-time and the like)");
    within("--time-limit " + phase, limit, 0, kLongestTimeLimit, " seconds (0: none)");
  }
  if (!(options.max_memory >= 0 || options.max_memory == -1) || !std::isfinite(options.max_memory))
    throw Error("--max-memory", "must be 0 (none) or a size such as 4G");
}

}  // namespace geotet
