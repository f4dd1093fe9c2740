// The sizes CGAL's criteria ask for, by CGAL's indices: the plan's sizes per
// subdomain, patch, curve and corner, the grading field from the surface
// mesh, and the functors CGAL calls. Private to the mesher.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "cgal_domain.hpp"
#include "geotet/geometry.hpp"
#include "geotet/progress.hpp"
#include "size_field.hpp"
#include "sizing.hpp"

namespace geotet::detail {

// The sizes by CGAL index (patch ids are CGAL's, after detect_features).
struct SizeTables {
  std::vector<double> cell;            // by subdomain id
  std::vector<double> facet_size;      // by CGAL patch id
  std::vector<double> facet_distance;  // by CGAL patch id
  std::vector<double> curve;           // by curve id
  std::map<int, double> corner;        // by corner id
  double fallback = 1;                 // the smallest size, for indices not in the tables
  // Thinning strata (SizingPlan::thinning): their seeds' field, and the
  // patches, curves and corners where it bounds the sizes.
  std::unique_ptr<SizeField> thinning;
  std::vector<bool> thinning_patch;  // by CGAL patch id
  std::vector<bool> thinning_curve;  // by curve id
  std::set<int> thinning_corner;     // corner ids
  double thinning_distance = 0;      // facet distance per size of the field

  static bool in(const std::vector<bool>& set, int i) {
    return i >= 0 && static_cast<std::size_t>(i) < set.size() && set[i];
  }
  // `size` bounded by the thinning field at p (times `per_size`) where it applies.
  double thinned(double size, const std::vector<bool>& where, int i, const K::Point_3& p, double per_size = 1) const {
    if (!thinning || !in(where, i)) return size;
    return std::min(size, per_size * thinning->at(Point{p.x(), p.y(), p.z()}));
  }

