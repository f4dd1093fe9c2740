// The sizes geo-mesh gives CGAL: defaults from the bounding box, the user's
// sizes by stratum and surface, and the thickness rule that keeps every
// stratum in the mesh (a stratum thinner than the facet distance disappears
// silently, facts.md): facet distance <= thickness / 5 on every patch bounding it.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <sstream>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/quality.hpp"
#include "message_numbers.hpp"
#include "sizing.hpp"
#include "surface_index.hpp"

namespace geotet {

using detail::format_fixed;
using detail::format_number;

namespace {

constexpr double kCellSizePerDiagonal = 1.0 / 20;   // default cell size
constexpr double kDistancePerFacetSize = 1.0 / 10;  // default facet distance
constexpr double kDistancePerThickness = 1.0 / 5;   // the thickness rule: facet distance,
constexpr double kFacetSizePerThickness = 4;        // and facet size (pinch-outs, lenses)
constexpr double kEdgeFloorPerEdgeSize = 1.0 / 8;   // protecting-ball floor
constexpr double kEdgeFloorPerThickness = 1.0 / 4;
constexpr double kSamplesPerPartSide = 512;
constexpr double kMinimumThicknessPerDiagonal = 1e-5;
// A stratum thins out when its 10th percentile thickness is under this share
// of its median: a lens or pinch-out (the RING models' thin layers and the
// faulted model's are 0.99 to 1.0; testdata's lens 0.19; RING A5's three
// onlapping strata 0.17; A2's most uneven 0.31).
constexpr double kThinningPerMedian = 0.25;
// The thinning field's sizes grow by this much per unit of distance from a
// seed, and a thickness sample stands for about this many tetrahedra per
// vertex its refinement adds (a Delaunay mesh has 5 to 7).
constexpr double kThinningRate = 0.25;
constexpr double kTetrahedraPerVertex = 6;
// thin_pieces: a piece thinner than the facet distance counts when its samples
// are this share of the stratum's boundary (every acute junction has a few).
constexpr double kThinPieceShare = 0.01;

int max_subdomain_id(const SurfaceComplex& complex) {
  int n = 0;
  for (const Subdomain& s : complex.subdomains) n = std::max(n, s.id);
  for (const Surface& s : complex.surfaces)
    for (const Part& p : s.parts) n = std::max({n, p.sides.front, p.sides.back});
  return n;
}

std::string stratum_label(const SurfaceComplex& complex, int id) {
  const Subdomain* s = complex.find_subdomain(id);
  if (s && !s->name.empty()) return "stratum '" + s->name + "' (" + std::to_string(id) + ")";
  return "stratum " + std::to_string(id);
}

// An option's value is a usage error (exit 2) naming it; a size in the input
// (a stratum's SIZE) a rejected input.
void check_size(const std::string& what, double v) {
  if (!(v > 0) || !std::isfinite(v)) {
    if (what.rfind("--", 0) == 0) throw Error(what, "must be a positive number, got " + format_number(v));
    throw RejectedError("", what + " must be a positive number, got " + format_number(v));
  }
}

// A size (or, with `distance`, a facet distance) against the model: not so
// large that it means nothing, not so small that the mesh could never fit in
// --max-vertices (estimated as the bounding box over cubes of that size; a
// facet distance only below a billionth of the diagonal, where CGAL's squared
// distances lose their digits).
constexpr double kLargestSizePerDiagonal = 1e6;
constexpr double kSmallestDistancePerDiagonal = 1e-9;
constexpr double kCubesPerVertexAllowed = 100;
void check_scale(const std::string& what, double v, double diagonal, double box_volume, std::size_t max_vertices,
                 bool distance = false) {
  const std::string model = " (the model's diagonal is " + format_number(diagonal) + ")";
  if (v > kLargestSizePerDiagonal * diagonal)
    throw Error(what, format_number(v) + " is more than a million times the model's size" + model);
  if (distance) {
    if (v < kSmallestDistancePerDiagonal * diagonal)
      throw Error(what, format_number(v) + " is below a billionth of the model's size" + model);
    return;
  }
  const double limit = max_vertices > 0 ? static_cast<double>(max_vertices) : 1e12;
  const double cubes = box_volume / (v * v * v);
  if (box_volume > 0 && !(cubes <= kCubesPerVertexAllowed * limit))
    throw Error(what, format_number(v) + " would make some " + format_number(cubes) +
                          " cells in the model's box, far past --max-vertices " + format_number(limit) + model +
                          ": ask for a larger size");
}

// Stratum id for a key that is a subdomain name or id.
int stratum_for_key(const SurfaceComplex& complex, int max_id, const std::string& key) {
  for (const Subdomain& s : complex.subdomains)
    if (s.name == key) return s.id;
  char* end = nullptr;
  const long id = std::strtol(key.c_str(), &end, 10);
  if (!key.empty() && *end == '\0' && id >= 1 && id <= max_id) return static_cast<int>(id);
  std::string known;
  for (const Subdomain& s : complex.subdomains) known += (known.empty() ? "" : ", ") + s.name;
  throw RejectedError("--cell-size " + key, "no stratum is named '" + key + "'" +
                                                (known.empty() ? "" : "; the strata are " + known) +
                                                " (or give its id, 1 to " + std::to_string(max_id) + ")");
}

void check_surface_keys(const SurfaceComplex& complex, const std::map<std::string, double>& sizes,
                        const std::string& option) {
  for (const auto& [name, size] : sizes) {
    check_size(option + " " + name, size);
    if (complex.find_surface(name) < 0) {
      std::string known;
      for (const Surface& s : complex.surfaces) known += (known.empty() ? "" : ", ") + s.name;
      throw RejectedError(option + " " + name, "no surface is named '" + name + "'; the surfaces are " + known);
    }
  }
}

// Patch index (patch_sources order) by surface and part.
std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> patch_indices(const SurfaceComplex& complex) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> patch_of;
  const std::vector<PatchSource> patches = patch_sources(complex);
  for (std::size_t i = 0; i < patches.size(); ++i) patch_of[{patches[i].surface, patches[i].part}] = i;
  return patch_of;
}

}  // namespace

