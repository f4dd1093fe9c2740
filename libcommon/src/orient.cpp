#include "geotet/orient.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "epick.hpp"
#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/text_reader.hpp"
#include "geotet/topology.hpp"

namespace geotet {

namespace {

// The triangles of one surface, with the way back to their parts.
struct SurfaceTriangles {
  std::vector<Triangle> triangles;
  std::vector<TriangleRef> refs;
};

SurfaceTriangles gather(const SurfaceComplex& complex, std::uint32_t surface) {
  SurfaceTriangles st;
  st.refs = triangle_refs(complex, surface);
  st.triangles.reserve(st.refs.size());
  for (const TriangleRef& r : st.refs) st.triangles.push_back(triangle_at(complex, r));
  return st;
}

Triangle flipped(const Triangle& t) { return {t[0], t[2], t[1]}; }

// Winding flips that make every piece coherent with its first triangle.
std::vector<char> coherent_flips(const SurfaceComplex& complex, std::uint32_t surface, const SurfaceTriangles& st,
                                 const EdgeMap& edges) {
  CoherentWinding winding = coherent_winding(st.triangles, edges);
  if (winding.conflict) {
    const Surface& s = complex.surfaces[surface];
    const TriangleRef& r = st.refs[winding.conflict->triangle];
    const Point& p = complex.vertices[winding.conflict->vertex];
    std::string where = s.source.empty() ? std::string() : s.source;
    const Part& part = s.parts[r.part];
    if (!where.empty() && r.index < part.source_lines.size() && part.source_lines[r.index] != 0)
      where += ":" + std::to_string(part.source_lines[r.index]);
    throw RejectedError(where, "surface '" + s.name +
                                   "' cannot be oriented coherently (it is one-sided, like a "
                                   "Moebius band) near " +
                                   format_point(p) + "; fix the surface or split it in two");
  }
  return std::move(winding.flip);
}

// Which side of the oriented piece `members` the point lies on: +1 in front,
// -1 behind, 0 on it. Decided at the closest point: exactly with the triangle's
// plane when the closest point is inside a triangle, by the angle-weighted
// pseudonormal when it is on an edge or vertex.
int side_of_piece(const SurfaceComplex& complex, const std::vector<Triangle>& oriented,
                  const std::vector<std::uint32_t>& members, const EdgeMap& edges, const Point& q) {
  const auto& V = complex.vertices;
  ClosestPoint best{{0, 0, 0}, std::numeric_limits<double>::infinity(), ClosestFeature::face};
  std::uint32_t best_t = members.front();
  for (std::uint32_t t : members) {
    const Triangle& tri = oriented[t];
    ClosestPoint c = closest_point_on_triangle(q, V[tri[0]], V[tri[1]], V[tri[2]]);
    if (c.squared_distance < best.squared_distance) {
      best = c;
      best_t = t;
    }
  }
  const Triangle& tri = oriented[best_t];
  if (best.feature == ClosestFeature::face) {
    const auto o = CGAL::orientation(to_cgal(V[tri[0]]), to_cgal(V[tri[1]]), to_cgal(V[tri[2]]), to_cgal(q));
    return o == CGAL::POSITIVE ? 1 : o == CGAL::NEGATIVE ? -1 : 0;
  }
  auto unit_normal = [&](const Triangle& t) {
    Point n = area_normal(V[t[0]], V[t[1]], V[t[2]]);
    const double len = norm(n);
    return len > 0 ? (1.0 / len) * n : n;
  };
  Point pseudo{0, 0, 0};
  if (best.feature == ClosestFeature::edge01 || best.feature == ClosestFeature::edge12 ||
      best.feature == ClosestFeature::edge20) {
    const int k = best.feature == ClosestFeature::edge01 ? 0 : best.feature == ClosestFeature::edge12 ? 1 : 2;
    auto [first, last] = edges.find(tri[k], tri[(k + 1) % 3]);
    for (auto it = first; it != last; ++it) pseudo = pseudo + unit_normal(oriented[it->triangle]);
  } else {
    const int k = best.feature == ClosestFeature::vertex0 ? 0 : best.feature == ClosestFeature::vertex1 ? 1 : 2;
    const std::uint32_t v = tri[k];
    for (std::uint32_t t : members) {
      const Triangle& o = oriented[t];
      for (int j = 0; j < 3; ++j) {
        if (o[j] != v) continue;
        const Point e1 = V[o[(j + 1) % 3]] - V[v], e2 = V[o[(j + 2) % 3]] - V[v];
        const double l1 = norm(e1), l2 = norm(e2);
        if (l1 == 0 || l2 == 0) continue;
        const double angle = std::acos(std::clamp(dot(e1, e2) / (l1 * l2), -1.0, 1.0));
        pseudo = pseudo + angle * unit_normal(o);
      }
    }
  }
  const double s = dot(q - best.point, pseudo);
  return s > 0 ? 1 : s < 0 ? -1 : 0;
}

}  // namespace

OrientResult orient_surfaces(SurfaceComplex& complex, const OrientOptions& options, const ProgressCallback& progress) {
  OrientResult result;
  const OrientPoint* global_point = nullptr;
  for (const OrientPoint& p : options.points) {
    if (p.name.empty()) {
      if (global_point) throw Error("--point", "give at most one reference point for all surfaces");
      global_point = &p;
    } else if (complex.find_surface(p.name) < 0) {
      throw Error("--point " + p.name, "no surface is named '" + p.name + "'");
    }
  }
  if (global_point && options.up)
    throw Error("", "--up and a reference point for all surfaces contradict each other; choose one");

  const auto& V = complex.vertices;
  for (std::uint32_t s = 0; s < complex.surfaces.size(); ++s) {
    report(progress, "orienting", static_cast<double>(s) / complex.surfaces.size(), complex.surfaces[s].name);
    const SurfaceTriangles st = gather(complex, s);
    const EdgeMap edges(st.triangles);
    std::vector<char> flip = coherent_flips(complex, s, st, edges);
    auto [piece_of, piece_count] = manifold_components(st.triangles, edges);

    SurfaceOrientation summary;
    summary.name = complex.surfaces[s].name;
    summary.pieces = piece_count;
    const OrientPoint* point = global_point;
    for (const OrientPoint& p : options.points)
      if (p.name == summary.name) point = &p;

    std::vector<Triangle> oriented(st.triangles.size());
    for (std::size_t t = 0; t < oriented.size(); ++t)
      oriented[t] = flip[t] ? flipped(st.triangles[t]) : st.triangles[t];
    std::vector<std::vector<std::uint32_t>> members(piece_count);
    for (std::uint32_t t = 0; t < oriented.size(); ++t) members[piece_of[t]].push_back(t);

    std::vector<std::string> rules;
    for (std::uint32_t piece = 0; piece < piece_count; ++piece) {
      const auto& m = members[piece];
      bool flip_piece = false;
      std::string rule = "kept";
      Point sum{0, 0, 0};
      double volume6 = 0;
      bool closed = true;
      for (std::uint32_t t : m) {
        const Triangle& tri = oriented[t];
        sum = sum + area_normal(V[tri[0]], V[tri[1]], V[tri[2]]);
        volume6 += dot(V[tri[0]], cross(V[tri[1]], V[tri[2]]));
        for (int k = 0; k < 3; ++k) {
          auto [first, last] = edges.find(tri[k], tri[(k + 1) % 3]);
          if (last - first != 2) closed = false;
        }
      }
      if (point) {
        const int side = side_of_piece(complex, oriented, m, edges, point->point);
        if (side == 0)
          throw RejectedError("--point", "the reference point " + format_point(point->point) + " lies on surface '" +
                                             summary.name + "'; choose a point inside a subdomain");
        flip_piece = side > 0;
        rule = "point";
      } else if (options.outward && closed) {
        flip_piece = volume6 < 0;
        rule = "outward";
      } else if (options.up) {
        const double len = norm(sum);
        const double limit = std::sin(1.0 * M_PI / 180.0) * len;
        if (len == 0) {
          result.warnings.push_back("surface '" + summary.name +
                                    "': a piece has no mean normal (closed?); --up left it as it is");
        } else if (std::abs(sum[2]) >= limit) {
          flip_piece = sum[2] < 0;
          rule = "up (+z)";
        } else if (std::abs(sum[0]) >= limit) {
          flip_piece = sum[0] < 0;
          rule = "up (vertical, +x)";
        } else {
          flip_piece = sum[1] < 0;
          rule = "up (vertical, +y)";
        }
      } else if (options.outward) {
        result.warnings.push_back("surface '" + summary.name + "': a piece is not closed; --outward left it as it is");
      }
      if (flip_piece)
        for (std::uint32_t t : m) flip[t] ^= 1;
      if (std::find(rules.begin(), rules.end(), rule) == rules.end()) rules.push_back(rule);
    }
    for (std::size_t i = 0; i < rules.size(); ++i) summary.rule += (i ? ", " : "") + rules[i];

    // Apply, splitting labelled parts whose triangles did not all flip alike.
    Surface& surface = complex.surfaces[s];
    std::vector<Part> parts;
    std::size_t t = 0;
    for (Part& part : surface.parts) {
      if (part.triangles.empty()) {
        parts.push_back(std::move(part));
        continue;
      }
      Part kept = part, swapped;
      kept.triangles.clear();
      kept.source_lines.clear();
      swapped.sides = {part.sides.back, part.sides.front};
      const bool lines = !part.source_lines.empty();
      for (std::size_t i = 0; i < part.triangles.size(); ++i, ++t) {
        const bool f = flip[t] != 0;
        summary.flipped_triangles += f;
        Part& into = f && part.sides.known() ? swapped : kept;
        into.triangles.push_back(f ? flipped(part.triangles[i]) : part.triangles[i]);
        if (lines) into.source_lines.push_back(i < part.source_lines.size() ? part.source_lines[i] : 0);
      }
      if (kept.triangles.empty()) {
        parts.push_back(std::move(swapped));
      } else {
        parts.push_back(std::move(kept));
        if (!swapped.triangles.empty()) {
          parts.push_back(std::move(swapped));
          ++summary.split_parts;
        }
      }
    }
    surface.parts = std::move(parts);
    result.surfaces.push_back(std::move(summary));
  }
  report(progress, "orienting", 1.0);
  return result;
}

}  // namespace geotet