  static double lookup(const std::vector<double>& table, int i, double fallback) {
    return i >= 0 && static_cast<std::size_t>(i) < table.size() && table[i] > 0 ? table[i] : fallback;
  }
};

// With --grade: the cell size follows the surface mesh. The surfaces are
// refined first (cells unbounded); then each surface triangle seeds a size
// field (size_field.hpp) with its mean edge as the circumradius bound, grown
// at `rate` away from it, and the cells are refined within the smaller of
// that and their stratum's size. Today's surface triangles, not the facet
// size asked for: on curved surfaces the facet distance makes them smaller,
// and cells the stratum's size beside them are where the bulk's quality was
// lost (RING A1 with default sizes: three quarters of the tetrahedra had all
// four vertices on surfaces).
struct Grading {
  double rate = 0;
  std::vector<bool> graded;          // by subdomain index: the field applies there
  std::unique_ptr<SizeField> field;  // set between the two refinements
  bool applies(int index) const {
    return field && index >= 0 && static_cast<std::size_t>(index) < graded.size() && graded[index];
  }
};

// Publishes the triangulation's counts for the progress ticker every 1024th
// size query, from the thread that asks: with one thread the mesher's own
// (a triangulation is not to be read from another thread while it grows),
// with several CGAL's workers, through the atomic counts CGAL's own vertex
// limit reads there. No counts: nothing to do (stderr is not a terminal).
struct LiveSampler {
  LiveCounts* counts = nullptr;
  std::function<void(LiveCounts&)> sample;
  void tick() const {
    thread_local unsigned calls = 0;
    if (counts && (++calls & 1023) == 0) sample(*counts);
  }
};

struct CellSize {
  const SizeTables* t;
  const Grading* grading;
  const LiveSampler* live;
  double operator()(const K::Point_3& p, int, const Index& index) const {
    live->tick();
    const double size = SizeTables::lookup(t->cell, index, t->fallback);
    return grading->applies(index) ? std::min(size, grading->field->at(Point{p.x(), p.y(), p.z()})) : size;
  }
};
struct FacetSize {
  const SizeTables* t;
  const LiveSampler* live;
  double operator()(const K::Point_3& p, int, const Index& index) const {
    live->tick();
    return t->thinned(SizeTables::lookup(t->facet_size, index, t->fallback), t->thinning_patch, index, p);
  }
};
struct FacetDistance {
  const SizeTables* t;
  double operator()(const K::Point_3& p, int, const Index& index) const {
    return t->thinned(SizeTables::lookup(t->facet_distance, index, t->fallback), t->thinning_patch, index, p,
                      t->thinning_distance);
  }
};
struct EdgeSize {
  const SizeTables* t;
  double operator()(const K::Point_3& p, int dim, const Index& index) const {
    if (dim < 0) dim = -1 - dim;  // CGAL's marker for special balls
    if (dim == 0) {
      const auto it = t->corner.find(index);
      const double size = it != t->corner.end() ? it->second : t->fallback;
      return t->thinning && t->thinning_corner.count(index)
                 ? std::min(size, t->thinning->at(Point{p.x(), p.y(), p.z()}))
                 : size;
    }
    return t->thinned(SizeTables::lookup(t->curve, index, t->fallback), t->thinning_curve, index, p);
  }
};

// The plan's sizes by CGAL's indices. Curves: the given edge size, or the
// smallest facet size of the patches they border; corners: the smallest size
// of their curves. Marks the thinning strata's patches, their curves and
// corners (the field itself: thinning_field).
inline SizeTables make_size_tables(const Domain& domain, const SizingPlan& plan,
                                   const std::vector<std::size_t>& patch_of_cgal) {
  SizeTables sizes;
  sizes.thinning_distance = plan.thinning_distance_per_size;
  sizes.thinning_patch.assign(patch_of_cgal.size(), false);
  for (std::size_t pid = 0; pid < patch_of_cgal.size(); ++pid)
    sizes.thinning_patch[pid] = patch_of_cgal[pid] != SurfaceIndex::npos &&
                                patch_of_cgal[pid] < plan.patch_thinning.size() &&
                                plan.patch_thinning[patch_of_cgal[pid]];
  sizes.cell = plan.cell_size;
  sizes.fallback = std::numeric_limits<double>::infinity();
  for (double s : plan.cell_size) sizes.fallback = s > 0 ? std::min(sizes.fallback, s) : sizes.fallback;
  sizes.facet_size.assign(patch_of_cgal.size(), 0);
  sizes.facet_distance.assign(patch_of_cgal.size(), 0);
  for (std::size_t pid = 0; pid < patch_of_cgal.size(); ++pid) {
    if (patch_of_cgal[pid] == SurfaceIndex::npos) continue;
    sizes.facet_size[pid] = plan.patch_facet_size[patch_of_cgal[pid]];
    sizes.facet_distance[pid] = plan.patch_facet_distance[patch_of_cgal[pid]];
    sizes.fallback = std::min(sizes.fallback, sizes.facet_size[pid]);
  }
  std::vector<std::tuple<int, std::pair<K::Point_3, Index>, std::pair<K::Point_3, Index>>> curves;
  domain.get_curves(std::back_inserter(curves));
  for (const auto& curve : curves) {
    const int c = std::get<0>(curve);
    if (c < 0) continue;
    if (static_cast<std::size_t>(c) >= sizes.curve.size()) sizes.curve.resize(c + 1, 0);
    double size = std::numeric_limits<double>::infinity();
    if (plan.edge_size) {
      size = *plan.edge_size;
    } else {
      for (int pid : domain.get_incidences(c))
        size = std::min(size, SizeTables::lookup(sizes.facet_size, pid, sizes.fallback));
      if (!std::isfinite(size)) size = sizes.fallback;
    }
    sizes.curve[c] = size;
    if (static_cast<std::size_t>(c) >= sizes.thinning_curve.size()) sizes.thinning_curve.resize(c + 1, false);
    for (int pid : domain.get_incidences(c))
      if (SizeTables::in(sizes.thinning_patch, pid)) sizes.thinning_curve[c] = true;
  }
  std::vector<std::pair<int, K::Point_3>> corners;
  domain.get_corners(std::back_inserter(corners));
  for (const auto& [corner, point] : corners) {
    std::vector<int> incident;
    domain.get_corner_incident_curves(corner, std::back_inserter(incident));
    double size = std::numeric_limits<double>::infinity();
    for (int c : incident) {
      size = std::min(size, SizeTables::lookup(sizes.curve, c, sizes.fallback));
      if (SizeTables::in(sizes.thinning_curve, c)) sizes.thinning_corner.insert(corner);
    }
    sizes.corner[corner] = std::isfinite(size) ? size : sizes.fallback;
  }
  return sizes;
}

// The thinning strata's field over the model's box, in CGAL's coordinates
// (the model's minus `offset`), on a grid no finer than half the floor; null
// when the plan has no seeds.
inline std::unique_ptr<SizeField> thinning_field(const SurfaceComplex& complex, const SizingPlan& plan,
                                                 const Point& offset) {
  if (plan.thinning_seeds.empty() || complex.vertices.empty()) return nullptr;
  Point lo = complex.vertices.front() - offset, hi = lo;
  for (const Point& v : complex.vertices)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a] - offset[a]), hi[a] = std::max(hi[a], v[a] - offset[a]);
  std::vector<SizeField::Seed> seeds;
  seeds.reserve(plan.thinning_seeds.size());
  for (const SizingPlan::SizeSeed& s : plan.thinning_seeds) seeds.push_back({s.point - offset, s.size});
  return std::make_unique<SizeField>(seeds, lo, hi, plan.thinning_rate, std::size_t{1} << 21,
                                     0.5 * plan.thinning_floor);
}