void check_meshable(const SurfaceComplex& complex) {
  bool any_inside = false;
  for (const Surface& s : complex.surfaces) {
    for (std::size_t p = 0; p < s.parts.size(); ++p) {
      const Part& part = s.parts[p];
      const std::string where = "surface '" + s.name + "'";
      if (!part.sides.known())
        throw RejectedError(where, "part " + std::to_string(p + 1) +
                                       " has no subdomain on one side (FRONT/BACK -1); label the model first "
                                       "(geo-label, or a Model3d with regions)");
      if (part.sides.front == 0 && part.sides.back == 0)
        throw RejectedError(where, "part " + std::to_string(p + 1) +
                                       " has the outside on both sides; remove it or label it (geo-label)");
      any_inside = any_inside || !part.triangles.empty();
      for (std::size_t t = 0; t < part.triangles.size(); ++t) {
        const Triangle& tri = part.triangles[t];
        const std::string line = t < part.source_lines.size() && part.source_lines[t]
                                     ? " (" + s.source + ":" + std::to_string(part.source_lines[t]) + ")"
                                     : "";
        for (std::uint32_t v : tri)
          if (v >= complex.vertices.size())
            throw RejectedError(where, "triangle " + std::to_string(t + 1) + " refers to a missing vertex" + line);
        const Point n = area_normal(complex.vertices[tri[0]], complex.vertices[tri[1]], complex.vertices[tri[2]]);
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] || dot(n, n) == 0)
          throw RejectedError(where, "triangle " + std::to_string(t + 1) + " of part " + std::to_string(p + 1) +
                                         " is degenerate" + line +
                                         "; repair the model (geo-validate shows such "
                                         "triangles)");
      }
    }
  }
  if (!any_inside) throw RejectedError("", "the model has no triangles to mesh");
}

