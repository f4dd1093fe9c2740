// The hard places of a model, from geo-validate's checks of feature corners,
// near-tangent junctions and short feature edges: one warning per kind with
// the worst places, every place a note, and what they do to the mesh.
#include "hard_places.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "geotet/geometry.hpp"
#include "geotet/validate.hpp"
#include "message_numbers.hpp"
#include "sizing.hpp"

namespace geotet {

using detail::format_fixed;
using detail::format_number;

const HardPlaces::Zone* HardPlaces::zone_at(const Point& p) const {
  for (const Zone& z : angle_bound)
    if (distance(p, z.centre) <= z.radius) return &z;
  return nullptr;
}

HardPlaces hard_places(const SurfaceComplex& complex, const SizingPlan& plan) {
  const std::vector<PatchSource> patches = patch_sources(complex);
  // The smallest curve size the plan asks for near a place (the edge size, or
  // the facet sizes of the surfaces there); the largest anywhere.
  auto size_near = [&](const Problem& p) {
    if (plan.edge_size) return *plan.edge_size;
    double size = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < patches.size(); ++i)
      if (std::find(p.surfaces.begin(), p.surfaces.end(), patches[i].surface) != p.surfaces.end())
        size = std::min(size, plan.patch_facet_size[i]);
    return size;
  };
  double largest_size = plan.edge_size.value_or(0);
  if (!plan.edge_size)
    for (double size : plan.patch_facet_size) largest_size = std::max(largest_size, size);

