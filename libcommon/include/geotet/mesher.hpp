// geo-mesh: a tetrahedral mesh of a labelled surface complex (CGAL Mesh_3 on a
// polyhedral complex), faithful to every stratum, thin layers included.
//
// No CGAL here: CGAL's Mesh_3 headers live in one translation unit
// (src/mesher/mesh_cgal.cpp). The mesher's parts (sizing, hard places,
// the surface index, CGAL's phases) have private headers in src/mesher/.
#pragma once

#include "geotet/mesh_options.hpp"
#include "geotet/mesh_result.hpp"
#include "geotet/model.hpp"
#include "geotet/progress.hpp"

namespace geotet {

// Meshes the complex. Warnings (refined sizes, a stratum whose mesh volume is
// off by more than 1 percent) go to `warn` as they happen; detail to `note`.
// Throws RejectedError when the input cannot be meshed or a guard stops the
// mesher (nothing is returned then). Checks of a mesh against its input:
// check_fidelity and compute_quality (quality.hpp).
MeshResult mesh_complex(const SurfaceComplex& complex, const MeshOptions& options,
                        const ProgressCallback& progress = {}, const MessageCallback& warn = {},
                        const MessageCallback& note = {});

}  // namespace geotet