std::vector<PatchSource> patch_sources(const SurfaceComplex& complex) {
  std::vector<PatchSource> patches;
  for (std::uint32_t s = 0; s < complex.surfaces.size(); ++s)
    for (std::uint32_t p = 0; p < complex.surfaces[s].parts.size(); ++p)
      if (!complex.surfaces[s].parts[p].triangles.empty()) patches.push_back({s, p});
  return patches;
}

// About kSamplesPerPartSide per side of every part, spread by area, at
// points of the R2 low-discrepancy sequence (deterministic); the rays are
// shot in parallel (as many threads as TBB is allowed: --threads), each
// into its own slot, so the samples and their order do not depend on it.
std::vector<ThicknessSample> thickness_samples(const SurfaceComplex& complex, const SurfaceIndex& index) {
  const int max_id = max_subdomain_id(complex);
  struct Ray {
    ThicknessSample sample;
    Point direction;
    std::size_t from_triangle;  // SurfaceIndex order
  };
  std::vector<Ray> rays;
  const double g = 1.32471795724474602596;
  const double a1 = 1 / g, a2 = 1 / (g * g);
  std::uint64_t sequence = 0;
  std::size_t base = 0;  // index of the part's first triangle in `index`
  for (std::uint32_t si = 0; si < complex.surfaces.size(); ++si) {
    const Surface& surface = complex.surfaces[si];
    for (std::uint32_t pi = 0; pi < surface.parts.size(); ++pi) {
      const Part& part = surface.parts[pi];
      double area = 0;
      for (const Triangle& t : part.triangles)
        area += norm(area_normal(complex.vertices[t[0]], complex.vertices[t[1]], complex.vertices[t[2]])) / 2;
      if (area > 0) {
        const double per_sample = area / kSamplesPerPartSide;
        for (const int side : {+1, -1}) {
          const int id = side > 0 ? part.sides.front : part.sides.back;
          if (id <= 0 || id > max_id) continue;
          double carry = 0.5;
          for (std::size_t i = 0; i < part.triangles.size(); ++i) {
            const Triangle& t = part.triangles[i];
            const Point &a = complex.vertices[t[0]], &b = complex.vertices[t[1]], &c = complex.vertices[t[2]];
            const Point nrm = area_normal(a, b, c);
            const double len = norm(nrm);
            carry += len / 2 / per_sample;
            const auto count = static_cast<std::size_t>(carry);
            carry -= static_cast<double>(count);
            if (count == 0 || len == 0) continue;
            const Point dir = (side / len) * nrm;
            for (std::size_t k = 0; k < count; ++k, ++sequence) {
              double u = std::fmod(0.5 + a1 * static_cast<double>(sequence), 1.0);
              double v = std::fmod(0.5 + a2 * static_cast<double>(sequence), 1.0);
              if (u + v > 1) u = 1 - u, v = 1 - v;
              const Point q = a + u * (b - a) + v * (c - a);
              rays.push_back({ThicknessSample{id, si, pi, q, 0, per_sample, 0}, dir, base + i});
            }
          }
        }
      }
      base += part.triangles.size();
    }
  }
  std::vector<char> hit(rays.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      if (auto h = index.first_hit(rays[i].sample.from, rays[i].direction, rays[i].from_triangle)) {
        rays[i].sample.distance = h->distance;
        rays[i].sample.hit = h->triangle;
        hit[i] = 1;
      }
  });
  std::vector<ThicknessSample> samples;
  samples.reserve(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i)
    if (hit[i]) samples.push_back(rays[i].sample);
  return samples;
}

std::vector<StratumThickness> measure_thickness(const SurfaceComplex& complex, const SurfaceIndex& index) {
  return measure_thickness(complex, thickness_samples(complex, index));
}

