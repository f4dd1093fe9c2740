// The extend step: a sheet that stops short of a wall or of another surface
// gets a strip of triangles along its free border, continuing it along its
// own tangent plane to a little past the wall or surface (the overshoot), so
// that the intersect step sees a clean crossing instead of a border lying on
// (or just short of) the other surface. What lies past is clipped or trimmed.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "conform_steps.hpp"
#include "geotet/geometry.hpp"
#include "geotet/spatial.hpp"
#include "geotet/topology.hpp"

namespace geotet::conform {
namespace {

Point normalized(const Point& p) {
  const double n = norm(p);
  return n > 0 ? (1.0 / n) * p : Point{0, 0, 0};
}

// A free-border edge as its triangle runs it (a -> b), with the triangle's third vertex.
struct BorderEdge {
  std::uint32_t a, b, c;
  bool flipped;  // its triangle is wound against the smoothed normals
};

// The free border of one sheet, with what the extension needs at each vertex:
// the surface normal (coherently wound, smoothed over the neighbours) and the
// outward direction across the border (smoothed along it).
struct Border {
  std::vector<BorderEdge> edges;
  std::map<std::uint32_t, std::vector<std::size_t>> edges_at;  // border vertex -> its border edges
  std::map<std::uint32_t, Point> normal, outward;
};

Border find_border(const Work& work, const Sheet& sheet) {
  Border border;
  const EdgeMap edges(sheet.triangles);
  const CoherentWinding winding = coherent_winding(sheet.triangles, edges);
  std::map<std::uint32_t, Point> raw_normal;
  std::map<std::uint32_t, std::vector<std::uint32_t>> neighbours;
  for (std::size_t i = 0; i < sheet.triangles.size(); ++i) {
    const Triangle& t = sheet.triangles[i];
    Point n = area_normal(work.vertices[t[0]], work.vertices[t[1]], work.vertices[t[2]]);
    if (i < winding.flip.size() && winding.flip[i]) n = -1.0 * n;
    for (int k = 0; k < 3; ++k) {
      raw_normal[t[k]] = raw_normal[t[k]] + n;
      neighbours[t[k]].push_back(t[(k + 1) % 3]);
    }
  }
  edges.for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
    if (last - first != 1) return;
    const Triangle& t = sheet.triangles[first->triangle];
    int k = 0;
    while (!(t[k] == first->lo && t[(k + 1) % 3] == first->hi) && !(t[k] == first->hi && t[(k + 1) % 3] == first->lo))
      ++k;
    const bool flipped = first->triangle < winding.flip.size() && winding.flip[first->triangle];
    const BorderEdge e{t[k], t[(k + 1) % 3], t[(k + 2) % 3], flipped};
    border.edges_at[e.a].push_back(border.edges.size());
    border.edges_at[e.b].push_back(border.edges.size());
    border.edges.push_back(e);
  });
  for (const auto& [v, uses] : border.edges_at) {
    // Normal: this vertex's and its neighbours' (smooths a marching-cubes border).
    Point n = raw_normal[v];
    for (std::uint32_t u : neighbours[v]) n = n + raw_normal[u];
    border.normal[v] = normalized(n);
    Point o{0, 0, 0};
    for (std::size_t e : uses) {
      const BorderEdge& be = border.edges[e];
      const Point& a = work.vertices[be.a];
      const Point& b = work.vertices[be.b];
      const Point along = normalized(b - a);
      const Point away = 0.5 * (a + b) - work.vertices[be.c];
      o = o + normalized(away - dot(away, along) * along);
    }
    border.outward[v] = o;
  }
  // Along the border: the neighbours' outward directions count half.
  std::map<std::uint32_t, Point> smoothed;
  for (const auto& [v, uses] : border.edges_at) {
    Point o = 2.0 * border.outward[v];
    for (std::size_t e : uses) {
      const BorderEdge& be = border.edges[e];
      o = o + border.outward[be.a == v ? be.b : be.a];
    }
    const Point& n = border.normal[v];
    smoothed[v] = normalized(o - dot(o, n) * n);
  }
  border.outward = std::move(smoothed);
  return border;
}

