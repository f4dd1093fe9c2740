// Step 3 of the method: the pair of subdomains on both sides of every surface,
// computed from the geometry (the paper leaves it to the user).
#pragma once

#include <string>
#include <vector>

#include "geotet/model.hpp"
#include "geotet/progress.hpp"

namespace geotet {

struct LabelOptions {
  std::vector<NamedPoint> seeds;  // one per cell; seeds of one name make one subdomain
  bool auto_name = false;         // name cells without a seed instead of failing
  // A seed closer than this (relative to the model's bounding-box diagonal) to a surface is an error.
  double seed_clearance = 1e-6;
};

struct SubdomainSummary {
  int id = 0;
  std::string name;
  double volume = 0;                  // from the labelled surfaces (divergence theorem)
  std::size_t cells = 0;              // connected pieces
  std::vector<std::string> surfaces;  // the surfaces that bound it
};

struct LabelResult {
  std::vector<SubdomainSummary> subdomains;
  std::size_t cells = 0;          // bounded cells of the complement
  bool from_input_pairs = false;  // no seeds: the input's own pairs (GOCAD regions) were checked and completed
  std::vector<std::string> warnings;
};

// Computes the cells of the complement of the surface complex exactly (radial
// order of the surfaces around every edge, nesting of disconnected pieces by
// ray casting), names them from the seeds (or checks the pairs the input
// carries when there are none) and writes every part's pair and the
// subdomains into `complex`. Throws RejectedError for leaks, unseeded cells,
// seeds on surfaces or outside the model.
LabelResult label_subdomains(SurfaceComplex& complex, const LabelOptions& options,
                             const ProgressCallback& progress = {});

// A seeds file: one "name x y z" a line (a name with blanks in double quotes), '#' comments.
std::vector<NamedPoint> read_seeds_file(const std::string& path);

}  // namespace geotet