std::vector<StratumThickness> measure_thickness(const SurfaceComplex& complex,
                                                const std::vector<ThicknessSample>& all) {
  const int n = max_subdomain_id(complex);
  struct Sample {
    double distance, weight;
  };
  std::vector<std::vector<Sample>> samples(static_cast<std::size_t>(n) + 1);
  for (const ThicknessSample& t : all) samples[t.stratum].push_back({t.distance, t.weight});
  std::vector<StratumThickness> result(static_cast<std::size_t>(n) + 1);
  for (int id = 1; id <= n; ++id) {
    std::vector<Sample>& s = samples[id];
    StratumThickness& r = result[id];
    r.subdomain = id;
    r.samples = s.size();
    if (s.empty()) continue;
    std::sort(s.begin(), s.end(), [](const Sample& x, const Sample& y) { return x.distance < y.distance; });
    double total = 0;
    for (const Sample& x : s) total += x.weight;
    double sum = 0;
    bool have_percentile = false;
    for (const Sample& x : s) {
      sum += x.weight;
      if (!have_percentile && sum >= kThicknessPercentile * total) r.thickness = x.distance, have_percentile = true;
      if (sum >= 0.5 * total) {
        r.median = x.distance;
        break;
      }
    }
    r.minimum = s.front().distance;
  }
  return result;
}

