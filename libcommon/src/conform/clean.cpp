// The clean step: near-duplicate vertices welded, degenerate and duplicated
// triangles removed. Welding runs over all surfaces at once, so that a gap
// narrower than the snap distance between two surfaces closes as well.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

#include "conform_steps.hpp"
#include "geotet/geometry.hpp"
#include "geotet/topology.hpp"

namespace geotet::conform {

std::size_t Work::input_sheets() const {
  std::size_t n = 0;
  while (n < sheets.size() && sheets[n].wall < 0) ++n;
  return n;
}

double triangle_area(const Work& work, const Triangle& t) {
  return 0.5 * norm(area_normal(work.vertices[t[0]], work.vertices[t[1]], work.vertices[t[2]]));
}

double sheet_area(const Work& work, const Sheet& sheet) {
  double area = 0;
  for (const Triangle& t : sheet.triangles) area += triangle_area(work, t);
  return area;
}

double float32_spacing(const std::vector<Point>& vertices) {
  if (vertices.empty()) return 0;
  double largest = 0;
  for (const Point& p : vertices)
    for (double c : p) {
      if (static_cast<double>(static_cast<float>(c)) != c) return 0;
      largest = std::max(largest, std::abs(c));
    }
  const float f = static_cast<float>(largest);
  return static_cast<double>(std::nextafter(f, std::numeric_limits<float>::infinity()) - f);
}

namespace {

// Clusters of vertices closer than `snap`: each vertex joins the cluster of
// the first earlier vertex within reach (a grid of cells of size snap, so
// only the 27 cells around a vertex are searched). "Earlier" is id order,
// after the vertices lying on a wall plane of `box` (when given), so that a
// cluster keeps a point on the wall.
std::vector<std::uint32_t> snap_targets(const std::vector<Point>& vertices, double snap, const Box* box) {
  std::vector<std::uint32_t> target(vertices.size());
  for (std::uint32_t v = 0; v < vertices.size(); ++v) target[v] = v;
  if (snap <= 0) {  // exactly equal points only
    std::map<Point, std::uint32_t> first;
    for (std::uint32_t v = 0; v < vertices.size(); ++v) target[v] = first.emplace(vertices[v], v).first->second;
    return target;
  }
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>, CellHash> grid;
  const double squared = snap * snap;
  std::vector<std::uint32_t> order(vertices.size());
  for (std::uint32_t v = 0; v < vertices.size(); ++v) order[v] = v;
  if (box) {
    const auto on_walls = [&](std::uint32_t v) {
      int n = 0;
      for (int a = 0; a < 3; ++a) n += vertices[v][a] == box->min[a] || vertices[v][a] == box->max[a];
      return n;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return on_walls(a) > on_walls(b); });
  }
  std::vector<std::uint32_t> rank(vertices.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) rank[order[i]] = i;
  for (std::uint32_t v : order) {
    const Point& p = vertices[v];
    std::array<std::int64_t, 3> cell{};
    for (int a = 0; a < 3; ++a) cell[a] = static_cast<std::int64_t>(std::floor(p[a] / snap));
    std::uint32_t best = v;
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == grid.end()) continue;
          for (std::uint32_t u : it->second) {
            const Point d = vertices[u] - p;
            if (dot(d, d) < squared && rank[u] < rank[best]) best = u;
          }
        }
    target[v] = best;
    if (best == v) grid[cell].push_back(v);  // only cluster representatives are searched
  }
  return target;
}

}  // namespace

void clean(Work& work, double snap, std::vector<SurfaceChanges>& changes, const Box* box, bool record) {
  const std::vector<std::uint32_t> target = snap_targets(work.vertices, snap, box);
  std::vector<SurfaceChanges> unrecorded(record ? 0 : changes.size());
  std::vector<SurfaceChanges>& out = record ? changes : unrecorded;
  for (std::size_t s = 0; s < work.sheets.size(); ++s) {
    Sheet& sheet = work.sheets[s];
    SurfaceChanges& change = out[s];
    std::set<std::uint32_t> snapped;
    std::set<std::array<std::uint32_t, 3>> seen;
    std::vector<Triangle> kept;
    kept.reserve(sheet.triangles.size());
    for (Triangle t : sheet.triangles) {
      for (std::uint32_t& v : t) {
        if (target[v] != v) {
          if (snapped.insert(v).second)
            change.max_snap = std::max(change.max_snap, distance(work.vertices[v], work.vertices[target[v]]));
          v = target[v];
        }
      }
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
          exactly_collinear(work.vertices[t[0]], work.vertices[t[1]], work.vertices[t[2]])) {
        ++change.degenerate_removed;
        continue;
      }
      std::array<std::uint32_t, 3> key = t;
      std::sort(key.begin(), key.end());
      if (!seen.insert(key).second) {
        ++change.duplicates_removed;
        continue;
      }
      kept.push_back(t);
    }
    change.vertices_snapped = snapped.size();
    sheet.triangles = std::move(kept);
  }
  compact(work);
}