// Adds the strip over every border edge whose two ends were given a new
// position, skipping quads that would fold back over the sheet. Returns the
// number of border edges extended and records lengths and areas.
// `onto` names border vertices whose strip side ends on a border neighbour
// instead of a new vertex (a one-cell step of the border towards the wall).
std::size_t add_strip(Work& work, Sheet& sheet, const Border& border, const std::map<std::uint32_t, Point>& moved,
                      const std::map<std::uint32_t, std::uint32_t>& onto, const std::string& target,
                      SurfaceChanges& change) {
  std::map<std::uint32_t, std::uint32_t> copy(onto);  // border vertex -> its moved copy
  auto copy_of = [&](std::uint32_t v) {
    auto [it, added] = copy.emplace(v, static_cast<std::uint32_t>(work.vertices.size()));
    if (added) work.vertices.push_back(moved.at(v));
    return it->second;
  };
  std::size_t extended = 0;
  for (const BorderEdge& e : border.edges) {
    if (!moved.count(e.a) || !moved.count(e.b)) continue;
    const auto step = [&](std::uint32_t from, std::uint32_t to) {
      auto it = onto.find(from);
      return it != onto.end() && it->second == to;
    };
    if (step(e.a, e.b) || step(e.b, e.a)) continue;  // the step's own edge becomes the strip's side
    const Point a = work.vertices[e.a];              // copies: copy_of() below grows the array
    const Point b = work.vertices[e.b];
    // The sheet's side of the strip: the border triangle's normal, or the
    // smoothed normals where it is a sliver (no reliable normal of its own).
    Point sheet_normal = area_normal(a, b, work.vertices[e.c]);
    const double longest = std::max({distance(a, b), distance(b, work.vertices[e.c]), distance(a, work.vertices[e.c])});
    if (norm(sheet_normal) < 0.05 * longest * longest)
      sheet_normal = (e.flipped ? -1.0 : 1.0) * (border.normal.at(e.a) + border.normal.at(e.b));
    const auto end_of = [&](std::uint32_t v) {
      auto it = onto.find(v);
      return it != onto.end() ? work.vertices[it->second] : moved.at(v);
    };
    const Point a2 = end_of(e.a);
    const Point b2 = end_of(e.b);
    const Point n1 = area_normal(b, a, a2);
    const Point n2 = area_normal(b, a2, b2);
    // Folded back over the sheet, or flat (the edge runs the way its ends move): no strip there.
    const double flat = 0.05 * distance(a, b);
    if (dot(n1, sheet_normal) <= 0 || dot(n2, sheet_normal) <= 0 || norm(n1) <= flat * distance(a, a2) ||
        norm(n2) <= flat * distance(b, b2))
      continue;
    const std::uint32_t ca = copy_of(e.a), cb = copy_of(e.b);
    sheet.triangles.push_back({e.b, e.a, ca});
    sheet.triangles.push_back({e.b, ca, cb});
    ++extended;
    change.border_length_extended += distance(a, b);
    change.area_added += 0.5 * (norm(n1) + norm(n2));
    for (std::uint32_t v : {e.a, e.b}) {
      const double moved_by = distance(work.vertices[v], moved.at(v));
      if (moved_by > change.max_extension) {
        change.max_extension = moved_by;
        change.extension_where = work.vertices[v];
      }
    }
  }
  if (extended) {
    change.border_edges_extended += extended;
    if (std::find(change.extended_to.begin(), change.extended_to.end(), target) == change.extended_to.end())
      change.extended_to.push_back(target);
  }
  return extended;
}

}  // namespace

