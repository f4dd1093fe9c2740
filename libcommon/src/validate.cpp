// geo-validate's checks. Candidate pairs come from CGAL's box_intersection_d
// over bounding boxes (triangles against triangles, free-border vertices
// against triangles); exact predicates (Epick) decide;
// exact constructions (Epeck) describe the few pairs that do intersect.
#include "geotet/validate.hpp"

#include <CGAL/Box_intersection_d/Box_with_info_d.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <tuple>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/topology.hpp"

namespace geotet {

const char* to_string(Severity severity) {
  switch (severity) {
    case Severity::error: return "error";
    case Severity::warning: return "warning";
    case Severity::info: return "info";
  }
  return "?";
}

const char* to_string(Check check) {
  switch (check) {
    case Check::self_intersection: return "self-intersection";
    case Check::surface_intersection: return "surface-intersection";
    case Check::t_junction: return "t-junction";
    case Check::degenerate_triangle: return "degenerate-triangle";
    case Check::duplicate_triangle: return "duplicate-triangle";
    case Check::non_manifold_edge: return "non-manifold-edge";
    case Check::non_orientable: return "non-orientable";
    case Check::isolated_vertex: return "isolated-vertex";
    case Check::non_manifold_vertex: return "non-manifold-vertex";
    case Check::near_gap: return "near-gap";
    case Check::short_edge: return "short-edge";
    case Check::short_feature_edge: return "short-feature-edge";
    case Check::near_tangent: return "near-tangent";
    case Check::feature_corner: return "feature-corner";
    case Check::close_curves: return "close-curves";
    case Check::free_border: return "free-border";
  }
  return "?";
}

Severity severity_of(Check check) {
  switch (check) {
    case Check::self_intersection:
    case Check::surface_intersection:
    case Check::t_junction:
    case Check::degenerate_triangle:
    case Check::duplicate_triangle:
    case Check::non_manifold_edge:
    case Check::non_orientable:
    case Check::isolated_vertex:
    case Check::near_gap: return Severity::error;  // the most common real-data failure: a leak the mesher cannot see
    case Check::free_border: return Severity::info;
    default: return Severity::warning;
  }
}

std::size_t ValidationReport::count(Severity severity) const {
  std::size_t n = 0;
  for (const CheckResult& c : checks)
    if (severity_of(c.check) == severity) n += c.count;
  return n;
}

bool ValidationReport::passed(bool strict) const {
  return count(Severity::error) == 0 && (!strict || count(Severity::warning) == 0);
}

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr double kDegree = M_PI / 180.0;

Point midpoint(const Point& a, const Point& b) { return 0.5 * (a + b); }

// Angle in degrees between two vectors (0 when one is null).
double angle_between(const Point& u, const Point& w) { return std::atan2(norm(cross(u, w)), dot(u, w)) / kDegree; }

// Runs the checks over the complex flattened into one list of triangles, surface after surface.
class Validator {
 public:
  Validator(const SurfaceComplex& complex, const ValidateOptions& options, const ProgressCallback& progress)
      : c_(complex), options_(options), progress_(progress) {
    report_.options = options;
    for (std::size_t i = 0; i < kCheckCount; ++i) report_.checks[i].check = static_cast<Check>(i);
  }

  ValidationReport run() {
    // Phases named apart, so that a log (-vv) shows where the time goes.
    report(progress_, "checking topology", 0.0);
    flatten();
    check_vertices();
    check_triangles();
    check_edges();
    check_vertex_fans();
    check_orientation();
    check_free_borders();
    check_feature_corners();
    check_close_curves();
    if (options_.topology_only) return std::move(report_);
    report(progress_, "checking triangle pairs", 0.3);
    check_t_junctions(check_triangle_pairs());
    report(progress_, "checking near gaps", 0.9);
    check_near_gaps();
    report(progress_, "checking near gaps", 1.0);
    return std::move(report_);
  }

 private:
  const SurfaceComplex& c_;
  const ValidateOptions& options_;
  const ProgressCallback& progress_;
  ValidationReport report_;

  std::vector<Triangle> tris_;  // repeated-vertex triangles replaced by {v, v, v}: no edges
  std::vector<TriangleRef> refs_;
  std::vector<std::uint32_t> surface_begin_;  // first triangle of each surface, then the total
  std::vector<char> degenerate_;              // 0 no, 1 repeated vertex, 2 zero area
  std::vector<K::Point_3> points_;
  std::vector<std::uint32_t> vertex_triangle_;  // a triangle using each vertex, or kNone
  // Per vertex (CSR), the surfaces using it and the first triangle of each that does.
  std::vector<std::uint32_t> vertex_surfaces_begin_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> vertex_surfaces_;
  std::optional<EdgeMap> edges_;
  struct FreeEdge {
    std::uint32_t surface, lo, hi;
  };
  std::vector<FreeEdge> free_edges_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>>
      feature_ends_;  // (vertex, other end) per feature edge, both ways

  const Point& P(std::uint32_t v) const { return c_.vertices[v]; }
  std::uint32_t surface_of(std::uint32_t t) const { return refs_[t].surface; }

