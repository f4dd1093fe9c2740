// geo-quality --against: each surface of the mesh against its own surface of
// the model, at the triangles' vertices, centroids and edge midpoints.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "geotet/geometry.hpp"
#include "geotet/quality.hpp"
#include "geotet/spatial.hpp"

namespace geotet {

namespace {

std::string relative(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}

// The model surface of a mesh surface id, by name, or -1. Not by number:
// other tools number surfaces their own way (a hand-made mesh may give one
// ref to several surfaces), and a wrong match would fail a good mesh.
int model_surface_of(int id, const TetMesh& mesh, const std::map<std::string, std::uint32_t>& by_name) {
  const auto named = mesh.surface_names.find(id);
  if (named == mesh.surface_names.end()) return -1;
  const auto it = by_name.find(named->second);
  return it != by_name.end() ? static_cast<int>(it->second) : -1;
}

}  // namespace

std::vector<SurfaceFidelity> surface_fidelity(const TetMesh& mesh, const SurfaceComplex& model, const Point& o,
                                              double diagonal, const FidelityOptions& options,
                                              std::vector<std::string>& notes) {
  std::map<std::string, std::uint32_t> by_name;
  for (std::uint32_t s = 0; s < model.surfaces.size(); ++s) by_name.emplace(model.surfaces[s].name, s);
  std::map<int, std::vector<std::uint32_t>> triangles_of;  // by mesh surface id, in file order
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    triangles_of[t < mesh.triangle_refs.size() ? mesh.triangle_refs[t] : 0].push_back(t);

  std::vector<Point> centred(model.vertices.size());
  for (std::size_t v = 0; v < model.vertices.size(); ++v) centred[v] = model.vertices[v] - o;

  std::vector<SurfaceFidelity> result;
  std::string unnamed, unknown;  // the surfaces left out, for one note each
  for (const auto& [id, triangle_list] : triangles_of) {
    const std::vector<std::uint32_t>& list = triangle_list;  // clang 14 cannot capture a structured binding
    const int surface = model_surface_of(id, mesh, by_name);
    if (surface < 0) {
      const auto named = mesh.surface_names.find(id);
      std::string& which = named == mesh.surface_names.end() ? unnamed : unknown;
      which += (which.empty() ? "" : ", ") + std::to_string(id) +
               (named == mesh.surface_names.end() ? std::string() : " '" + named->second + "'");
      continue;
    }
    std::vector<Triangle> own;
    for (const Part& part : model.surfaces[surface].parts)
      own.insert(own.end(), part.triangles.begin(), part.triangles.end());
    const TriangleSearch search(centred, own);  // leaves degenerate triangles out
    if (search.empty()) continue;
    // The distances of the triangles' corners and edge midpoints, each point
    // once (a corner is shared by about six triangles, an edge by two), then
    // of the centroids; each in its own slot: the same sums on any thread count.
    std::vector<std::uint32_t> corners;
    std::vector<std::array<std::uint32_t, 2>> edges;
    for (std::uint32_t t : list)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t u = mesh.triangles[t][k], v = mesh.triangles[t][(k + 1) % 3];
        corners.push_back(u);
        edges.push_back({std::min(u, v), std::max(u, v)});
      }
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    const auto at = [&](std::uint32_t v) { return mesh.vertices[v] - o; };
    // The midpoint as the triangles compute it: 0.5 * (a + b), and a + b == b + a.
    const auto midpoint = [&](const std::array<std::uint32_t, 2>& e) { return 0.5 * (at(e[0]) + at(e[1])); };
    // Corners first; each edge midpoint and centroid then starts its search
    // from its first corner's closest point (RING A5's default mesh: the
    // check's CPU time 3.0 -> 2.5 s with whole triangles, 1.4 -> 1.3 s with
    // the long ones cut).
    std::vector<ClosestTriangle> corner_closest(corners.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, corners.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i)
                          corner_closest[i] = search.closest(at(corners[i]));
                      });
    const auto index_of = [&](std::uint32_t v) {
      return static_cast<std::size_t>(std::lower_bound(corners.begin(), corners.end(), v) - corners.begin());
    };
    const auto distance_from = [&](const Point& p, std::uint32_t near) {
      return std::sqrt(search.closest(p, corner_closest[index_of(near)]).squared_distance) / diagonal;
    };
    std::vector<double> corner_distance(corners.size()), edge_distance(edges.size()), centroid(list.size());
    for (std::size_t i = 0; i < corners.size(); ++i)
      corner_distance[i] = std::sqrt(corner_closest[i].squared_distance) / diagonal;
    const std::size_t points = edges.size() + list.size();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points, 256), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        if (i < edges.size()) {
          edge_distance[i] = distance_from(midpoint(edges[i]), edges[i][0]);
        } else {
          const Triangle& t = mesh.triangles[list[i - edges.size()]];
          centroid[i - edges.size()] = distance_from((1.0 / 3) * (at(t[0]) + at(t[1]) + at(t[2])), t[0]);
        }
      }
    });
    const auto corner_of = [&](std::uint32_t v) { return corner_distance[index_of(v)]; };
    const auto edge_of = [&](std::uint32_t u, std::uint32_t v) {
      const std::array<std::uint32_t, 2> e{std::min(u, v), std::max(u, v)};
      return edge_distance[static_cast<std::size_t>(std::lower_bound(edges.begin(), edges.end(), e) - edges.begin())];
    };
    // Each triangle's worst point: the first of its corners, centroid and
    // edge midpoints (in that order) at the largest distance.
    std::vector<std::pair<double, Point>> worst(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Triangle& t = mesh.triangles[list[i]];
      const Point a = at(t[0]), b = at(t[1]), c = at(t[2]);
      const std::array<std::pair<double, Point>, 7> measured{{{corner_of(t[0]), a},
                                                              {corner_of(t[1]), b},
                                                              {corner_of(t[2]), c},
                                                              {centroid[i], (1.0 / 3) * (a + b + c)},
                                                              {edge_of(t[0], t[1]), 0.5 * (a + b)},
                                                              {edge_of(t[1], t[2]), 0.5 * (b + c)},
                                                              {edge_of(t[2], t[0]), 0.5 * (c + a)}}};
      worst[i] = {-1, a};
      for (const auto& [d, p] : measured)
        if (d > worst[i].first) worst[i] = {d, p};
    }
    SurfaceFidelity f;
    f.id = id;
    f.name = model.surfaces[surface].name;
    f.triangles = list.size();
    f.worst = worst[0].second + o;  // where all are on the surface: the first triangle's
    double sum = 0;
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (worst[i].first > f.max_distance) f.max_distance = worst[i].first, f.worst = worst[i].second + o;
      sum += centroid[i];
    }
    f.mean_distance = sum / static_cast<double>(list.size());
    if (options.max_surface_distance >= 0 && f.max_distance > options.max_surface_distance)
      f.failures.push_back("its triangles are up to " + relative(f.max_distance) + " of the bounding-box diagonal (" +
                           relative(f.max_distance * diagonal) + ") away from the model's surface, at " +
                           format_point(f.worst) + ", more than --max-surface-distance " +
                           relative(options.max_surface_distance) +
                           ": the mesh does not follow the surface there (a wedge or pinch-out the mesh does not "
                           "resolve? a smaller --facet-distance there)");
    result.push_back(std::move(f));
  }
  const char* left_out = ": their triangles were measured by their vertices only, against any surface";
  if (!unnamed.empty()) notes.push_back("surfaces of the mesh without a name (" + unnamed + ")" + left_out);
  if (!unknown.empty()) notes.push_back("surfaces of the mesh the model does not have (" + unknown + ")" + left_out);
  return result;
}

}  // namespace geotet