SizingPlan plan_sizes(const SurfaceComplex& complex, const MeshOptions& options,
                      std::vector<StratumThickness> thickness) {
  SizingPlan plan;
  Point lo = complex.vertices.empty() ? Point{0, 0, 0} : complex.vertices.front(), hi = lo;
  for (const Point& p : complex.vertices)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  plan.diagonal = distance(lo, hi);
  if (!(plan.diagonal > 0)) throw RejectedError("", "the model has no extent (all its vertices coincide)");
  const int n = max_subdomain_id(complex);
  thickness.resize(static_cast<std::size_t>(n) + 1);
  plan.thickness = std::move(thickness);
  {
    double box_volume = 1;
    for (int k = 0; k < 3; ++k) box_volume *= std::max(hi[k] - lo[k], plan.diagonal * 1e-3);
    auto scale = [&](const std::string& what, double v, bool distance = false) {
      check_size(what, v);
      check_scale(what, v, plan.diagonal, box_volume, options.max_vertices, distance);
    };
    if (options.cell_size) scale("--cell-size", *options.cell_size);
    for (const auto& [key, v] : options.stratum_cell_sizes) scale("--cell-size " + key, v);
    if (options.facet_size) scale("--facet-size", *options.facet_size);
    for (const auto& [key, v] : options.surface_facet_sizes) scale("--facet-size " + key, v);
    if (options.facet_distance) scale("--facet-distance", *options.facet_distance, true);
    for (const auto& [key, v] : options.surface_facet_distances) scale("--facet-distance " + key, v, true);
    if (options.edge_size) scale("--edge-size", *options.edge_size);
    if (options.edge_min_size && *options.edge_min_size > 0) scale("--edge-min-size", *options.edge_min_size);
  }

  // Cells: --cell-size S, then the complex's SIZE, then --cell-size NAME=S.
  if (options.cell_size) check_size("--cell-size", *options.cell_size);
  const double default_cell = options.cell_size.value_or(plan.diagonal * kCellSizePerDiagonal);
  plan.cell_size.assign(static_cast<std::size_t>(n) + 1, default_cell);
  std::vector<bool> cell_from_user(static_cast<std::size_t>(n) + 1, options.cell_size.has_value());
  if (!options.cell_size)
    for (const Subdomain& s : complex.subdomains)
      if (s.size && s.id >= 1 && s.id <= n) {
        check_size("SIZE of " + stratum_label(complex, s.id), *s.size);
        plan.cell_size[s.id] = *s.size;
        cell_from_user[s.id] = true;
      }
  for (const auto& [key, size] : options.stratum_cell_sizes) {
    check_size("--cell-size " + key, size);
    const int id = stratum_for_key(complex, n, key);
    plan.cell_size[id] = size;
    cell_from_user[id] = true;
  }
  plan.grade.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int id = 1; id <= n; ++id)
    plan.grade[id] = options.grade.value_or(cell_from_user[id] ? 0 : MeshOptions::kDefaultGrade);

  plan.thinning.assign(static_cast<std::size_t>(n) + 1, false);
  for (int id = 1; id <= n; ++id) {
    const StratumThickness& t = plan.thickness[id];
    plan.thinning[id] = std::isfinite(t.median) && t.median > 0 && t.thickness < kThinningPerMedian * t.median;
  }

  // Surface patches: facet size and distance; then the thickness rule.
  check_surface_keys(complex, options.surface_facet_sizes, "--facet-size");
  check_surface_keys(complex, options.surface_facet_distances, "--facet-distance");
  if (options.facet_size) check_size("--facet-size", *options.facet_size);
  if (options.facet_distance) check_size("--facet-distance", *options.facet_distance);
  // Refinements by (stratum, what, requested by the user).
  struct Refinement {
    double requested = 0;  // the largest value asked for on a patch of the stratum
    double used = 0;
    std::set<std::string> surfaces;
  };
  std::map<std::tuple<int, int, bool>, Refinement> refinements;  // what: 0 facet size, 1 facet distance
  auto limit_by_thickness = [&](double& value, double limit, int stratum, int what, bool user,
                                const std::string& surface) {
    if (value <= limit) return;
    Refinement& r = refinements[{stratum, what, user}];
    r.requested = std::max(r.requested, value);
    r.used = limit;
    r.surfaces.insert(surface);
    value = limit;
  };
  for (const PatchSource& patch : patch_sources(complex)) {
    const Surface& surface = complex.surfaces[patch.surface];
    const SidePair& sides = surface.parts[patch.part].sides;
    double size = std::numeric_limits<double>::infinity();
    bool user_size = false;
    for (int id : {sides.front, sides.back})
      if (id > 0 && plan.cell_size[id] < size) size = plan.cell_size[id], user_size = cell_from_user[id];
    if (options.facet_size) size = *options.facet_size, user_size = true;
    if (auto it = options.surface_facet_sizes.find(surface.name); it != options.surface_facet_sizes.end())
      size = it->second, user_size = true;
    // The thinnest stratum on either side decides (with a floor, so that a
    // degenerate stratum cannot ask CGAL for a zero size); one that thins out
    // has sizes of its own (plan_thinning).
    int thinnest = 0;
    for (int id : {sides.front, sides.back})
      if (id > 0 && !plan.thinning[id] &&
          (thinnest == 0 || plan.thickness[id].thickness < plan.thickness[thinnest].thickness))
        thinnest = id;
    plan.patch_thinning.push_back((sides.front > 0 && plan.thinning[sides.front]) ||
                                  (sides.back > 0 && plan.thinning[sides.back]));
    const bool measured = thinnest > 0 && std::isfinite(plan.thickness[thinnest].thickness);
    const double thickness =
        measured ? std::max(plan.thickness[thinnest].thickness, plan.diagonal * kMinimumThicknessPerDiagonal) : 0;
    if (measured) limit_by_thickness(size, thickness * kFacetSizePerThickness, thinnest, 0, user_size, surface.name);
    bool user_distance = true;
    double dist = size * kDistancePerFacetSize;
    if (auto it = options.surface_facet_distances.find(surface.name); it != options.surface_facet_distances.end())
      dist = it->second;
    else if (options.facet_distance)
      dist = *options.facet_distance;
    else
      user_distance = false;
    if (measured) limit_by_thickness(dist, thickness * kDistancePerThickness, thinnest, 1, user_distance, surface.name);
    plan.patch_facet_size.push_back(size);
    plan.patch_facet_distance.push_back(dist);
  }
  for (const auto& [key, r] : refinements) {
    const auto [id, what, user] = key;
    std::string names;
    for (const std::string& name : r.surfaces) names += (names.empty() ? "'" : ", '") + name + "'";
    const char* quantity = what == 0 ? "facet size" : "facet distance";
    const std::string message = stratum_label(complex, id) + " is " + format_number(plan.thickness[id].thickness) +
                                " thick (" + std::to_string(static_cast<int>(kThicknessPercentile * 100)) +
                                "th percentile; thinnest " + format_number(std::max(0.0, plan.thickness[id].minimum)) +
                                "): " + (user ? "the requested " : "the default ") + quantity + " " +
                                format_number(r.requested) + " cannot resolve it; using " + format_number(r.used) +
                                " (" + (what == 0 ? "four times" : "a fifth of") + " its thickness) on " + names;
    if (user && options.strict_sizes)
      throw RejectedError(stratum_label(complex, id), message + " (refused: --strict-sizes; ask for --" +
                                                          (what == 0 ? "facet-size " : "facet-distance ") +
                                                          format_number(r.used) + " or less on those surfaces)");
    (user ? plan.refined_requested : plan.refined_defaults).push_back(message);
  }

  // Curves: one size, or per curve from its patches (in the CGAL part).
  if (options.edge_size) {
    check_size("--edge-size", *options.edge_size);
    plan.edge_size = options.edge_size;
  }
  if (options.edge_min_size) {
    if (!(*options.edge_min_size >= 0)) check_size("--edge-min-size", *options.edge_min_size);
    plan.edge_min_size = *options.edge_min_size;
  } else {
    double smallest = plan.edge_size.value_or(std::numeric_limits<double>::infinity());
    if (!plan.edge_size)
      for (double s : plan.patch_facet_size) smallest = std::min(smallest, s);
    double floor = smallest * kEdgeFloorPerEdgeSize;
    for (int id = 1; id <= n; ++id)
      if (std::isfinite(plan.thickness[id].thickness))
        floor = std::min(floor, plan.thickness[id].thickness * kEdgeFloorPerThickness);
    plan.edge_min_size = std::isfinite(floor) ? floor : 0;
  }
  plan.expected_vertices = expected_vertex_count(complex, plan);
  return plan;
}