  TriangleSite site(std::uint32_t t) const {
    const TriangleRef& r = refs_[t];
    const Part& part = c_.surfaces[r.surface].parts[r.part];
    TriangleSite s;
    s.surface = r.surface;
    s.part = r.part;
    s.index = r.index;
    s.triangle = t - surface_begin_[r.surface];
    s.line = r.index < part.source_lines.size() ? part.source_lines[r.index] : 0;
    return s;
  }
  Point centroid(std::uint32_t t) const {
    const Triangle& tri = triangle_at(c_, refs_[t]);
    return (1.0 / 3.0) * (P(tri[0]) + P(tri[1]) + P(tri[2]));
  }
  K::Triangle_3 k_triangle(std::uint32_t t) const {
    const Triangle& tri = tris_[t];
    return {points_[tri[0]], points_[tri[1]], points_[tri[2]]};
  }
  // The first triangle of `surface` that uses v, or kNone.
  std::uint32_t triangle_of(std::uint32_t v, std::uint32_t surface) const {
    auto first = vertex_surfaces_.begin() + vertex_surfaces_begin_[v];
    auto last = vertex_surfaces_.begin() + vertex_surfaces_begin_[v + 1];
    auto it = std::lower_bound(first, last, std::make_pair(surface, 0u));
    return it != last && it->first == surface ? it->second : kNone;
  }
  bool surface_uses(std::uint32_t surface, std::uint32_t v) const { return triangle_of(v, surface) != kNone; }
  std::uint32_t first_surface_of_vertex(std::uint32_t v) const {
    return vertex_surfaces_[vertex_surfaces_begin_[v]].first;
  }

  void add(Check check, Problem problem) {
    CheckResult& result = report_[check];
    ++result.count;
    if (result.problems.size() < options_.max_stored) result.problems.push_back(std::move(problem));
  }

