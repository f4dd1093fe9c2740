// The sizes of a run, from the model and the options: the strata's
// thickness (rays between surfaces), the plan per stratum and patch, the
// pieces too thin for it, and the vertex count it calls for (sizing.cpp).
// Private to the mesher.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geotet/mesh_options.hpp"
#include "geotet/mesh_result.hpp"
#include "geotet/model.hpp"
#include "surface_index.hpp"

namespace geotet {

constexpr double kThicknessPercentile = 0.10;
// One thickness sample: a ray from a point of a part, along its normal into
// the stratum on that side, to the next surface.
struct ThicknessSample {
  int stratum;
  std::uint32_t surface, part;  // where the ray starts
  Point from;
  double distance, weight;  // weight: the area the sample stands for
  std::size_t hit;          // the triangle it ends on (SurfaceIndex order)
};
// The samples of every part's sides (the rays that hit a surface).
std::vector<ThicknessSample> thickness_samples(const SurfaceComplex& complex, const SurfaceIndex& index);
// Per subdomain id 1..max (index 0 unused).
std::vector<StratumThickness> measure_thickness(const SurfaceComplex& complex,
                                                const std::vector<ThicknessSample>& samples);
std::vector<StratumThickness> measure_thickness(const SurfaceComplex& complex, const SurfaceIndex& index);

// Where each CGAL patch comes from: one patch per part of the complex.
struct PatchSource {
  std::uint32_t surface;
  std::uint32_t part;
};
std::vector<PatchSource> patch_sources(const SurfaceComplex& complex);

// Pieces of a stratum thinner than the plan's facet distance there (a wedge
// between two faults inside one stratum, which the thin-layer rule, measuring
// whole strata, does not see), where the mesh cannot separate the two
// surfaces: a warning per stratum and pair of surfaces where such thickness
// samples make at least 1 percent of its boundary; the thinnest for its
// facet distance first.
std::vector<std::string> thin_pieces(const SurfaceComplex& complex, const SurfaceIndex& index,
                                     const std::vector<ThicknessSample>& samples, const SizingPlan& plan);

// The sizes of strata that thin out (SizingPlan::thinning): seeds at their
// thickness samples, four times the thickness, above the floor the thin budget
// (MeshOptions::thin_budget) allows; adds their vertices to the expected count.
void plan_thinning(const SurfaceComplex& complex, const std::vector<ThicknessSample>& samples,
                   const MeshOptions& options, SizingPlan& plan);

// The vertices a mesh with the plan's cell and facet sizes has, roughly
// (from the strata's volumes and the surfaces' areas; curved surfaces, whose
// facet distance asks for more, and --grade are not counted): the scale of the
// refinement's default budget (MeshOptions::vertex_budget).
double expected_vertex_count(const SurfaceComplex& complex, const SizingPlan& plan);

// Throws RejectedError for unknown names, non-positive sizes and, with
// strict_sizes, for a requested size that cannot resolve a stratum.
SizingPlan plan_sizes(const SurfaceComplex& complex, const MeshOptions& options,
                      std::vector<StratumThickness> thickness);

// Checks a complex can be meshed: every part labelled, ids in range.
// Throws RejectedError naming the surface.
void check_meshable(const SurfaceComplex& complex);

// The least count the budget assumes the sizes call for: small models'
// curved surfaces can ask for many times what their sizes say.
constexpr double kMinExpectedVertices = 2000;
// The vertex limit of a run: --max-vertices, or the budget where it is lower.
std::size_t vertex_limit(const MeshOptions& options, const SizingPlan& plan);

// The memory budget in bytes that `max_memory` stands for (0: none).
double memory_budget(double max_memory);

}  // namespace geotet
