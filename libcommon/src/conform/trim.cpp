// The clip and trim steps, on the intersected model: every crossing is an
// edge shared by the sheets that cross, so "outside the box" and "dangling
// past a surface" are decided face by face and piece by piece.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "conform_steps.hpp"
#include "geotet/geometry.hpp"
#include "geotet/spatial.hpp"
#include "geotet/topology.hpp"

namespace geotet::conform {
namespace {

Point centroid(const Work& work, const Triangle& t) {
  return (1.0 / 3.0) * (work.vertices[t[0]] + work.vertices[t[1]] + work.vertices[t[2]]);
}

// Removes the triangles `drop` says, adding their area to `area`.
template <class Drop>
void remove_triangles(const Work& work, Sheet& sheet, double& area, Drop drop) {
  std::vector<Triangle> kept;
  kept.reserve(sheet.triangles.size());
  for (std::size_t i = 0; i < sheet.triangles.size(); ++i) {
    if (drop(i))
      area += triangle_area(work, sheet.triangles[i]);
    else
      kept.push_back(sheet.triangles[i]);
  }
  sheet.triangles = std::move(kept);
}

// Distance from points to a set of segments, through a grid of cells of the
// query radius: only a segment in the 27 cells around a point can be nearer.
class SegmentGrid {
 public:
  // Cells of at least the radius, so that the 27 around a point hold every
  // segment within it; and at least `cell`, so that a radius far below the
  // segments' length (--trim 1e-300) does not spread one over countless cells.
  SegmentGrid(const std::vector<Point>& vertices, double radius, double cell)
      : vertices_(vertices), radius_(radius), cell_(std::max(radius, cell)) {}
  void add(std::uint32_t a, std::uint32_t b) {
    const std::size_t id = segments_.size();
    segments_.push_back({a, b});
    const Key lo = key(vertices_[a], vertices_[b], false), hi = key(vertices_[a], vertices_[b], true);
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z) cells_[{x, y, z}].push_back(id);
  }
  // The distance to the nearest segment when it is under the radius, else infinity.
  double nearest(const Point& p) const {
    const Key c = key(p, p, false);
    double best = std::numeric_limits<double>::infinity();
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells_.end()) continue;
          for (std::size_t s : it->second) best = std::min(best, segment_distance(p, segments_[s]));
        }
    return best < radius_ ? best : std::numeric_limits<double>::infinity();
  }

 private:
  using Key = std::array<std::int64_t, 3>;
  Key key(const Point& a, const Point& b, bool upper) const {
    Key k{};
    for (int i = 0; i < 3; ++i)
      k[i] = static_cast<std::int64_t>(std::floor((upper ? std::max(a[i], b[i]) : std::min(a[i], b[i])) / cell_));
    return k;
  }
  double segment_distance(const Point& p, const std::array<std::uint32_t, 2>& s) const {
    const Point& a = vertices_[s[0]];
    const Point ab = vertices_[s[1]] - a;
    const double len2 = dot(ab, ab);
    const double t = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return distance(p, a + t * ab);
  }
  const std::vector<Point>& vertices_;
  double radius_, cell_;
  std::vector<std::array<std::uint32_t, 2>> segments_;
  std::unordered_map<Key, std::vector<std::size_t>, CellHash> cells_;
};