void remove_bubbles(Work& work, double max_size, std::vector<SurfaceChanges>& changes) {
  for (std::size_t s = 0; s < work.input_sheets(); ++s) {
    Sheet& sheet = work.sheets[s];
    const EdgeMap edges(sheet.triangles);
    DisjointSets pieces(sheet.triangles.size());
    std::vector<char> open(sheet.triangles.size(), 0);
    edges.for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
      if (last - first == 1) open[first->triangle] = 1;
      for (const EdgeUse* u = first + 1; u < last; ++u) pieces.join(first->triangle, u->triangle);
    });
    std::map<std::uint32_t, Box> extent;
    std::map<std::uint32_t, bool> closed;
    for (std::uint32_t t = 0; t < sheet.triangles.size(); ++t) {
      const std::uint32_t root = pieces.find(t);
      auto [it, added] =
          extent.emplace(root, Box{work.vertices[sheet.triangles[t][0]], work.vertices[sheet.triangles[t][0]]});
      for (std::uint32_t v : sheet.triangles[t])
        for (int a = 0; a < 3; ++a) {
          it->second.min[a] = std::min(it->second.min[a], work.vertices[v][a]);
          it->second.max[a] = std::max(it->second.max[a], work.vertices[v][a]);
        }
      auto [c, first] = closed.emplace(root, true);
      c->second = c->second && !open[t];
    }
    // Mean thickness of a closed piece: twice its volume over its area (a flat
    // bubble of thickness h gives h; a ball of radius r, 2r/3).
    const CoherentWinding winding = coherent_winding(sheet.triangles, edges);
    std::map<std::uint32_t, double> volume, area;
    for (std::uint32_t t = 0; t < sheet.triangles.size(); ++t) {
      const std::uint32_t root = pieces.find(t);
      if (!closed[root]) continue;
      const Triangle& tri = sheet.triangles[t];
      const Point origin = extent[root].min;
      const Point a = work.vertices[tri[0]] - origin, b = work.vertices[tri[1]] - origin,
                  c = work.vertices[tri[2]] - origin;
      const double v = dot(a, cross(b, c)) / 6;
      volume[root] += t < winding.flip.size() && winding.flip[t] ? -v : v;
      area[root] += triangle_area(work, tri);
    }
    const auto bubble = [&](std::uint32_t root) {
      return closed[root] && (extent[root].diagonal() < max_size || 2 * std::abs(volume[root]) < max_size * area[root]);
    };
    std::vector<Triangle> kept;
    for (std::uint32_t t = 0; t < sheet.triangles.size(); ++t) {
      const std::uint32_t root = pieces.find(t);
      if (bubble(root)) {
        changes[s].area_bubbles += triangle_area(work, sheet.triangles[t]);
        continue;
      }
      kept.push_back(sheet.triangles[t]);
    }
    for (const auto& [root, is_closed] : closed)
      if (bubble(root)) {
        ++changes[s].bubbles_removed;
        if (changes[s].bubbles_removed == 1) changes[s].bubble_where = extent[root].min;
      }
    sheet.triangles = std::move(kept);
  }
}

void fill_holes(Work& work, std::size_t max_edges, std::vector<SurfaceChanges>& changes) {
  for (std::size_t s = 0; s < work.input_sheets(); ++s) {
    Sheet& sheet = work.sheets[s];
    const EdgeMap edges(sheet.triangles);
    DisjointSets pieces(sheet.triangles.size());
    std::map<std::uint32_t, std::vector<std::uint32_t>> next;  // border edges as their triangles run them
    std::map<std::uint32_t, std::size_t> border_edges_of_piece;
    std::map<std::uint32_t, std::uint32_t> piece_at;  // border vertex -> a triangle of it
    edges.for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
      if (last - first == 2) pieces.join(first[0].triangle, first[1].triangle);
      if (last - first != 1) return;
      const bool forward = first->forward;
      next[forward ? first->lo : first->hi].push_back(forward ? first->hi : first->lo);
      piece_at[first->lo] = first->triangle;
    });
    edges.for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
      if (last - first == 1) ++border_edges_of_piece[pieces.find(first->triangle)];
    });
    std::set<std::uint32_t> visited;
    for (const auto& [start, outs] : next) {
      if (visited.count(start) || outs.size() != 1) continue;
      std::vector<std::uint32_t> loop{start};
      bool closed = false;
      for (std::uint32_t v = outs.front(); loop.size() <= max_edges;) {
        if (v == start) {
          closed = true;
          break;
        }
        auto it = next.find(v);
        if (it == next.end() || it->second.size() != 1 || visited.count(v)) break;
        loop.push_back(v);
        v = it->second.front();
      }
      for (std::uint32_t v : loop) visited.insert(v);
      if (!closed || loop.size() < 3) continue;
      // A hole has another border around it; a loop that is its piece's only border is an island's outline.
      if (border_edges_of_piece[pieces.find(piece_at.at(loop.front()))] <= loop.size()) continue;
      Point centre{0, 0, 0};
      for (std::uint32_t v : loop) centre = centre + work.vertices[v];
      centre = (1.0 / static_cast<double>(loop.size())) * centre;
      const std::uint32_t c = static_cast<std::uint32_t>(work.vertices.size());
      work.vertices.push_back(centre);
      for (std::size_t k = 0; k < loop.size(); ++k)
        sheet.triangles.push_back({loop[(k + 1) % loop.size()], loop[k], c});
      ++changes[s].holes_filled;
    }
  }
}

void compact(Work& work) {
  std::vector<std::uint32_t> id(work.vertices.size(), std::numeric_limits<std::uint32_t>::max());
  std::vector<Point> vertices;
  for (Sheet& sheet : work.sheets)
    for (Triangle& t : sheet.triangles)
      for (std::uint32_t& v : t) {
        if (id[v] == std::numeric_limits<std::uint32_t>::max()) {
          id[v] = static_cast<std::uint32_t>(vertices.size());
          vertices.push_back(work.vertices[v]);
        }
        v = id[v];
      }
  work.vertices = std::move(vertices);
}

}  // namespace geotet::conform