void extend_to_walls(Work& work, std::size_t s, const Box& box, double distance_limit, double overshoot,
                     WallDirection direction_mode, SurfaceChanges& change) {
  if (distance_limit <= 0) return;
  const double facing = 0.5;      // cos 60: the border must face the wall within 60 degrees
  const double min_sine2 = 0.25;  // the sheet must make at least 30 degrees with the wall
  struct Plane {
    int axis, side;
    double at, beyond;
    Point normal;
  };
  std::vector<Plane> planes;
  for (int w = 0; w < kWallCount; ++w) {
    const Wall wall = static_cast<Wall>(w);
    Plane plane{wall_axis(wall), wall_side(wall), 0, 0, {0, 0, 0}};
    plane.at = plane.side > 0 ? box.max[plane.axis] : box.min[plane.axis];
    plane.beyond = plane.at + plane.side * overshoot;
    plane.normal[plane.axis] = plane.side;
    planes.push_back(plane);
  }
  const auto gap = [&](const Plane& plane, const Point& p) { return plane.side * (plane.at - p[plane.axis]); };
  // The walls a border vertex is close to: within the distance, not yet well past, beside the box.
  const auto near = [&](const Plane& plane, const Point& p) {
    const double g = gap(plane, p);
    if (g > distance_limit || g <= -0.5 * overshoot) return false;
    for (int a = 0; a < 3; ++a)
      if (a != plane.axis && (p[a] < box.min[a] - distance_limit || p[a] > box.max[a] + distance_limit)) return false;
    return true;
  };
  // From p along d to past every wall in `walls` that d goes towards.
  const auto past = [&](const Point& p, const Point& d, const std::vector<int>& walls) -> std::optional<Point> {
    double t = 0;
    for (int w : walls) {
      const Plane& plane = planes[w];
      if (plane.side * d[plane.axis] <= 0.1 * norm(d)) continue;
      t = std::max(t, (plane.beyond - p[plane.axis]) / d[plane.axis]);
    }
    if (t <= 0) return std::nullopt;
    return p + t * d;
  };
  {
    Sheet& sheet = work.sheets[s];
    const Border border = find_border(work, sheet);
    std::map<std::uint32_t, Point> moved;
    std::map<std::uint32_t, std::vector<int>> close;  // border vertex -> the walls it is close to
    std::vector<std::uint32_t> candidates;            // close to a wall, but facing none: moved only beside moved ones
    std::vector<std::string> targets;
    std::map<std::uint32_t, Point> direction;
    std::map<std::uint32_t, std::vector<int>> facing_of;
    for (const auto& [v, uses] : border.edges_at) {
      if (uses.size() != 2) continue;  // a pinched border vertex: leave it
      const Point& p = work.vertices[v];
      const Point& n = border.normal.at(v);
      std::vector<int> walls, facing_walls;
      Point d{0, 0, 0};
      for (int w = 0; w < kWallCount; ++w) {
        if (!near(planes[w], p)) continue;
        walls.push_back(w);
        const Point& wn = planes[w].normal;
        const Point along = wn - dot(wn, n) * n;  // the wall's normal in the sheet's tangent plane
        if (direction_mode == WallDirection::normal) {
          // A prism: every border vertex close to the wall goes (a strip over
          // an edge across the wall would be flat, and add_strip leaves it out).
          facing_walls.push_back(w);
          d = d + wn;
          continue;
        }
        if (dot(along, wn) < min_sine2 || dot(border.outward.at(v), wn) < facing) continue;
        facing_walls.push_back(w);
        d = d + normalized(along);
      }
      if (walls.empty()) continue;
      close.emplace(v, walls);
      if (facing_walls.empty()) {
        candidates.push_back(v);
        continue;
      }
      direction.emplace(v, normalized(d));
      facing_of.emplace(v, facing_walls);
    }
    // Along the border, directions averaged with the neighbours' (twice):
    // per-vertex tangents of a noisy border cross each other.
    for (int round = 0; direction_mode == WallDirection::tangent && round < 2; ++round) {
      std::map<std::uint32_t, Point> averaged;
      for (const auto& [v, d] : direction) {
        Point sum = 2.0 * d;
        for (std::size_t e : border.edges_at.at(v)) {
          const BorderEdge& be = border.edges[e];
          auto it = direction.find(be.a == v ? be.b : be.a);
          if (it != direction.end()) sum = sum + it->second;
        }
        averaged.emplace(v, normalized(sum));
      }
      direction = std::move(averaged);
    }
    for (const auto& [v, d] : direction) {
      const auto to = past(work.vertices[v], d, facing_of.at(v));
      if (!to) {
        candidates.push_back(v);
        continue;
      }
      moved.emplace(v, *to);
      for (int w : facing_of.at(v))
        if (std::find(targets.begin(), targets.end(), to_string(static_cast<Wall>(w))) == targets.end())
          targets.push_back(to_string(static_cast<Wall>(w)));
    }
    // A notch or a short stretch of the border that does not face the wall
    // (marching-cubes borders zigzag) goes the way its moved neighbours go;
    // left behind, it would leave a gap between the sheet and the wall.
    for (bool grew = !moved.empty(); grew;) {
      grew = false;
      for (std::uint32_t v : candidates) {
        if (moved.count(v)) continue;
        Point d{0, 0, 0};
        for (std::size_t e : border.edges_at.at(v)) {
          const BorderEdge& be = border.edges[e];
          const std::uint32_t u = be.a == v ? be.b : be.a;
          auto it = moved.find(u);
          if (it != moved.end()) d = d + normalized(it->second - work.vertices[u]);
        }
        if (norm(d) == 0) continue;
        if (const auto to = past(work.vertices[v], d, close.at(v))) {
          moved.emplace(v, *to);
          grew = true;
        }
      }
    }
    // A border vertex one step in from a neighbour that is on a wall, the
    // step pointing where it would move: its strip side is that step (a copy
    // of its own would lie on the step's line).
    std::map<std::uint32_t, std::uint32_t> onto;
    for (const auto& [v, to] : moved) {
      const Point& p = work.vertices[v];
      const Point way = normalized(to - p);
      for (std::size_t e : border.edges_at.at(v)) {
        const BorderEdge& be = border.edges[e];
        const std::uint32_t u = be.a == v ? be.b : be.a;
        if (!moved.count(u) || onto.count(u)) continue;
        const Point& q = work.vertices[u];
        bool on_wall = false;
        for (int w : close.at(v))
          on_wall = on_wall || (std::abs(gap(planes[w], q)) <= 0.5 * overshoot && gap(planes[w], p) > overshoot);
        if (on_wall && dot(normalized(q - p), way) > 0.9) onto[v] = u;
      }
    }
    if (moved.empty()) return;
    const std::size_t before = change.extended_to.size();
    if (add_strip(work, sheet, border, moved, onto, targets.empty() ? "the walls" : targets.front(), change)) {
      change.extended_to.resize(before);
      for (const std::string& t : targets)
        if (std::find(change.extended_to.begin(), change.extended_to.end(), t) == change.extended_to.end())
          change.extended_to.push_back(t);
    }
  }
}