// Free-border vertices left just short of a wall (where two strips meet at
// a corner of the box) moved onto it, unless that would flip one of their
// triangles: a gap narrower than the overshoot would leak between strata.
void snap_borders_to_walls(Work& work, const Box& box, double close_to_wall) {
  for (std::size_t s = 0; s < work.input_sheets(); ++s) {
    const Sheet& sheet = work.sheets[s];
    const EdgeMap edges(sheet.triangles);
    std::map<std::uint32_t, std::vector<std::uint32_t>> triangles_at;  // free-border vertex -> its triangles
    edges.for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
      if (last - first == 1) triangles_at[first->lo], triangles_at[first->hi];
    });
    for (std::uint32_t t = 0; t < sheet.triangles.size(); ++t)
      for (std::uint32_t v : sheet.triangles[t]) {
        auto it = triangles_at.find(v);
        if (it != triangles_at.end()) it->second.push_back(t);
      }
    for (const auto& [v, incident] : triangles_at) {
      const Point old = work.vertices[v];
      Point p = old;
      for (int w = 0; w < kWallCount; ++w) {
        const int axis = wall_axis(static_cast<Wall>(w));
        const double plane = wall_side(static_cast<Wall>(w)) > 0 ? box.max[axis] : box.min[axis];
        if (p[axis] != plane && std::abs(p[axis] - plane) < close_to_wall) p[axis] = plane;
      }
      if (p == old) continue;
      bool flips = false;
      for (std::uint32_t t : incident) {
        const Triangle& tri = sheet.triangles[t];
        const Point before = area_normal(work.vertices[tri[0]], work.vertices[tri[1]], work.vertices[tri[2]]);
        work.vertices[v] = p;
        const Point after = area_normal(work.vertices[tri[0]], work.vertices[tri[1]], work.vertices[tri[2]]);
        // Nor may it lay a triangle flat in a wall.
        bool in_wall = false;
        for (int a = 0; a < 3; ++a)
          in_wall = in_wall || (p[a] != old[a] && work.vertices[tri[0]][a] == p[a] &&
                                work.vertices[tri[1]][a] == p[a] && work.vertices[tri[2]][a] == p[a]);
        work.vertices[v] = old;
        flips = flips || in_wall || dot(before, after) <= 0;
      }
      if (!flips) work.vertices[v] = p;
    }
  }
}

}  // namespace

void clip_to_box(Work& work, const Box& box, double close_to_wall, std::vector<SurfaceChanges>& changes) {
  const std::size_t inputs = work.input_sheets();
  for (std::size_t s = 0; s < inputs; ++s) {
    Sheet& sheet = work.sheets[s];
    const double before = sheet_area(work, sheet);
    for (int w = 0; w < kWallCount; ++w) {
      const int axis = wall_axis(static_cast<Wall>(w)), side = wall_side(static_cast<Wall>(w));
      const double plane = side > 0 ? box.max[axis] : box.min[axis];
      const auto inside = [&](std::uint32_t v) { return side * (plane - work.vertices[v][axis]); };
      // The point where edge (u, v) crosses the plane, made once per edge so
      // that the two triangles of an edge share it; exactly on the plane.
      std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> crossing;
      const auto cut = [&](std::uint32_t u, std::uint32_t v) {
        const std::pair<std::uint32_t, std::uint32_t> key{std::min(u, v), std::max(u, v)};
        auto it = crossing.find(key);
        if (it != crossing.end()) return it->second;
        const Point a = work.vertices[key.first], b = work.vertices[key.second];
        const double da = side * (plane - a[axis]), db = side * (plane - b[axis]);
        Point p = a + (da / (da - db)) * (b - a);
        p[axis] = plane;
        const std::uint32_t id = static_cast<std::uint32_t>(work.vertices.size());
        work.vertices.push_back(p);
        crossing.emplace(key, id);
        return id;
      };
      std::vector<Triangle> kept;
      for (const Triangle& t : sheet.triangles) {
        const double d[3] = {inside(t[0]), inside(t[1]), inside(t[2])};
        if (d[0] >= 0 && d[1] >= 0 && d[2] >= 0) {
          if (d[0] > 0 || d[1] > 0 || d[2] > 0) kept.push_back(t);  // all on the plane: it lies in the wall
          continue;
        }
        if (d[0] <= 0 && d[1] <= 0 && d[2] <= 0) continue;
        // The part inside: a convex polygon of the inside corners and the crossings, in the triangle's order.
        std::vector<std::uint32_t> polygon;
        for (int k = 0; k < 3; ++k) {
          const int next = (k + 1) % 3;
          if (d[k] >= 0) polygon.push_back(t[k]);
          if ((d[k] > 0 && d[next] < 0) || (d[k] < 0 && d[next] > 0)) polygon.push_back(cut(t[k], t[next]));
        }
        for (std::size_t k = 1; k + 1 < polygon.size(); ++k) kept.push_back({polygon[0], polygon[k], polygon[k + 1]});
      }
      sheet.triangles = std::move(kept);
    }
    changes[s].area_clipped += before - sheet_area(work, sheet);
  }
  // Interpolation can round a coordinate just past another wall.
  for (Point& p : work.vertices)
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a], box.min[a], box.max[a]);
  if (close_to_wall > 0) snap_borders_to_walls(work, box, close_to_wall);
}