  Box triangle_box(std::uint32_t t, double grow = 0) const {
    const Triangle& tri = tris_[t];
    double lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min({P(tri[0])[d], P(tri[1])[d], P(tri[2])[d]}) - grow;
      hi[d] = std::max({P(tri[0])[d], P(tri[1])[d], P(tri[2])[d]}) + grow;
    }
    return Box(lo, hi, t);
  }
  Box point_box(std::uint32_t v, double grow, std::uint32_t info) const {
    double lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = P(v)[d] - grow;
      hi[d] = P(v)[d] + grow;
    }
    return Box(lo, hi, info);
  }

  void flatten() {
    refs_ = triangle_refs(c_);
    tris_.reserve(refs_.size());
    surface_begin_.assign(c_.surfaces.size() + 1, 0);
    for (std::uint32_t s = 0; s < c_.surfaces.size(); ++s)
      surface_begin_[s + 1] = surface_begin_[s] + static_cast<std::uint32_t>(c_.surfaces[s].triangle_count());
    points_.reserve(c_.vertices.size());
    for (const Point& p : c_.vertices) points_.emplace_back(p[0], p[1], p[2]);
    degenerate_.assign(refs_.size(), 0);
    vertex_triangle_.assign(c_.vertices.size(), kNone);
    std::vector<std::array<std::uint32_t, 3>> vertex_surface;  // (vertex, surface, triangle)
    vertex_surface.reserve(refs_.size() * 3);
    for (std::uint32_t t = 0; t < refs_.size(); ++t) {
      Triangle tri = triangle_at(c_, refs_[t]);
      for (std::uint32_t v : tri) {
        if (v >= c_.vertices.size())  // readers check ids; a complex built in code might not
          throw Error("surface '" + c_.surfaces[refs_[t].surface].name + "'",
                      "triangle " + std::to_string(site(t).triangle) + " uses vertex " + std::to_string(v) +
                          ", but there are only " + std::to_string(c_.vertices.size()) + " vertices");
        if (vertex_triangle_[v] == kNone) vertex_triangle_[v] = t;
        vertex_surface.push_back({v, refs_[t].surface, t});
      }
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
        degenerate_[t] = 1;
        tri = {tri[0], tri[0], tri[0]};
      }
      tris_.push_back(tri);
    }
    std::sort(vertex_surface.begin(), vertex_surface.end());
    auto same_surface = [](const auto& x, const auto& y) { return x[0] == y[0] && x[1] == y[1]; };
    vertex_surface.erase(std::unique(vertex_surface.begin(), vertex_surface.end(), same_surface), vertex_surface.end());
    vertex_surfaces_begin_.assign(c_.vertices.size() + 1, 0);
    vertex_surfaces_.reserve(vertex_surface.size());
    for (const auto& [v, s, t] : vertex_surface) {
      ++vertex_surfaces_begin_[v + 1];
      vertex_surfaces_.emplace_back(s, t);
    }
    for (std::size_t v = 0; v < c_.vertices.size(); ++v) vertex_surfaces_begin_[v + 1] += vertex_surfaces_begin_[v];
    edges_.emplace(tris_);

    report_.surfaces = c_.surfaces.size();
    report_.triangles = refs_.size();
    report_.vertices = c_.vertices.size();
  }

  void check_vertices() {
    bool any = false;
    for (std::uint32_t v = 0; v < c_.vertices.size(); ++v) {
      if (vertex_triangle_[v] == kNone) {
        Problem p;
        p.vertices = {v};
        p.where = P(v);
        add(Check::isolated_vertex, std::move(p));
        continue;
      }
      for (int d = 0; d < 3; ++d) {
        report_.box_min[d] = any ? std::min(report_.box_min[d], P(v)[d]) : P(v)[d];
        report_.box_max[d] = any ? std::max(report_.box_max[d], P(v)[d]) : P(v)[d];
      }
      any = true;
    }
    report_.diagonal = distance(report_.box_min, report_.box_max);
    report_.gap_tolerance = options_.gap_tolerance * report_.diagonal;
  }

  void check_triangles() {
    // Degenerate: repeated vertex, or three exactly collinear points.
    for (std::uint32_t t = 0; t < refs_.size(); ++t) {
      const Triangle& tri = triangle_at(c_, refs_[t]);
      if (!degenerate_[t] && CGAL::collinear(points_[tri[0]], points_[tri[1]], points_[tri[2]])) degenerate_[t] = 2;
      if (!degenerate_[t]) continue;
      Problem p;
      p.surfaces = {surface_of(t)};
      p.triangles = {site(t)};
      p.vertices = {tri[0], tri[1], tri[2]};
      p.where = centroid(t);
      p.detail = degenerate_[t] == 1 ? "repeated vertex" : "zero area";
      add(Check::degenerate_triangle, std::move(p));
    }
    // Duplicates: the same three vertices, in any order.
    std::vector<std::pair<Triangle, std::uint32_t>> keys;
    keys.reserve(refs_.size());
    for (std::uint32_t t = 0; t < refs_.size(); ++t) {
      if (degenerate_[t] == 1) continue;
      Triangle key = tris_[t];
      std::sort(key.begin(), key.end());
      keys.emplace_back(key, t);
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 0; i < keys.size();) {
      std::size_t j = i + 1;
      for (; j < keys.size() && keys[j].first == keys[i].first; ++j) {
        const std::uint32_t a = keys[i].second, b = keys[j].second;
        Problem p;
        p.surfaces = {surface_of(a), surface_of(b)};
        p.triangles = {site(a), site(b)};
        p.where = centroid(b);
        // Same winding when b is a rotation of a.
        const Triangle& ta = tris_[a];
        const Triangle& tb = tris_[b];
        const int k = static_cast<int>(std::find(tb.begin(), tb.end(), ta[0]) - tb.begin());
        p.detail = tb[(k + 1) % 3] == ta[1] ? "same winding" : "opposite winding";
        add(Check::duplicate_triangle, std::move(p));
      }
      i = j;
    }
  }

  // One pass over the distinct edges: non-manifold edges, free and feature
  // edges, near-tangent junctions, short edges, fans for the vertex check.
  void check_edges() {
    std::vector<double> lengths;
    edges_->for_each_edge(
        [&](const EdgeUse* first, const EdgeUse*) { lengths.push_back(distance(P(first->lo), P(first->hi))); });
    report_.edges = lengths.size();
    if (!lengths.empty()) {
      auto mid = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
      std::nth_element(lengths.begin(), mid, lengths.end());
      report_.median_edge = *mid;
    }
    report_.short_edge = options_.short_edge_ratio * report_.median_edge;

    edges_->for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
      const std::uint32_t lo = first->lo, hi = first->hi;
      const std::size_t n = static_cast<std::size_t>(last - first);
      // Uses are sorted by triangle, so those of one surface are adjacent.
      std::size_t surfaces = 0;
      for (const EdgeUse* g = first; g != last;) {
        const EdgeUse* h = g + 1;
        while (h != last && surface_of(h->triangle) == surface_of(g->triangle)) ++h;
        ++surfaces;
        if (h - g >= 3) {
          Problem p;
          p.surfaces = {surface_of(g->triangle)};
          for (const EdgeUse* u = g; u != h; ++u) p.triangles.push_back(site(u->triangle));
          p.edges = {{lo, hi}};
          p.where = midpoint(P(lo), P(hi));
          p.value = static_cast<double>(h - g);
          add(Check::non_manifold_edge, std::move(p));
        }
        g = h;
      }
      if (n == 1) free_edges_.push_back({surface_of(first->triangle), lo, hi});
      const bool feature = n != 2 || refs_[first[0].triangle].surface != refs_[first[1].triangle].surface ||
                           refs_[first[0].triangle].part != refs_[first[1].triangle].part;
      if (feature) {
        feature_ends_.emplace_back(lo, hi);
        feature_ends_.emplace_back(hi, lo);
      }
      if (surfaces >= 2) check_junction_angle(first, last);
      const double length = distance(P(lo), P(hi));
      if (length < report_.short_edge) {
        Problem p;
        for (const EdgeUse* u = first; u != last; ++u) {
          const std::uint32_t s = surface_of(u->triangle);
          if (std::find(p.surfaces.begin(), p.surfaces.end(), s) == p.surfaces.end()) p.surfaces.push_back(s);
        }
        p.triangles = {site(first->triangle)};
        p.edges = {{lo, hi}};
        p.where = midpoint(P(lo), P(hi));
        p.value = length;
        add(feature ? Check::short_feature_edge : Check::short_edge, std::move(p));
      }
    });
  }

  // The vertex of triangle t that is not on edge (lo, hi).
  std::uint32_t apex(std::uint32_t t, std::uint32_t lo, std::uint32_t hi) const {
    for (std::uint32_t v : tris_[t])
      if (v != lo && v != hi) return v;
    return lo;
  }

  // Smallest dihedral angle between triangles of different surfaces at one edge.
  void check_junction_angle(const EdgeUse* first, const EdgeUse* last) {
    const std::uint32_t lo = first->lo, hi = first->hi;
    const Point axis = P(hi) - P(lo);
    const double axis2 = dot(axis, axis);
    auto wing = [&](std::uint32_t t) {  // the triangle's direction away from the edge
      const Point d = P(apex(t, lo, hi)) - P(lo);
      return d - (dot(d, axis) / axis2) * axis;
    };
    double best = 180;
    const EdgeUse* best_a = nullptr;
    const EdgeUse* best_b = nullptr;
    for (const EdgeUse* a = first; a != last; ++a) {
      if (degenerate_[a->triangle]) continue;
      const Point wa = wing(a->triangle);
      for (const EdgeUse* b = a + 1; b != last; ++b) {
        if (degenerate_[b->triangle] || surface_of(a->triangle) == surface_of(b->triangle)) continue;
        const double angle = angle_between(wa, wing(b->triangle));
        if (angle < best) {
          best = angle;
          best_a = a;
          best_b = b;
        }
      }
    }
    if (!best_a || best >= options_.tangent_angle) return;
    Problem p;
    p.surfaces = {surface_of(best_a->triangle), surface_of(best_b->triangle)};
    p.triangles = {site(best_a->triangle), site(best_b->triangle)};
    p.edges = {{lo, hi}};
    p.where = midpoint(P(lo), P(hi));
    p.value = best;
    add(Check::near_tangent, std::move(p));
  }

  // Non-manifold vertices: around a vertex, the triangles of one surface that
  // are linked through edges with two triangles of that surface form fans;
  // more than one fan is a non-manifold vertex (two cones touching at a tip).
  void check_vertex_fans() {
    DisjointSets corners(tris_.size() * 3);
    auto corner = [&](std::uint32_t t, std::uint32_t v) {
      const Triangle& tri = tris_[t];
      return 3 * t + (tri[0] == v ? 0 : tri[1] == v ? 1 : 2);
    };
    edges_->for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
      for (const EdgeUse* g = first; g != last;) {
        const EdgeUse* h = g + 1;
        while (h != last && surface_of(h->triangle) == surface_of(g->triangle)) ++h;
        if (h - g == 2) {
          corners.join(corner(g[0].triangle, g->lo), corner(g[1].triangle, g->lo));
          corners.join(corner(g[0].triangle, g->hi), corner(g[1].triangle, g->hi));
        }
        g = h;
      }
    });
    // (vertex, surface, fan) for every corner; count distinct fans per (vertex, surface).
    std::vector<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> fans;
    fans.reserve(tris_.size() * 3);
    for (std::uint32_t t = 0; t < tris_.size(); ++t) {
      if (degenerate_[t] == 1) continue;
      for (std::uint32_t k = 0; k < 3; ++k) fans.emplace_back(tris_[t][k], surface_of(t), corners.find(3 * t + k));
    }
    std::sort(fans.begin(), fans.end());
    fans.erase(std::unique(fans.begin(), fans.end()), fans.end());
    for (std::size_t i = 0; i < fans.size();) {
      std::size_t j = i + 1;
      while (j < fans.size() && std::get<0>(fans[j]) == std::get<0>(fans[i]) &&
             std::get<1>(fans[j]) == std::get<1>(fans[i]))
        ++j;
      if (j - i >= 2) {
        const std::uint32_t v = std::get<0>(fans[i]);
        Problem p;
        p.surfaces = {std::get<1>(fans[i])};
        for (std::size_t k = i; k < j; ++k) p.triangles.push_back(site(std::get<2>(fans[k]) / 3));
        p.vertices = {v};
        p.where = P(v);
        p.value = static_cast<double>(j - i);
        add(Check::non_manifold_vertex, std::move(p));
      }
      i = j;
    }
  }

  void check_orientation() {
    for (std::uint32_t s = 0; s < c_.surfaces.size(); ++s) {
      const std::vector<Triangle> mine(tris_.begin() + surface_begin_[s], tris_.begin() + surface_begin_[s + 1]);
      const CoherentWinding winding = coherent_winding(mine, EdgeMap(mine));
      if (!winding.conflict) continue;
      Problem p;
      p.surfaces = {s};
      p.triangles = {site(surface_begin_[s] + winding.conflict->triangle)};
      p.vertices = {winding.conflict->vertex};
      p.where = P(winding.conflict->vertex);
      add(Check::non_orientable, std::move(p));
    }
  }

  // Free borders, as chains of edges connected through their vertices, per surface.
  void check_free_borders() {
    std::sort(free_edges_.begin(), free_edges_.end(), [](const FreeEdge& a, const FreeEdge& b) {
      return std::tie(a.surface, a.lo, a.hi) < std::tie(b.surface, b.lo, b.hi);
    });
    for (std::size_t i = 0; i < free_edges_.size();) {
      std::size_t j = i;
      while (j < free_edges_.size() && free_edges_[j].surface == free_edges_[i].surface) ++j;
      const std::uint32_t s = free_edges_[i].surface;
      std::vector<std::uint32_t> verts;
      for (std::size_t k = i; k < j; ++k) {
        verts.push_back(free_edges_[k].lo);
        verts.push_back(free_edges_[k].hi);
      }
      std::sort(verts.begin(), verts.end());
      verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
      auto local = [&](std::uint32_t v) {
        return static_cast<std::uint32_t>(std::lower_bound(verts.begin(), verts.end(), v) - verts.begin());
      };
      DisjointSets chains(verts.size());
      std::vector<std::uint32_t> degree(verts.size(), 0);
      for (std::size_t k = i; k < j; ++k) {
        const std::uint32_t a = local(free_edges_[k].lo), b = local(free_edges_[k].hi);
        chains.join(a, b);
        ++degree[a];
        ++degree[b];
      }
      // Chains in order of their smallest vertex id (roots are the smallest member).
      std::map<std::uint32_t, Problem> by_root;
      for (std::size_t k = i; k < j; ++k) {
        const FreeEdge& e = free_edges_[k];
        Problem& p = by_root[chains.find(local(e.lo))];
        p.edges.push_back({e.lo, e.hi});
        p.value += distance(P(e.lo), P(e.hi));
      }
      std::vector<char> open(verts.size(), 0);
      for (std::uint32_t v = 0; v < verts.size(); ++v)
        if (degree[v] != 2) open[chains.find(v)] = 1;
      FreeBorderSummary summary;
      summary.surface = s;
      for (auto& [root, p] : by_root) {
        p.surfaces = {s};
        p.vertices = {verts[root]};
        p.where = P(verts[root]);
        p.triangles = {site(triangle_of(verts[root], s))};
        p.detail = open[root] ? "open" : "closed";
        ++summary.chains;
        summary.edges += p.edges.size();
        summary.length += p.value;
        add(Check::free_border, std::move(p));
      }
      report_.free_borders.push_back(summary);
      i = j;
    }
  }

  // The surfaces of the problem's edges, and a triangle at each, for the report.
  void add_edge_sites(Problem& p) const {
    for (const auto& e : p.edges) {
      auto [first, last] = edges_->find(e[0], e[1]);
      for (const EdgeUse* u = first; u != last; ++u) {
        const std::uint32_t s = surface_of(u->triangle);
        if (std::find(p.surfaces.begin(), p.surfaces.end(), s) == p.surfaces.end()) p.surfaces.push_back(s);
      }
      if (first != last) p.triangles.push_back(site(first->triangle));
    }
  }

  // Feature curves meeting at a small angle: the smallest angle between two
  // feature edges at each vertex.
  void check_feature_corners() {
    std::sort(feature_ends_.begin(), feature_ends_.end());
    for (std::size_t i = 0; i < feature_ends_.size();) {
      std::size_t j = i + 1;
      while (j < feature_ends_.size() && feature_ends_[j].first == feature_ends_[i].first) ++j;
      const std::uint32_t v = feature_ends_[i].first;
      double best = 180;
      std::size_t best_a = i, best_b = i;
      for (std::size_t a = i; a < j; ++a) {
        const Point da = P(feature_ends_[a].second) - P(v);
        for (std::size_t b = a + 1; b < j; ++b) {
          const double angle = angle_between(da, P(feature_ends_[b].second) - P(v));
          if (angle < best) {
            best = angle;
            best_a = a;
            best_b = b;
          }
        }
      }
      if (best < options_.corner_angle) {
        Problem p;
        const std::uint32_t ea = feature_ends_[best_a].second, eb = feature_ends_[best_b].second;
        p.edges = {{std::min(v, ea), std::max(v, ea)}, {std::min(v, eb), std::max(v, eb)}};
        add_edge_sites(p);
        p.vertices = {v};
        p.where = P(v);
        p.value = best;
        add(Check::feature_corner, std::move(p));
      }
      i = j;
    }
  }

  // Feature curves closer to each other than curve_distance (0: half the
  // median edge, a gap the input's own resolution cannot show): CGAL's protecting balls on two curves may not overlap,
  // so they shrink to about half the gap along it. Two feature edges closer than that count only when the way between
  // them along the feature curves is more than kDetourFactor times their gap: near a corner curves are close because
  // they meet (check_feature_corners judges the angle there), not because they run side by side. Reported once per pair
  // of curves (chains of feature edges between vertices with other than two of them), where they are closest.
  void check_close_curves() {
    constexpr double kDetourFactor = 4;
    const double limit = options_.curve_distance > 0 ? options_.curve_distance : 0.5 * report_.median_edge;
    if (!(limit > 0)) return;
    std::vector<std::array<std::uint32_t, 2>> edges;  // feature edges, lo < hi, sorted
    std::vector<std::uint32_t> degree(c_.vertices.size(), 0);
    for (const auto& [v, w] : feature_ends_) {
      ++degree[v];
      if (v < w) edges.push_back({v, w});
    }
    std::sort(edges.begin(), edges.end());
    auto edge_index = [&](std::uint32_t a, std::uint32_t b) {
      const std::array<std::uint32_t, 2> e{std::min(a, b), std::max(a, b)};
      return static_cast<std::uint32_t>(std::lower_bound(edges.begin(), edges.end(), e) - edges.begin());
    };
    // Curves: edges joined through vertices of degree two (feature_ends_ is sorted by vertex).
    DisjointSets curves(edges.size());
    for (std::size_t i = 0; i + 1 < feature_ends_.size(); ++i) {
      const std::uint32_t v = feature_ends_[i].first;
      if (degree[v] == 2 && feature_ends_[i + 1].first == v)
        curves.join(edge_index(v, feature_ends_[i].second), edge_index(v, feature_ends_[i + 1].second));
    }
    // Whether the feature curves lead from edge a to edge b within `reach` (a
    // Dijkstra bounded by it). Called for every pair of nearby feature edges
    // (tens of thousands where the curve size is large): the distances live
    // in one array, reset where the last call touched it, and the queue's
    // storage is kept, so that a call allocates nothing.
    std::vector<double> reached(c_.vertices.size(), std::numeric_limits<double>::infinity());
    std::vector<std::uint32_t> touched;
    using Item = std::pair<double, std::uint32_t>;
    std::vector<Item> heap;
    const auto later = std::greater<Item>();
    auto linked_within = [&](std::uint32_t a, std::uint32_t b, double reach) {
      for (std::uint32_t v : touched) reached[v] = std::numeric_limits<double>::infinity();
      touched.clear();
      heap.clear();
      auto relax = [&](std::uint32_t v, double d) {
        if (!(d < reached[v])) return;
        if (reached[v] == std::numeric_limits<double>::infinity()) touched.push_back(v);
        reached[v] = d;
        heap.push_back({d, v});
        std::push_heap(heap.begin(), heap.end(), later);
      };
      relax(edges[a][0], 0.0);
      relax(edges[a][1], 0.0);
      while (!heap.empty()) {
        std::pop_heap(heap.begin(), heap.end(), later);
        const auto [d, v] = heap.back();
        heap.pop_back();
        if (d > reached[v]) continue;
        if (v == edges[b][0] || v == edges[b][1]) return true;
        auto range = std::equal_range(feature_ends_.begin(), feature_ends_.end(), std::make_pair(v, 0u),
                                      [](const auto& x, const auto& y) { return x.first < y.first; });
        for (auto it = range.first; it != range.second; ++it) {
          const double next = d + distance(P(v), P(it->second));
          if (next <= reach) relax(it->second, next);
        }
      }
      return false;
    };
    std::vector<Box> boxes;
    boxes.reserve(edges.size());
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
      double lo[3], hi[3];
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(P(edges[e][0])[k], P(edges[e][1])[k]) - limit / 2;
        hi[k] = std::max(P(edges[e][0])[k], P(edges[e][1])[k]) + limit / 2;
      }
      boxes.emplace_back(lo, hi, e);
    }
    struct Closest {
      double distance;
      std::uint32_t a, b;  // edges
    };
    std::map<std::pair<std::uint32_t, std::uint32_t>, Closest> pairs;  // by curve pair
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
      std::uint32_t a = x.info(), b = y.info();
      // Edges with a common end are linked at distance 0: nothing to measure.
      if (edges[a][0] == edges[b][0] || edges[a][0] == edges[b][1] || edges[a][1] == edges[b][0] ||
          edges[a][1] == edges[b][1])
        return;
      const double d = std::sqrt(CGAL::squared_distance(K::Segment_3(points_[edges[a][0]], points_[edges[a][1]]),
                                                        K::Segment_3(points_[edges[b][0]], points_[edges[b][1]])));
      if (d >= limit || linked_within(a, b, kDetourFactor * d)) return;
      std::uint32_t ca = curves.find(a), cb = curves.find(b);
      if (ca > cb) std::swap(a, b), std::swap(ca, cb);
      const auto key = std::make_pair(ca, cb);
      auto it = pairs.find(key);
      // Ties broken by edge index: the box algorithm's order is its own.
      if (it == pairs.end())
        pairs.emplace(key, Closest{d, a, b});
      else if (std::tie(d, a, b) < std::tie(it->second.distance, it->second.a, it->second.b))
        it->second = Closest{d, a, b};
    });
    for (const auto& [key, closest] : pairs) {
      Problem p;
      p.edges = {edges[closest.a], edges[closest.b]};
      add_edge_sites(p);
      p.where = 0.5 * (midpoint(P(p.edges[0][0]), P(p.edges[0][1])) + midpoint(P(p.edges[1][0]), P(p.edges[1][1])));
      p.value = closest.distance;
      add(Check::close_curves, std::move(p));
    }
  }

  // Whether two non-degenerate triangles meet anywhere but in the vertices
  // and edge they share (exact).
  bool meet_beyond_shared(std::uint32_t t1, std::uint32_t t2) const {
    const Triangle& a = tris_[t1];
    const Triangle& b = tris_[t2];
    int shared = 0, ia = -1, ib = -1;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (a[i] == b[j]) {
          ++shared;
          ia = i;
          ib = j;
        }
    const auto& V = points_;
    if (shared == 0) return CGAL::do_intersect(k_triangle(t1), k_triangle(t2));
    if (shared == 1) {
      // They meet beyond v only if the edge opposite v in one of them meets the other.
      const K::Segment_3 sa(V[a[(ia + 1) % 3]], V[a[(ia + 2) % 3]]);
      const K::Segment_3 sb(V[b[(ib + 1) % 3]], V[b[(ib + 2) % 3]]);
      return CGAL::do_intersect(sa, k_triangle(t2)) || CGAL::do_intersect(sb, k_triangle(t1));
    }
    if (shared == 2) {
      // Shared edge pq: they overlap only if coplanar with the apexes on the same side.
      std::uint32_t p = 0, q = 0, r = 0, s = 0;
      int found = 0;
      for (std::uint32_t v : a) {
        if (std::find(b.begin(), b.end(), v) == b.end())
          r = v;
        else
          (found++ == 0 ? p : q) = v;
      }
      for (std::uint32_t v : b)
        if (v != p && v != q) s = v;
      if (CGAL::orientation(V[p], V[q], V[r], V[s]) != CGAL::COPLANAR) return false;
      return CGAL::coplanar_orientation(V[p], V[q], V[r], V[s]) == CGAL::POSITIVE;
    }
    return false;  // the same vertices: a duplicate, reported as such
  }

  struct Contact {
    const char* kind = "crossing";
    double length = 0;
    Point where{0, 0, 0};
  };

  static Point to_point(const EK::Point_3& p) {
    return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  }

  // What the intersection of two intersecting triangles is, exactly.
  Contact describe_contact(std::uint32_t t1, std::uint32_t t2) const {
    auto exact = [&](std::uint32_t t) {
      const Triangle& tri = tris_[t];
      auto e = [&](std::uint32_t v) { return EK::Point_3(P(v)[0], P(v)[1], P(v)[2]); };
      return EK::Triangle_3(e(tri[0]), e(tri[1]), e(tri[2]));
    };
    const EK::Triangle_3 a = exact(t1), b = exact(t2);
    // On the border of a triangle: within one of its edges.
    auto on_border = [](const EK::Triangle_3& t, const std::vector<EK::Point_3>& pts) {
      for (int k = 0; k < 3; ++k) {
        const EK::Segment_3 edge(t.vertex(k), t.vertex(k + 1));
        if (std::all_of(pts.begin(), pts.end(), [&](const EK::Point_3& p) { return edge.has_on(p); })) return true;
      }
      return false;
    };
    Contact contact;
    const auto result = CGAL::intersection(a, b);
    if (!result) {  // cannot happen when the predicates said they meet
      contact.where = centroid(t2);
      return contact;
    }
    std::vector<EK::Point_3> pts;
    if (const auto* p = boost::get<EK::Point_3>(&*result)) {
      pts = {*p};
    } else if (const auto* s = boost::get<EK::Segment_3>(&*result)) {
      pts = {s->source(), s->target()};
      contact.length = std::sqrt(CGAL::to_double(s->squared_length()));
    } else if (const auto* t = boost::get<EK::Triangle_3>(&*result)) {
      pts = {t->vertex(0), t->vertex(1), t->vertex(2)};
      contact.kind = "overlapping";
    } else if (const auto* poly = boost::get<std::vector<EK::Point_3>>(&*result)) {
      pts = *poly;
      contact.kind = "overlapping";
    }
    Point sum{0, 0, 0};
    for (const EK::Point_3& p : pts) sum = sum + to_point(p);
    if (!pts.empty()) contact.where = (1.0 / static_cast<double>(pts.size())) * sum;
    if (pts.size() == 1 || (pts.size() == 2 && pts[0] == pts[1]))
      contact.kind = "point";  // often where a crossing curve passes through an edge of both
    else if (pts.size() == 2 && (on_border(a, pts) || on_border(b, pts)))
      contact.kind = "touching";
    return contact;
  }

  // Returns the intersecting pairs.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> check_triangle_pairs() {
    std::vector<Box> boxes;
    boxes.reserve(tris_.size());
    for (std::uint32_t t = 0; t < tris_.size(); ++t)
      if (!degenerate_[t]) boxes.push_back(triangle_box(t));
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
      const std::uint32_t a = std::min(x.info(), y.info()), b = std::max(x.info(), y.info());
      if (meet_beyond_shared(a, b)) pairs.emplace_back(a, b);
    });
    std::sort(pairs.begin(), pairs.end());  // the box algorithm's order is its own
    std::map<std::pair<std::uint32_t, std::uint32_t>, IntersectionSummary> summaries;
    for (const auto& [a, b] : pairs) {
      const Contact contact = describe_contact(a, b);
      const std::uint32_t sa = surface_of(a), sb = surface_of(b);
      IntersectionSummary& sum = summaries[{sa, sb}];
      sum.a = sa;
      sum.b = sb;
      ++sum.pairs;
      sum.length += contact.length;
      const std::string kind = contact.kind;
      (kind == "crossing"   ? sum.crossing
       : kind == "point"    ? sum.points
       : kind == "touching" ? sum.touching
                            : sum.overlapping) += 1;
      Problem p;
      p.surfaces = {sa, sb};
      p.triangles = {site(a), site(b)};
      p.where = contact.where;
      p.value = contact.length;
      p.detail = kind;
      add(sa == sb ? Check::self_intersection : Check::surface_intersection, std::move(p));
    }
    for (const auto& [key, sum] : summaries) report_.intersections.push_back(sum);
    return pairs;
  }

  // A vertex exactly inside an edge it is not an end of. Such a vertex lies on
  // every triangle using the edge, which it is not a vertex of, so each
  // T-junction shows up among the intersecting pairs: look there only.
  void check_t_junctions(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
    std::vector<std::array<std::uint32_t, 3>> found;  // (vertex, edge lo, edge hi)
    auto look = [&](std::uint32_t with_vertex, std::uint32_t with_edge) {
      const Triangle& tv = tris_[with_vertex];
      const Triangle& te = tris_[with_edge];
      for (std::uint32_t v : tv) {
        if (std::find(te.begin(), te.end(), v) != te.end()) continue;
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t a = te[k], b = te[(k + 1) % 3];
          if (CGAL::collinear(points_[a], points_[v], points_[b]) &&
              CGAL::collinear_are_strictly_ordered_along_line(points_[a], points_[v], points_[b]))
            found.push_back({v, std::min(a, b), std::max(a, b)});
        }
      }
    };
    for (const auto& [a, b] : pairs) {
      look(a, b);
      look(b, a);
    }
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    for (const auto& [v, lo, hi] : found) {
      const auto [first, last] = edges_->find(lo, hi);
      Problem p;
      p.surfaces = {first_surface_of_vertex(v), surface_of(first->triangle)};
      p.triangles = {site(vertex_triangle_[v]), site(first->triangle)};
      p.edges = {{lo, hi}};
      p.vertices = {v};
      p.where = P(v);
      add(Check::t_junction, std::move(p));
    }
  }

  // Free-border vertices close to a surface they are not welded to.
  void check_near_gaps() {
    const double tol = report_.gap_tolerance;
    if (free_edges_.empty() || !(tol > 0)) return;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> border;  // (vertex, surface whose free border it is on)
    for (const FreeEdge& e : free_edges_) {
      border.emplace_back(e.lo, e.surface);
      border.emplace_back(e.hi, e.surface);
    }
    std::sort(border.begin(), border.end());
    border.erase(std::unique(border.begin(), border.end()), border.end());
    std::vector<Box> vertex_boxes, triangle_boxes;
    for (std::uint32_t i = 0; i < border.size(); ++i) vertex_boxes.push_back(point_box(border[i].first, tol, i));
    for (std::uint32_t t = 0; t < tris_.size(); ++t)
      if (!degenerate_[t]) triangle_boxes.push_back(triangle_box(t));
    struct Candidate {
      std::uint32_t border, surface;
      double gap;
      std::uint32_t triangle;
      bool operator<(const Candidate& o) const {
        return std::tie(border, surface, gap, triangle) < std::tie(o.border, o.surface, o.gap, o.triangle);
      }
    };
    std::vector<Candidate> found;
    CGAL::box_intersection_d(vertex_boxes.begin(), vertex_boxes.end(), triangle_boxes.begin(), triangle_boxes.end(),
                             [&](const Box& vb, const Box& tb) {
                               const std::uint32_t v = border[vb.info()].first, t = tb.info();
                               const std::uint32_t s = surface_of(t);
                               if (surface_uses(s, v)) return;
                               const Triangle& tri = tris_[t];
                               const ClosestPoint cp = closest_point_on_triangle(P(v), P(tri[0]), P(tri[1]), P(tri[2]));
                               if (cp.squared_distance > tol * tol) return;
                               // On it exactly: a contact, which the intersection checks report.
                               if (CGAL::do_intersect(k_triangle(t), points_[v])) return;
                               found.push_back({vb.info(), s, std::sqrt(cp.squared_distance), t});
                             });
    std::sort(found.begin(), found.end());
    std::map<std::pair<std::uint32_t, std::uint32_t>, GapSummary> summaries;
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (i > 0 && found[i].border == found[i - 1].border && found[i].surface == found[i - 1].surface) continue;
      const auto [v, own] = border[found[i].border];
      Problem p;
      p.surfaces = {own, found[i].surface};
      p.triangles = {site(triangle_of(v, own)), site(found[i].triangle)};
      p.vertices = {v};
      p.where = P(v);
      p.value = found[i].gap;
      GapSummary& sum = summaries[{own, found[i].surface}];
      sum.a = own;
      sum.b = found[i].surface;
      ++sum.vertices;
      sum.max_gap = std::max(sum.max_gap, found[i].gap);
      add(Check::near_gap, std::move(p));
    }
    for (const auto& [key, sum] : summaries) report_.gaps.push_back(sum);
  }
};

}  // namespace

ValidationReport validate_complex(const SurfaceComplex& complex, const ValidateOptions& options,
                                  const ProgressCallback& progress) {
  return Validator(complex, options, progress).run();
}

}  // namespace geotet