std::size_t left_short_of_walls(const Work& work, std::size_t s, const Box& box, double distance_limit,
                                double overshoot) {
  const Border border = find_border(work, work.sheets[s]);
  std::size_t count = 0;
  for (const auto& [v, uses] : border.edges_at) {
    const Point& p = work.vertices[v];
    double nearest = std::numeric_limits<double>::infinity();
    for (int w = 0; w < kWallCount; ++w) {
      const int axis = wall_axis(static_cast<Wall>(w)), side = wall_side(static_cast<Wall>(w));
      nearest = std::min(nearest, side * ((side > 0 ? box.max[axis] : box.min[axis]) - p[axis]));
    }
    if (nearest > 0.5 * overshoot && nearest <= distance_limit) ++count;  // inside, short of a wall
  }
  return count;
}

void extend_to_surfaces(Work& work, double distance_limit, double overshoot, std::vector<SurfaceChanges>& changes) {
  if (distance_limit <= 0) return;
  const std::size_t inputs = work.input_sheets();
  if (inputs < 2) return;
  // One search over every sheet as it is before this step, so that the order
  // of the sheets does not matter.
  std::vector<Triangle> all;
  std::vector<std::uint32_t> sheet_of;
  std::vector<std::uint32_t> uses(work.vertices.size(), 0);  // sheets using each vertex, as a bit count
  std::vector<std::int64_t> first_sheet(work.vertices.size(), -1);
  for (std::uint32_t s = 0; s < inputs; ++s)
    for (const Triangle& t : work.sheets[s].triangles) {
      all.push_back(t);
      sheet_of.push_back(s);
      for (std::uint32_t v : t) {
        if (first_sheet[v] < 0) first_sheet[v] = s;
        if (first_sheet[v] != s) uses[v] = 2;
      }
    }
  const TriangleSearch search(work.vertices, all);
  std::vector<std::map<std::uint32_t, Point>> moves(inputs);
  std::vector<std::map<std::uint32_t, std::uint32_t>> targets(inputs);
  std::vector<Border> borders;
  for (std::uint32_t s = 0; s < inputs; ++s) {
    borders.push_back(find_border(work, work.sheets[s]));
    for (const auto& [v, edges_at] : borders.back().edges_at) {
      if (edges_at.size() != 2 || uses[v] > 1) continue;  // pinched, or already on another surface
      const Point& p = work.vertices[v];
      const Point& o = borders.back().outward.at(v);
      if (norm(o) == 0) continue;
      const auto hit = search.first_hit(p, p + o, [&](std::uint32_t t) { return sheet_of[t] == s; });
      if (!hit || hit->distance > distance_limit) continue;
      moves[s].emplace(v, p + (hit->distance + overshoot) * o);
      targets[s].emplace(v, sheet_of[hit->triangle]);
    }
  }
  for (std::uint32_t s = 0; s < inputs; ++s) {
    if (moves[s].empty()) continue;
    // Name the surface most of the border was extended to.
    std::map<std::uint32_t, std::size_t> votes;
    for (const auto& [v, target] : targets[s]) ++votes[target];
    const auto most =
        std::max_element(votes.begin(), votes.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
    add_strip(work, work.sheets[s], borders[s], moves[s], {}, work.sheets[most->first].name, changes[s]);
  }
}

}  // namespace geotet::conform