double expected_vertex_count(const SurfaceComplex& complex, const SizingPlan& plan) {
  double cells = 0, facets = 0;
  for (const auto& [id, volume] : enclosed_volumes(complex))
    if (id >= 1 && static_cast<std::size_t>(id) < plan.cell_size.size() && plan.cell_size[id] > 0)
      cells += std::abs(volume) / std::pow(plan.cell_size[id], 3);
  const std::vector<PatchSource> patches = patch_sources(complex);
  for (std::size_t i = 0; i < patches.size() && i < plan.patch_facet_size.size(); ++i) {
    double area = 0;
    for (const Triangle& t : complex.surfaces[patches[i].surface].parts[patches[i].part].triangles)
      area += norm(area_normal(complex.vertices[t[0]], complex.vertices[t[1]], complex.vertices[t[2]])) / 2;
    facets += area / (plan.patch_facet_size[i] * plan.patch_facet_size[i]);
  }
  // One vertex per R^3 and per f^2: CGAL's sizes bound circumradii, so its
  // tetrahedra and triangles come smaller than the regular ones of edge R.
  // The facet distance is not counted: a bound on the input's curvature per
  // triangle (angle of neighbouring normals over their centres' distance)
  // changed the count by under 2 percent on RING A1, A2 and A5 with the
  // default sizes, where the mesh has 4 to 8 times this count; their extra
  // vertices were not traced to their places.
  return cells + facets;
}

