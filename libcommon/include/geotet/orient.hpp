// Step 2 of the method: orient every surface coherently and decide its sides.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geotet/model.hpp"
#include "geotet/progress.hpp"

namespace geotet {

// A reference point: every piece of the surface named `name` (all surfaces
// when it is empty) is flipped so that the point lies on its negative side.
using OrientPoint = NamedPoint;

struct OrientOptions {
  std::vector<OrientPoint> points;
  bool up = false;       // horizons and faults face +z; vertical surfaces +x, then +y
  bool outward = false;  // closed pieces face outward
};

struct SurfaceOrientation {
  std::string name;
  std::uint32_t pieces = 0;  // edge-connected components
  std::uint32_t flipped_triangles = 0;
  std::uint32_t split_parts = 0;  // labelled parts split because only some of their triangles flipped
  std::string rule;               // what decided the sides
};

struct OrientResult {
  std::vector<SurfaceOrientation> surfaces;
  std::vector<std::string> warnings;
};

// Orients `complex` in place. Winding is propagated across every edge used by
// two triangles of a surface; a surface that cannot be oriented coherently is
// a RejectedError naming it. Flipping triangles of a labelled part swaps its
// pair, so labels stay true.
OrientResult orient_surfaces(SurfaceComplex& complex, const OrientOptions& options,
                             const ProgressCallback& progress = {});

}  // namespace geotet
