// What geo-mesh made: the mesh, the sizes it used, its phases and checks.
// No CGAL here.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "geotet/improve.hpp"
#include "geotet/quality.hpp"
#include "geotet/tet_mesh.hpp"

namespace geotet {

// Thickness of a stratum: ray lengths from sample points on its bounding
// parts, along the normal into the stratum, to the next surface; a low
// area-weighted percentile of them.
struct StratumThickness {
  int subdomain = 0;
  double thickness = std::numeric_limits<double>::infinity();  // the percentile
  double minimum = std::numeric_limits<double>::infinity();
  double median = std::numeric_limits<double>::infinity();
  std::size_t samples = 0;
};

// The sizes the mesher uses, per subdomain and per patch.
struct SizingPlan {
  double diagonal = 0;                   // of the bounding box
  std::vector<double> cell_size;         // by subdomain id (index 0 unused)
  std::vector<double> grade;             // by subdomain id: the rate its cells grow at (0: one size)
  std::vector<double> patch_facet_size;  // by patch (patch_sources order)
  std::vector<double> patch_facet_distance;
  std::optional<double> edge_size;  // when given: every curve; else per curve from its patches
  double edge_min_size = 0;
  std::vector<StratumThickness> thickness;  // by subdomain id
  // Sizes refined because they could not resolve a stratum (facet distance
  // above a fifth of its thickness, facet size above four times): one message
  // per stratum and size, with its thickness, the size requested and used.
  std::vector<std::string> refined_requested;  // the user's sizes
  std::vector<std::string> refined_defaults;   // derived defaults
  double expected_vertices = 0;                // expected_vertex_count: what the sizes call for, roughly
  // Strata that thin out (lenses, pinch-outs, onlaps: the 10th percentile of
  // their thickness under a quarter of its median). The one-size thickness
  // rule above skips them; their surfaces' facet sizes follow the local
  // thickness instead, four times it, from seeds at the thickness samples,
  // down to `thinning_floor`, the smallest size the thin budget allows
  // (plan_thinning in sizing.cpp).
  std::vector<bool> thinning;        // by subdomain id
  std::vector<bool> patch_thinning;  // by patch: borders a thinning stratum
  struct SizeSeed {
    Point point;
    double size;
  };
  std::vector<SizeSeed> thinning_seeds;
  double thinning_floor = 0;
  double thinning_rate = 0;               // how fast the sizes grow away from a seed
  double thinning_distance_per_size = 0;  // the facet distance there, per facet size
  // Where the budget stopped the refinement, the warning; otherwise a note.
  std::string thinning_warning, thinning_note;
};

struct MeshPhase {
  std::string name;  // "protection", "refinement", "odt", ...
  double seconds = 0;
  std::size_t vertices = 0;
  std::size_t cells = 0;  // cells in the complex after the phase
  std::string outcome;    // optimiser return code, or empty
};

struct MeshResult {
  TetMesh mesh;
  SizingPlan sizing;
  std::vector<MeshPhase> phases;
  std::size_t cgal_patches = 0;  // after detect_features
  std::size_t feature_curves = 0;
  std::size_t flipped_tetrahedra = 0;                     // negatively oriented ones swapped on output
  ImproveReport improvement;                              // of the sliver removal, when it ran
  FidelityReport fidelity;                                // volumes per stratum against the input, distances
  double min_dihedral = 0, max_dihedral = 0;              // degrees
  std::size_t below_5_degrees = 0, below_10_degrees = 0;  // tetrahedra with a smaller dihedral angle
  std::size_t below_5_at_hard_places = 0;  // of those under 5, centroids where the input's angles bound them
  // Tetrahedra under kBadMinDihedral or over kBadMaxDihedral degrees: with their
  // centroids where the input's own angles bound them (a near-tangent wedge, a
  // sharp corner: hard places), and elsewhere.
  static constexpr double kBadMinDihedral = 10, kBadMaxDihedral = 170;
  std::size_t bad_at_hard_places = 0, bad_elsewhere = 0;
  double seconds = 0;
};

}  // namespace geotet
