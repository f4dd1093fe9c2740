// The mesh renumbered for locality: vertices along a Hilbert curve,
// tetrahedra and triangles by their corners, smallest first. CGAL's output numbers vertices in the
// order its cells happen to lie in memory, scattered over the model, and the
// stages after it (the bulk stage, the sliver removal, the self-check, the
// writers) walk each vertex's star: with neighbours far apart in memory they
// wait on the cache.
#pragma once

#include <vector>

#include "geotet/tet_mesh.hpp"

namespace geotet::detail {

// Renumbers `mesh` in place: the same vertices, tetrahedra (each with its
// corners in the same order), triangles (same facing) and feature edges
// (smaller end first), only their numbers and order change; the result
// depends on the points and elements alone, not on their order. The
// curve runs through `sort_by`, one point per vertex (CGAL's coordinates,
// before the offset: a model and the model moved get the same numbers).
// Deterministic: the same mesh gives the same result.
void order_for_locality(TetMesh& mesh, const std::vector<Point>& sort_by);

}  // namespace geotet::detail
