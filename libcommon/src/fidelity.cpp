// geo-quality --against: each stratum's volume against what the model's
// surfaces enclose, and the distance of the mesh's surface vertices to the
// model (fidelity_surfaces.cpp measures each surface against its own).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/quality.hpp"
#include "geotet/spatial.hpp"
#include "geotet/topology.hpp"
#include "quality_format.hpp"

namespace geotet {

using namespace quality_format;

bool FidelityReport::ok() const {
  for (const StratumFidelity& s : strata)
    if (!s.failures.empty()) return false;
  for (const SurfaceFidelity& s : surfaces)
    if (!s.failures.empty()) return false;
  return true;
}

namespace {

std::pair<Point, Point> bounding_box(const std::vector<Point>& points) {
  Point lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  for (const Point& p : points)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  return {lo, hi};
}

Point box_centre(const std::vector<Point>& points) {
  if (points.empty()) return {0, 0, 0};
  const auto [lo, hi] = bounding_box(points);
  return 0.5 * (lo + hi);
}

}  // namespace

std::vector<std::pair<int, double>> enclosed_volumes(const SurfaceComplex& model) {
  // Relative to the box centre, so that large coordinates do not cancel.
  const Point o = box_centre(model.vertices);
  std::map<int, double> volume;
  for (const Subdomain& s : model.subdomains) volume[s.id] = 0;
  for (const Surface& surface : model.surfaces)
    for (std::size_t p = 0; p < surface.parts.size(); ++p) {
      const Part& part = surface.parts[p];
      if (!part.sides.known())
        throw Error("surface '" + surface.name + "'",
                    "part " + std::to_string(p + 1) +
                        " has unknown sides; --against needs a labelled complex (every part with FRONT and BACK, as "
                        "geo-label writes it)");
      if (part.sides.front == part.sides.back) continue;  // a fault tip inside one stratum
      double v = 0;
      for (const Triangle& t : part.triangles) {
        const Point a = model.vertices[t[0]] - o, b = model.vertices[t[1]] - o, c = model.vertices[t[2]] - o;
        v += dot(a, cross(b, c)) / 6.0;
      }
      // The normal points away from `back` (outward for it) and into `front`.
      if (part.sides.back > 0) volume[part.sides.back] += v;
      if (part.sides.front > 0) volume[part.sides.front] -= v;
    }
  return {volume.begin(), volume.end()};
}

FidelityReport check_fidelity(const TetMesh& mesh, const SurfaceComplex& model, const FidelityOptions& options) {
  FidelityReport report;
  report.options = options;
  if (model.vertices.empty()) throw Error("--against", "the model has no vertices");
  const auto [lo, hi] = bounding_box(model.vertices);
  const Point o = 0.5 * (lo + hi);
  report.diagonal = distance(lo, hi);
  const double diagonal = report.diagonal > 0 ? report.diagonal : 1.0;

  // Volumes: the model's by the divergence theorem, the mesh's by summing its tetrahedra.
  std::map<int, std::size_t> index;  // subdomain id -> strata index
  auto stratum = [&](int id) -> StratumFidelity& {
    auto [it, inserted] = index.emplace(id, report.strata.size());
    if (inserted) {
      report.strata.emplace_back();
      report.strata.back().id = id;
    }
    return report.strata[it->second];
  };
  std::vector<std::pair<int, double>> enclosed = enclosed_volumes(model);
  for (const auto& [id, v] : enclosed) stratum(id).model_volume = v;
  const std::size_t n = mesh.tetrahedra.size();
  std::vector<std::uint32_t> tet_stratum(n);
  for (std::size_t t = 0; t < n; ++t) {
    const Tetrahedron& tet = mesh.tetrahedra[t];
    for (std::uint32_t v : tet)
      if (v >= mesh.vertices.size()) throw Error("tetrahedron " + std::to_string(t + 1), "refers to a missing vertex");
    StratumFidelity& s = stratum(t < mesh.tetrahedron_refs.size() ? mesh.tetrahedron_refs[t] : 0);
    s.mesh_volume += signed_volume(mesh.vertices[tet[0]] - o, mesh.vertices[tet[1]] - o, mesh.vertices[tet[2]] - o,
                                   mesh.vertices[tet[3]] - o);
    tet_stratum[t] = static_cast<std::uint32_t>(index[s.id]);
  }
  // The strata vector grew in first-seen order; report them by id.
  std::vector<std::uint32_t> renumber(report.strata.size());
  {
    std::vector<StratumFidelity> sorted;
    for (auto& [id, i] : index) {
      renumber[i] = static_cast<std::uint32_t>(sorted.size());
      sorted.push_back(std::move(report.strata[i]));
    }
    report.strata = std::move(sorted);
    for (auto& s : tet_stratum) s = renumber[s];
  }

  // Distances of the mesh's surface vertices to the model's triangles (AABB tree).
  // Around the box centre, so that UTM-sized coordinates keep their digits.
  std::vector<Point> centred(model.vertices.size());
  for (std::size_t v = 0; v < model.vertices.size(); ++v) centred[v] = model.vertices[v] - o;
  std::vector<Triangle> triangles;
  for (const Surface& surface : model.surfaces)
    for (const Part& part : surface.parts)
      triangles.insert(triangles.end(), part.triangles.begin(), part.triangles.end());
  const TriangleSearch search(centred, triangles);  // leaves degenerate triangles out
  std::vector<double> dist(mesh.vertices.size(), kNaN);
  if (mesh.triangles.empty()) {
    report.notes.push_back(
        "the mesh has no triangles, so the distance of its boundary and interface to the model was not measured");
  } else if (search.empty()) {
    report.notes.push_back("the model has no non-degenerate triangles; distances were not measured");
  } else {
    // The surface vertices in first-use order, their distances in parallel
    // (each in its own slot), summed in that order: the same result with
    // any number of threads.
    std::vector<std::uint32_t> surface_vertices;
    std::vector<char> listed(mesh.vertices.size(), 0);
    for (const Triangle& t : mesh.triangles)
      for (std::uint32_t v : t) {
        if (v >= mesh.vertices.size()) throw Error("mesh triangle", "refers to a missing vertex");
        if (!listed[v]) listed[v] = 1, surface_vertices.push_back(v);
      }
    auto measure = [&](std::uint32_t v) {
      dist[v] = std::sqrt(search.closest(mesh.vertices[v] - o).squared_distance) / diagonal;
    };
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, surface_vertices.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) measure(surface_vertices[i]);
                      });
    double sum = 0;
    for (std::uint32_t v : surface_vertices) {
      report.max_distance = std::max(report.max_distance, dist[v]);
      sum += dist[v];
    }
    report.surface_vertices = surface_vertices.size();
    report.mean_distance = report.surface_vertices ? sum / static_cast<double>(report.surface_vertices) : 0.0;
    // Per stratum: the surface vertices its tetrahedra use, each once, summed
    // in vertex order. The tetrahedra of one stratum at a time, each vertex
    // marked with the last stratum that took it.
    const std::size_t strata = report.strata.size();
    const Groups by_stratum(strata, n, [&](std::size_t t, const auto& add) { add(tet_stratum[t]); });
    constexpr auto kNone = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> taken_by(mesh.vertices.size(), kNone), vertices;
    for (std::uint32_t s = 0; s < strata; ++s) {
      vertices.clear();
      for (std::size_t t : by_stratum[s])
        for (std::uint32_t v : mesh.tetrahedra[t])
          if (!std::isnan(dist[v]) && taken_by[v] != s) taken_by[v] = s, vertices.push_back(v);
      std::sort(vertices.begin(), vertices.end());
      StratumFidelity& stratum = report.strata[s];
      double sum = 0;
      for (std::uint32_t v : vertices) {
        stratum.max_distance = std::max(stratum.max_distance, dist[v]);
        sum += dist[v];
      }
      stratum.surface_vertices = vertices.size();
      if (!vertices.empty()) stratum.mean_distance = sum / static_cast<double>(vertices.size());
    }
  }

  if (!mesh.triangles.empty()) report.surfaces = surface_fidelity(mesh, model, o, diagonal, options, report.notes);

  for (StratumFidelity& s : report.strata) {
    const Subdomain* sub = model.find_subdomain(s.id);
    const auto named = mesh.subdomain_names.find(s.id);
    const std::string mesh_name = named == mesh.subdomain_names.end() ? std::string() : named->second;
    s.name = sub && !sub->name.empty() ? sub->name : mesh_name;
    if (sub && !sub->name.empty() && !mesh_name.empty() && sub->name != mesh_name)
      s.failures.push_back("named '" + mesh_name + "' in the mesh but '" + sub->name + "' in the model (mislabelled?)");
    const double err = std::fabs(s.mesh_volume - s.model_volume);
    s.relative_error = s.model_volume != 0 ? err / std::fabs(s.model_volume) : (err == 0 ? 0.0 : kInf);
    if (s.model_volume < 0)
      s.failures.push_back("the model's surfaces enclose a negative volume " + num(s.model_volume, 10) +
                           " for it: the model's FRONT/BACK sides are inconsistent");
    if (!(s.relative_error <= options.max_volume_error)) {
      std::string why;
      if (s.mesh_volume == 0 && n > 0)
        why = " (the stratum is missing from the mesh)";
      else if (s.model_volume == 0)
        why = " (the model has no such stratum)";
      s.failures.push_back("mesh volume " + num(s.mesh_volume, 10) + " against " + num(s.model_volume, 10) +
                           " enclosed by the model's surfaces, relative error " + num(s.relative_error, 4) +
                           " exceeds --max-volume-error " + shortest(options.max_volume_error) + why);
    }
    if (s.max_distance > options.max_distance)
      s.failures.push_back("boundary and interface vertices are up to " + num(s.max_distance, 4) +
                           " of the bounding-box diagonal (" + num(report.diagonal) +
                           ") away from the model's surfaces, more than --max-distance " +
                           shortest(options.max_distance));
  }
  return report;
}

}  // namespace geotet