// The size field of the surface mesh in c3t3 (Grading, above).
template <class C3t3>
std::unique_ptr<SizeField> surface_size_field(const C3t3& c3t3, const SizeTables& sizes, double rate) {
  // The circumradius bound per mean edge of the triangle. Measured with
  // default sizes, two threads, at --grade 0.1: a regular tetrahedron's
  // (sqrt(6) / 4 = 0.61) made the cells beside the surfaces finer than their
  // triangles need; 1.0 gave RING A1 radius ratio p5 / median 0.62 / 0.85 in
  // 154k tetrahedra, and uniform cells as small as the triangles 0.66 / 0.87
  // in 194k; 1.2 gave 0.61 / 0.84 in 118k.
  constexpr double kCircumradiusPerEdge = 1.0;
  // The field's grid need not be finer than half the small seeds' sizes
  // (their 5th percentile): on small models the largest grid cost more than
  // the refinement.
  constexpr double kSpacingPerSeedSize = 0.5;
  constexpr double kSeedPercentile = 0.05;
  // A seed is at least this share of its patch's facet size: the triangles
  // that hard places make tiny (curves 0.07 apart on RING A5) grow a ball of
  // tiny cells around them. Measured with default sizes, two threads: RING
  // A5 without a floor 695k tetrahedra at radius ratio p5 / median 0.61 /
  // 0.86 (one size per stratum: 68k), 0.1 310k at 0.57 / 0.85, 0.25 171k at
  // 0.49 / 0.82; RING A1 155k at 0.62 / 0.85, 147k at 0.62 / 0.85, 116k at
  // 0.62 / 0.847.
  constexpr double kSeedFloorPerFacetSize = 0.1;
  std::vector<SizeField::Seed> seeds;
  seeds.reserve(c3t3.number_of_facets_in_complex());
  Point lo{0, 0, 0}, hi{0, 0, 0};
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    std::array<Point, 3> p;
    for (int k = 0; k < 3; ++k) {
      const auto& q = f->first->vertex((f->second + 1 + k) & 3)->point().point();
      p[k] = Point{q.x(), q.y(), q.z()};
    }
    const double edge = (distance(p[0], p[1]) + distance(p[1], p[2]) + distance(p[2], p[0])) / 3;
    const Point centre = (1.0 / 3) * (p[0] + p[1] + p[2]);
    if (seeds.empty()) lo = hi = centre;
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], centre[a]), hi[a] = std::max(hi[a], centre[a]);
    const int patch = static_cast<int>(f->first->surface_patch_index(f->second));
    const double floor = kSeedFloorPerFacetSize * SizeTables::lookup(sizes.facet_size, patch, 0.0);
    seeds.push_back({centre, std::max(kCircumradiusPerEdge * edge, floor)});
  }
  double min_spacing = 0;
  if (!seeds.empty()) {
    std::vector<double> seed_sizes;
    seed_sizes.reserve(seeds.size());
    for (const SizeField::Seed& s : seeds) seed_sizes.push_back(s.size);
    const std::size_t k = static_cast<std::size_t>(kSeedPercentile * static_cast<double>(seed_sizes.size() - 1));
    std::nth_element(seed_sizes.begin(), seed_sizes.begin() + static_cast<std::ptrdiff_t>(k), seed_sizes.end());
    min_spacing = kSpacingPerSeedSize * seed_sizes[k];
  }
  return std::make_unique<SizeField>(seeds, lo, hi, rate, std::size_t{1} << 21, min_spacing);
}

}  // namespace geotet::detail