void clip_below_top(Work& work, int top, std::vector<SurfaceChanges>& changes) {
  if (top < 0) return;
  const TriangleSearch topography(work.vertices, work.sheets[static_cast<std::size_t>(top)].triangles);
  const auto above = [&](const Point& p) {
    if (topography.first_hit(p, p + Point{0, 0, 1})) return false;
    return static_cast<bool>(topography.first_hit(p, p - Point{0, 0, 1}));
  };
  for (std::size_t s = 0; s < work.sheets.size(); ++s) {
    if (static_cast<int>(s) == top) continue;
    remove_triangles(work, work.sheets[s], changes[s].area_clipped,
                     [&](std::size_t i) { return above(centroid(work, work.sheets[s].triangles[i])); });
  }
}

void trim(Work& work, double trim_distance, std::vector<SurfaceChanges>& changes) {
  if (trim_distance <= 0) return;
  const std::size_t inputs = work.input_sheets();
  int rounds = 0;
  for (bool removed_any = true; removed_any && rounds < 100; ++rounds) {
    removed_any = false;
    std::vector<Triangle> all;
    std::vector<std::uint32_t> sheet_of, index_in_sheet;
    for (std::uint32_t s = 0; s < work.sheets.size(); ++s)
      for (std::uint32_t i = 0; i < work.sheets[s].triangles.size(); ++i) {
        all.push_back(work.sheets[s].triangles[i]);
        sheet_of.push_back(s);
        index_in_sheet.push_back(i);
      }
    const EdgeMap edges(all);
    DisjointSets pieces(all.size());
    // Per triangle: its free edges and its edges shared with another sheet (contact).
    std::vector<std::vector<std::array<std::uint32_t, 2>>> contact(all.size());
    std::vector<char> has_free(all.size(), 0);
    edges.for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
      const std::size_t n = static_cast<std::size_t>(last - first);
      if (n == 1) {
        has_free[first->triangle] = 1;
        return;
      }
      if (n == 2 && sheet_of[first[0].triangle] == sheet_of[first[1].triangle]) {
        pieces.join(first[0].triangle, first[1].triangle);
        return;
      }
      for (const EdgeUse* u = first; u != last; ++u) contact[u->triangle].push_back({u->lo, u->hi});
    });
    // Gather the pieces of the input sheets.
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> members;
    std::vector<std::uint32_t> order;
    for (std::uint32_t t = 0; t < all.size(); ++t) {
      if (sheet_of[t] >= inputs) continue;
      const std::uint32_t root = pieces.find(t);
      auto [it, added] = members.emplace(root, std::vector<std::uint32_t>{});
      if (added) order.push_back(root);
      it->second.push_back(t);
    }
    std::vector<std::vector<char>> drop(work.sheets.size());
    for (std::size_t s = 0; s < work.sheets.size(); ++s) drop[s].assign(work.sheets[s].triangles.size(), 0);
    for (std::uint32_t root : order) {
      const std::vector<std::uint32_t>& piece = members[root];
      bool free = false;
      std::size_t contacts = 0;
      double contact_length = 0;
      for (std::uint32_t t : piece) {
        free = free || has_free[t];
        for (const auto& e : contact[t])
          contact_length += distance(work.vertices[e[0]], work.vertices[e[1]]), ++contacts;
      }
      SegmentGrid grid(work.vertices, trim_distance, contacts > 0 ? contact_length / static_cast<double>(contacts) : 0);
      for (std::uint32_t t : piece)
        for (const auto& e : contact[t]) grid.add(e[0], e[1]);
      if (!free || contacts == 0) continue;
      // Dangling: every vertex within the trim distance of where it meets the others.
      double reach = 0;
      Point farthest = work.vertices[all[piece.front()][0]];
      for (std::uint32_t t : piece) {
        for (std::uint32_t v : all[t]) {
          const double d = grid.nearest(work.vertices[v]);
          if (d > reach) {
            reach = d;
            farthest = work.vertices[v];
          }
        }
        if (std::isinf(reach)) break;
      }
      if (std::isinf(reach)) continue;
      const std::uint32_t s = sheet_of[piece.front()];
      SurfaceChanges& change = changes[s];
      ++change.pieces_trimmed;
      if (change.pieces_trimmed == 1) change.trim_where = farthest;
      for (std::uint32_t t : piece) drop[s][index_in_sheet[t]] = 1;
      removed_any = true;
    }
    for (std::size_t s = 0; s < inputs; ++s)
      remove_triangles(work, work.sheets[s], changes[s].area_trimmed, [&](std::size_t i) { return drop[s][i] != 0; });
  }
}

}  // namespace geotet::conform
