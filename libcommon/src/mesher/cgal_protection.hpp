// Our placement of the protecting balls (ball_placement.hpp) put into CGAL's
// complex, as CGAL's own insertion would leave it. Private to the mesher.
#pragma once

#include <atomic>
#include <cstddef>
#include <vector>

#include <CGAL/Mesh_error_code.h>

#include "ball_placement.hpp"
#include "geotet/progress.hpp"

namespace geotet::detail {

// What protect_placed did, for -v.
struct PlacementReport {
  // False: nothing inserted, CGAL's own placement is to run (a curve ends at
  // no corner, a ball would be hidden, or the layout still broke CGAL's
  // rules after kPlacementRounds).
  bool placed = false;
  bool settled = false;  // the layout held CGAL's rules (false: why it was not placed)
  int rounds = 0;
  std::size_t balls = 0, special = 0;
};

// Lays the balls out and, when the layout holds CGAL's rules (so that
// CGAL's refine_balls would change nothing), inserts them into the empty
// complex as CGAL's insert_point does: weight times weight_modifier;
// dimension, index, corner and special mark; the edges between neighbours
// along a curve; each located from the previous one's cell. `inserted`, when
// given, gets the vertices in placement order (the tests hand them to CGAL's
// check). A stop or the vertex limit sets *error and counts as placed: the
// run stops.
template <class C3t3, class Domain, class Size>
PlacementReport protect_placed(C3t3& c3t3, const Domain& domain, const Size& size, double minimal_size,
                               std::size_t max_vertices, CGAL::Mesh_error_code* error, std::atomic<bool>* stop,
                               LiveCounts* live, std::vector<typename C3t3::Vertex_handle>* inserted = nullptr) {
  using Tr = typename C3t3::Triangulation;
  using Vertex_handle = typename C3t3::Vertex_handle;
  PlacementReport report;
  BallPlacement<Domain, Size> placement(domain, size, minimal_size, stop, max_vertices, live);
  try {
    const auto [rounds, settled] = placement.place(kPlacementRounds);
    report.rounds = rounds;
    report.settled = settled;
  } catch (const PlacementFailed&) {
    return report;
  } catch (const PlacementStopped& stopped) {
    *error = stopped.max_vertices ? CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED : CGAL::CGAL_MESH_3_STOPPED;
    report.placed = true;  // not CGAL's placement instead: the run stops
    return report;
  }
  report.balls = placement.balls.size();
  for (const auto& ball : placement.balls) report.special += ball.special;
  if (max_vertices != 0 && placement.balls.size() >= max_vertices) {
    *error = CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED;
    report.placed = true;
    return report;
  }
  if (!report.settled) return report;
  Tr& tr = c3t3.triangulation();
  const auto cwp = tr.geom_traits().construct_weighted_point_3_object();
  std::vector<Vertex_handle> vertex(placement.balls.size());
  typename Tr::Cell_handle hint;
  for (std::size_t b = 0; b < placement.balls.size(); ++b) {
    const auto& ball = placement.balls[b];
    const auto wp = cwp(ball.center, ball.weight * cgal_ball_rules::kWeightModifier);
    typename Tr::Locate_type lt;
    int li, lj;
    const auto cell = tr.locate(wp, lt, li, lj, hint);
    const std::size_t before = tr.number_of_vertices();
    const Vertex_handle v = tr.insert(wp, lt, cell, li, lj);
    if (v == Vertex_handle() || tr.number_of_vertices() != before + 1) {  // hidden, or on another centre
      c3t3.clear();
      return report;
    }
    c3t3.set_dimension(v, ball.dimension);
    c3t3.set_index(v, ball.index);
    if (ball.corner >= 0) c3t3.add_to_complex(v, ball.corner);
    if (ball.special) v->set_special();  // after add_to_complex, which sets the dimension (as CGAL)
    vertex[b] = v;
    hint = v->cell();
  }
  for (const auto& [a, b, curve] : placement.edges)
    if (!c3t3.is_in_complex(vertex[a], vertex[b])) c3t3.add_to_complex(vertex[a], vertex[b], curve);
  report.placed = true;
  if (inserted) *inserted = std::move(vertex);
  return report;
}

}  // namespace geotet::detail