std::vector<std::string> thin_pieces(const SurfaceComplex& complex, const SurfaceIndex& index,
                                     const std::vector<ThicknessSample>& samples, const SizingPlan& plan) {
  const int n = max_subdomain_id(complex);
  const auto patch_of = patch_indices(complex);
  struct Thin {
    double distance, weight, facet_distance;
    Point from;
  };
  struct Group {
    std::vector<Thin> thin;
    double thin_area = 0;
  };
  std::map<std::tuple<int, std::uint32_t, std::uint32_t>, Group> groups;  // stratum, two surfaces
  std::vector<double> stratum_area(static_cast<std::size_t>(n) + 1, 0);
  for (const ThicknessSample& t : samples) {
    stratum_area[t.stratum] += t.weight;
    const auto patch = patch_of.find({t.surface, t.part});
    if (patch == patch_of.end()) continue;
    const double facet_distance = plan.patch_facet_distance[patch->second];
    if (t.distance >= facet_distance) continue;  // the mesh can tell the two surfaces apart
    // A thinning stratum's sizes follow its thickness down to a floor (plan_thinning warns below it).
    if (plan.thinning[t.stratum]) continue;
    const std::uint32_t other = index.triangles()[t.hit].surface;
    Group& g = groups[{t.stratum, std::min(t.surface, other), std::max(t.surface, other)}];
    g.thin.push_back({t.distance, t.weight, facet_distance, t.from});
    g.thin_area += t.weight;
  }
  std::vector<std::pair<double, std::string>> found;  // thickness over facet distance, message
  for (auto& [key, g] : groups) {
    const auto& [id, a, b] = key;
    if (g.thin_area < kThinPieceShare * stratum_area[id]) continue;
    std::sort(g.thin.begin(), g.thin.end(),
              [](const Thin& x, const Thin& y) { return std::tie(x.distance, x.from) < std::tie(y.distance, y.from); });
    double sum = 0;
    const Thin* median = &g.thin.front();
    for (const Thin& t : g.thin)
      if ((sum += t.weight) >= g.thin_area / 2) {
        median = &t;
        break;
      }
    const std::string between =
        a == b ? "between two sheets of '" + complex.surfaces[a].name + "'"
               : "between '" + complex.surfaces[a].name + "' and '" + complex.surfaces[b].name + "'";
    found.emplace_back(
        median->distance / median->facet_distance,
        stratum_label(complex, id) + " is only about " + format_number(median->distance) + " thick " + between +
            " over " + format_number(100 * g.thin_area / stratum_area[id]) + " percent of its boundary, near " +
            format_point(median->from) + ": the facet distance " + format_number(median->facet_distance) +
            " there is larger (the whole stratum is thicker, so the thin-layer rule does not apply): the mesh "
            "cannot separate the two surfaces there; --facet-distance " +
            complex.surfaces[b].name + "=" + format_number(median->distance * kDistancePerThickness) +
            " resolves it, at the cost of many more tetrahedra");
  }
  // The thinnest for its facet distance first.
  std::stable_sort(found.begin(), found.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> messages;
  for (auto& f : found) messages.push_back(std::move(f.second));
  return messages;
}

void plan_thinning(const SurfaceComplex& complex, const std::vector<ThicknessSample>& samples,
                   const MeshOptions& options, SizingPlan& plan) {
  const auto patch_of = patch_indices(complex);
  struct Candidate {
    Point at;
    double size, weight, patch_size;
    int stratum;
  };
  std::vector<Candidate> candidates;  // samples whose thickness asks for less than their patch's size
  for (const ThicknessSample& t : samples) {
    if (!plan.thinning[t.stratum]) continue;
    const auto patch = patch_of.find({t.surface, t.part});
    if (patch == patch_of.end()) continue;
    const double patch_size = plan.patch_facet_size[patch->second];
    const double size = kFacetSizePerThickness * std::max(t.distance, plan.diagonal * kMinimumThicknessPerDiagonal);
    if (size < patch_size) candidates.push_back({t.from, size, t.weight, patch_size, t.stratum});
  }
  if (candidates.empty()) return;
  // The surface vertices the seeds add at a floor: one per size squared of
  // the area each stands for, less its patch's (as expected_vertex_count).
  const auto added = [&candidates](double floor) {
    double vertices = 0;
    for (const Candidate& c : candidates) {
      const double s = std::max(c.size, floor);
      if (s < c.patch_size) vertices += c.weight * (1 / (s * s) - 1 / (c.patch_size * c.patch_size));
    }
    return vertices;
  };
  double smallest = candidates.front().size, largest = 0;
  for (const Candidate& c : candidates)
    smallest = std::min(smallest, c.size), largest = std::max(largest, c.patch_size);
  const bool given = options.thin_budget > 0;
  const double budget_tets = given ? static_cast<double>(options.thin_budget)
                                   : std::max(static_cast<double>(MeshOptions::kDefaultThinBudget),
                                              kTetrahedraPerVertex * plan.expected_vertices);
  const double budget = budget_tets / kTetrahedraPerVertex;
  double floor = smallest;
  if (added(smallest) > budget) {
    // added() falls as the floor rises: bisect on its logarithm.
    double lo = std::log(smallest), hi = std::log(largest);
    for (int i = 0; i < 60; ++i) {
      const double mid = (lo + hi) / 2;
      (added(std::exp(mid)) > budget ? lo : hi) = mid;
    }
    floor = std::exp(hi);
  }
  plan.thinning_floor = floor;
  plan.thinning_rate = kThinningRate;
  // The thickness rule's fifth of the thickness. Measured on testdata/raw_pinchout, two threads, the sliver
  // removal off: the lens's volume 0.25 percent short in 240k vertices; at a tenth of the size (two fifths of
  // the thickness) 2.3 percent in 127k; at a quarter (the thickness) 99 percent, the lens gone.
  plan.thinning_distance_per_size = kDistancePerThickness / kFacetSizePerThickness;
  for (const Candidate& c : candidates)
    if (std::max(c.size, floor) < c.patch_size) plan.thinning_seeds.push_back({c.at, std::max(c.size, floor)});
  const double extra = added(floor);
  plan.expected_vertices += extra;

  // The strata, and what the floor leaves unresolved.
  std::map<int, std::pair<double, double>> area;  // by stratum: the candidates' area, of it under the floor
  const Candidate* thinnest = nullptr;
  for (const Candidate& c : candidates) {
    area[c.stratum].first += c.weight;
    if (c.size < floor) {
      area[c.stratum].second += c.weight;
      if (!thinnest || c.size < thinnest->size) thinnest = &c;
    }
  }
  std::string strata;
  for (const auto& [id, a] : area) {
    const StratumThickness& t = plan.thickness[id];
    strata += (strata.empty() ? "" : "; ") + stratum_label(complex, id) + " thins out (" + format_number(t.thickness) +
              " thick at the 10th percentile, median " + format_number(t.median) + ", thinnest " +
              format_number(std::max(0.0, t.minimum)) + ")";
  }
  // The estimate counts the facet sizes' vertices alone: the facet distance
  // in a thin wedge refines far past them (measured on testdata/raw_pinchout,
  // bench_pinchout.sh, the sliver removal off: 7 to 28 times the estimate).
  const std::string sizes = ": the facet sizes of its surfaces follow its thickness, four times it, down to " +
                            format_number(floor) + " (by those sizes alone about " +
                            format_fixed(kTetrahedraPerVertex * extra, 0) +
                            " more tetrahedra; the refinement of thin wedges adds several times that)";
  if (!thinnest) {
    plan.thinning_note = strata + sizes;
    return;
  }
  double unresolved = 0, total = 0;
  for (const auto& [id, a] : area) total += a.first, unresolved += a.second;
  const double needed = kTetrahedraPerVertex * added(smallest);
  plan.thinning_warning = strata + sizes + ", as far as the " + (given ? "" : "default ") + "thin budget of " +
                          format_fixed(budget_tets, 0) + " tetrahedra goes: where thinner than " +
                          format_number(floor / kFacetSizePerThickness) + " (" +
                          format_number(100 * unresolved / total) +
                          " percent of its surfaces there, the thinnest near " + format_point(thinnest->at) +
                          ") the mesh cannot follow it; --thin-budget " +
                          format_fixed(std::ceil(needed / 1000) * 1000, 0) + " resolves it all";
}

}  // namespace geotet