  ValidateOptions options;
  options.topology_only = true;
  options.curve_distance = largest_size;
  const ValidationReport report = validate_complex(complex, options);
  auto surfaces = [&](const Problem& p) {
    std::string names;
    for (std::uint32_t s : p.surfaces) names += (names.empty() ? "'" : ", '") + complex.surfaces[s].name + "'";
    return names.empty() ? std::string("the model") : names;
  };
  HardPlaces places;
  std::size_t corners = 0, close = 0, resolved_close = 0;
  const Problem* sharpest = nullptr;
  const Problem* closest = nullptr;
  // A kind of place: one warning with its count and its worst places (the
  // smallest angle, gap or length); each place is also a note (-v).
  struct Kind {
    std::string what;                                            // "feature corners where ...", plural
    std::string what_one;                                        // the same for one place
    std::string consequence;                                     // what it does to the mesh, from the worst place
    std::vector<std::pair<const Problem*, std::string>> places;  // with the value as shown
    std::size_t unseen = 0;                                      // past what the validator kept
  };
  std::vector<Kind> kinds;
  auto kind_of = [&kinds](const std::string& what, const std::string& what_one) -> Kind& {
    for (Kind& k : kinds)
      if (k.what == what) return k;
    return kinds.emplace_back(Kind{what, what_one, {}, {}, 0});
  };
  for (const Check check :
       {Check::feature_corner, Check::close_curves, Check::near_tangent, Check::short_feature_edge}) {
    Kind* last = nullptr;
    for (const Problem& p : report[check].problems) {
      const double size = size_near(p);
      std::string m = "hard place at " + format_point(p.where) + " (" + surfaces(p) + "): ";
      Kind* kind = nullptr;
      std::string value;
      if (check == Check::feature_corner) {
        // Two curves at angle a are closer than the size h within h / (2 sin(a/2)) of the corner,
        // where protecting balls shrink to the floor.
        const double reach = size / (2 * std::sin(p.value * M_PI / 360));
        m += "feature curves meet at " + format_fixed(p.value, 2) + " degrees; within " + format_number(reach) +
             " of the corner they are closer than the curve size " + format_number(size) +
             ", so protection shrinks to the floor " + format_number(plan.edge_min_size) +
             " there and slivers are likely (--edge-min-size sets the floor)";
        ++corners;
        if (!sharpest || p.value < sharpest->value) sharpest = &p;
        places.angle_bound.push_back({p.where, reach, "the corner of " + surfaces(p), p.value, p.surfaces});
        const std::string under = " under " + format_fixed(options.corner_angle, 0) + " degrees";
        kind = &kind_of("feature corners where curves meet" + under, "feature corner where curves meet" + under);
        value = format_fixed(p.value, 2) + " degrees";
        if (sharpest == &p)
          kind->consequence =
              "within " + format_number(reach) + " of the sharpest corner the curves are closer than the curve size " +
              format_number(size) + ", so protection shrinks to the floor " + format_number(plan.edge_min_size) +
              " there and slivers are likely (--edge-min-size sets the floor)";
      } else if (check == Check::close_curves) {
        if (p.value >= size) continue;  // the validator's distance is the largest size anywhere
        m += "feature curves run " + format_number(p.value) + " apart, closer than the curve size " +
             format_number(size) + ": protecting balls shrink to about " + format_number(p.value / 2) +
             " along them, and the mesh is that fine there";
        ++close;
        if (!closest || p.value < closest->value) closest = &p;
        // Balls can shrink that far (the floor is below half the gap): a
        // thin layer's traces, resolved at a cost. A note each, one line in all.
        if (p.value / 2 >= plan.edge_min_size) {
          places.notes.push_back(std::move(m));
          ++resolved_close;
          continue;
        }
        m += "; the protecting-ball floor " + format_number(plan.edge_min_size) +
             " is larger than that, so the two curves' balls overlap and protection may not finish there";
        const std::string closer = " closer than twice the protecting-ball floor " + format_number(plan.edge_min_size);
        kind = &kind_of("pairs of feature curves" + closer, "pair of feature curves" + closer);
        value = format_number(p.value) + " apart";
        kind->consequence =
            "the two curves' balls overlap there and protection may not finish (trim the curves, "
            "or a smaller --edge-min-size)";
      } else if (check == Check::near_tangent) {
        // The wedge is thinner than the size within h / (2 sin(a/2)) of the junction, like a corner.
        places.angle_bound.push_back({p.where, size / (2 * std::sin(p.value * M_PI / 360)),
                                      "the junction of " + surfaces(p), p.value, p.surfaces});
        m += "surfaces meet at " + format_fixed(p.value, 2) +
             " degrees along a junction: no tetrahedron in that wedge can have a dihedral angle above it";
        kind =
            &kind_of("junctions where surfaces meet at small angles", "junction where surfaces meet at a small angle");
        value = format_fixed(p.value, 2) + " degrees";
        kind->consequence = "no tetrahedron in such a wedge can have a dihedral angle above the surfaces' angle";
      } else {
        m += "a feature edge of " + format_number(p.value) + " is shorter than the curve size " + format_number(size);
        value = format_number(p.value) + " long";
        if (p.value < plan.edge_min_size) {
          m += " and than the protecting-ball floor " + format_number(plan.edge_min_size) +
               ": protection will not resolve it, the mesh follows the curve there within the floor";
          const std::string shorter = " shorter than the protecting-ball floor " + format_number(plan.edge_min_size);
          kind = &kind_of("feature edges" + shorter, "feature edge" + shorter);
          kind->consequence = "protection will not resolve them; the mesh follows the curves there within the floor";
        } else {
          m += ": protection shrinks to about its length there";
          kind = &kind_of("feature edges shorter than the curve size", "feature edge shorter than the curve size");
          kind->consequence = "protection shrinks to about their length there";
        }
      }
      kind->places.emplace_back(&p, value);
      places.notes.push_back(std::move(m));
      last = kind;
    }
    // Problems past what the validator kept are counted, not seen: all but close curves are places.
    if (check != Check::close_curves && last) last->unseen += report[check].count - report[check].problems.size();
  }
  for (Kind& kind : kinds) {
    std::stable_sort(kind.places.begin(), kind.places.end(),
                     [](const auto& a, const auto& b) { return a.first->value < b.first->value; });
    const std::size_t count = kind.places.size() + kind.unseen;
    std::string m = "hard places: " + std::to_string(count) + " " + (count == 1 ? kind.what_one : kind.what) + " (";
    const std::size_t shown = std::min(kHardPlacesListed, kind.places.size());
    m += shown == count ? "" : shown == 1 ? "the worst: " : "the worst " + std::to_string(shown) + ": ";
    for (std::size_t i = 0; i < shown; ++i) {
      const Problem& p = *kind.places[i].first;
      m += (i ? "; " : "") + kind.places[i].second + " at " + format_point(p.where) + " on " + surfaces(p);
    }
    m += "): " + kind.consequence;
    if (count > shown) m += kind.unseen ? " (geo-validate lists them all)" : " (-v lists them all)";
    places.messages.push_back(std::move(m));
  }
  if (resolved_close > 0)
    places.messages.push_back(std::to_string(resolved_close) + " pair" + (resolved_close == 1 ? "" : "s") +
                              " of feature curves run closer than the curve size (closest " +
                              format_number(closest->value) + " apart at " + format_point(closest->where) +
                              "): protection and the mesh get as fine as half the gap there (-v lists them)");
  if (closest) places.closest_curves = closest->value;
  if (sharpest)
    places.protection_summary += std::to_string(corners) + " feature corner" + (corners == 1 ? "" : "s") + " under " +
                                 format_fixed(options.corner_angle, 0) + " degrees (smallest " +
                                 format_fixed(sharpest->value, 2) + " at " + format_point(sharpest->where) + ")";
  if (closest)
    places.protection_summary += std::string(sharpest ? ", " : "") + std::to_string(close) + " pair" +
                                 (close == 1 ? "" : "s") + " of close curves (closest " +
                                 format_number(closest->value) + " apart at " + format_point(closest->where) + ")";
  return places;
}

}  // namespace geotet
