// The places of a model that make meshing hard, found before it from
// geo-validate's checks (hard_places.cpp). Private to the mesher.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "geotet/mesh_result.hpp"
#include "geotet/model.hpp"

namespace geotet {

// The places that make meshing hard, found before it (geo-validate's checks of
// feature corners, near-tangent junctions and short feature edges), each with
// its location, surfaces and the size it forces; geo-mesh warns with them.
constexpr std::size_t kHardPlacesListed = 3;  // per kind, the worst; the rest are counted
struct HardPlaces {
  // Warnings, one per kind of place: the count, the worst places and what
  // they do to the mesh (close curves the mesh resolves: one in all).
  std::vector<std::string> messages;
  std::vector<std::string> notes;  // every place, one each (-v)
  // The places that can keep CGAL's protection from finishing (small-angle
  // corners, close curves), in a line for a stop message; empty when none.
  std::string protection_summary;
  double closest_curves = std::numeric_limits<double>::infinity();  // smallest gap of close curves
  // Where the input's own angles bound the tetrahedra (small-angle corners,
  // near-tangent junctions): a centre and the distance within which the two
  // curves or surfaces are closer than the size there.
  struct Zone {
    Point centre;
    double radius;
    std::string what;  // "the junction of 'h1', 'f3'": places along one junction or at one corner share it
    double angle;      // the input's angle there, degrees
    std::vector<std::uint32_t> surfaces;  // that meet there
  };
  std::vector<Zone> angle_bound;
  const Zone* zone_at(const Point& p) const;  // the first zone holding p, or null
  bool bounds_angles_at(const Point& p) const { return zone_at(p) != nullptr; }
};
HardPlaces hard_places(const SurfaceComplex& complex, const SizingPlan& plan);

}  // namespace geotet
