// Sliver removal: edge removal and 2-3 flips inside a stratum, then vertex
// smoothing within each vertex's freedom, then edge contraction of a vertex
// inside a stratum, then an edge split at a new vertex inside a stratum
// (improve.hpp says what is kept).
#include "geotet/improve.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "flat_map.hpp"
#include "geotet/geometry.hpp"
#include "geotet/stopwatch.hpp"
#include "geotet/topology.hpp"
#include "surface_index.hpp"

namespace geotet {

namespace {

constexpr double kRadiansToDegrees = 57.29577951308232;
// A move or flip must raise the worst angle it touches by this much (degrees),
// so that the passes end.
constexpr double kMinGain = 1e-3;
// Cosine tolerance below which two surface normals or curve directions count
// as parallel: the surface is flat (or the curve straight) there.
constexpr double kFlatTolerance = 1e-9;
constexpr int kSmoothingIterations = 8;
constexpr std::size_t kMaxRing = 7;  // edge removal: the most tetrahedra around an edge
constexpr double kMaxProjection = 0.25;
// A tetrahedron on a surface counts as flat when its height over its surface
// faces is at most this times its longest edge.
constexpr double kFlatHeight = 1e-6;
constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
// The bulk's flips compare radius ratios scaled to the size of angles in
// degrees, so that kMinGain means as much.
constexpr double kBulkScale = 100;
// Radius ratio above which a tetrahedron has no dihedral angle past the
// sliver targets (checked only below it).
constexpr double kShapeCheckedBelow = 0.5;
// The bulk smoothing leaves a vertex whose tetrahedra all have a radius ratio
// above this, and lets a move lower its star's worst radius ratio down to
// kBulkFloor when the star's mean rises (the sliver removal that follows
// guards the angles). Requiring the worst never to fall held the median
// back: on RING A1 at cell size 350, two threads, 0.7 and no fall allowed
// gave a median of 0.826 in 2 sweeps; 0.9 and 0.3 give 0.850 in 3 sweeps,
// p5 0.60 either way, for 0.3 s more.
constexpr double kBulkSettled = 0.9;
constexpr double kBulkFloor = 0.3;
// Before each sweep, flips on the tetrahedra with a smaller radius ratio
// (measured on RING A1 and the faulted model at 1/50 of the diagonal, two
// sweeps: 0.5 gave p5 0.541 and 0.554, 0.7 0.548 and 0.577; 0.8 little more
// for a third more time). 0.7 before the last two sweeps, 0.6 before the
// others: with default sizes, RING A1 on one thread had a median of 0.851
// with 0.6 throughout (bulk flips 0.47 s), 0.854 with 0.7 throughout
// (1.05 s: many more tetrahedra tried), 0.855 with this (0.72 s; these
// times before remove_edge's floor); layercake on two threads 0.845 to
// 0.851 in 5 runs with 0.6, 0.853 to 0.858 in 4 with this and the flips'
// sliver guard (keeps_sliver_targets). (0.7 had broken the invariance
// under a shift to UTM coordinates while the improvement ran in model
// coordinates, whose rounding decided a flip: it now runs in CGAL's frame,
// ImproveOptions::origin.)
constexpr double kBulkFlipBelow = 0.6;
constexpr double kBulkFlipBelowLastTwo = 0.7;
// Edge splits add vertices: at most this share of the mesh's vertices (and at
// least kMinSplits), a guard against a region that keeps asking for more
// (measured: 16 splits on the faulted model's 17k vertices, 39 on hardcorner's 3k).
constexpr double kMaxSplitShare = 0.02;
constexpr std::size_t kMinSplits = 64;

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

struct FaceKey {
  std::array<std::uint32_t, 3> v;
  FaceKey(std::uint32_t a, std::uint32_t b, std::uint32_t c) : v{a, b, c} { std::sort(v.begin(), v.end()); }
  bool operator==(const FaceKey& o) const { return v[0] == o.v[0] && v[1] == o.v[1] && v[2] == o.v[2]; }
  bool operator!=(const FaceKey& o) const { return !(*this == o); }
};
struct FaceHash {
  std::uint64_t operator()(const FaceKey& f) const {
    return detail::mix64((static_cast<std::uint64_t>(f.v[0]) << 32 | f.v[1]) ^ detail::mix64(f.v[2]));
  }
};
struct EdgeHash {
  std::uint64_t operator()(std::uint64_t key) const { return detail::mix64(key); }
};
// Keys no edge or face has (vertex ids are below the largest uint32).
constexpr std::uint64_t kNoEdge = ~std::uint64_t{0};
const FaceKey kNoFace{~0u, ~0u, ~0u};
using EdgeSet = detail::FlatMap<std::uint64_t, char, EdgeHash>;

// How a vertex may move.
enum class Freedom : std::uint8_t {
  free,    // inside one stratum
  plane,   // on a flat piece of one surface: within the plane `axis` is normal to
  curved,  // on a curved piece of one surface: in its tangent plane, then back onto the input surface
  line,    // on a straight feature curve: along `axis`
  fixed,
};

Point unit(const Point& p) {
  const double n = norm(p);
  return n > 0 ? (1.0 / n) * p : Point{0, 0, 0};
}

bool parallel(const Point& a, const Point& b) {
  const double na = norm(a), nb = norm(b);
  return na > 0 && nb > 0 && norm(cross(a, b)) <= kFlatTolerance * na * nb;
}

// The elements (edges, triangles) at each vertex, in element order.
template <class Element>
Groups by_vertex(std::size_t vertices, const std::vector<Element>& elements) {
  return Groups(vertices, elements.size(), [&](std::size_t i, const auto& add) {
    for (std::uint32_t v : elements[i]) add(v);
  });
}

class Improver {
 public:
  Improver(TetMesh& mesh, const SurfaceIndex* surfaces, const ImproveOptions& options)
      : setup_(),
        mesh_(mesh),
        points_(
            std::move(mesh.vertices)),  // moved, not copied (0.01-0.02 s at 250k tetrahedra); write_back returns them
        surfaces_(surfaces),
        options_(options),
        max_angle_scale_(options.target_angle / (180 - options.max_angle)) {
    tets_ = std::move(mesh.tetrahedra);
    refs_ = std::move(mesh.tetrahedron_refs);
    alive_.assign(tets_.size(), 1);
    quality_.assign(tets_.size(), kUnknown);
    removed_.assign(points_.size(), 0);
    // Each list allocated once, at its final size.
    std::vector<std::uint32_t> count(points_.size(), 0);
    for (const Tetrahedron& k : tets_)
      for (std::uint32_t v : k) ++count[v];
    incident_.resize(points_.size());
    for (std::size_t v = 0; v < points_.size(); ++v) incident_[v].reserve(count[v]);
    for (std::uint32_t t = 0; t < tets_.size(); ++t)
      for (std::uint32_t v : tets_[t]) incident_[v].push_back(t);
    classify_vertices();
  }

  ImproveReport run() {
    ImproveReport report;
    report.setup_seconds = setup_.seconds();
    const auto before = worst(&report.slivers_before);
    report.min_dihedral_before = before[0], report.max_dihedral_before = before[1];
    if (options_.smoothing_sweeps > 0) improve_bulk(report);
    const std::size_t max_splits =
        std::max(kMinSplits, static_cast<std::size_t>(kMaxSplitShare * static_cast<double>(points_.size())));
    const Stopwatch slivers_watch;
    for (int pass = 0; pass < options_.max_passes; ++pass) {
      const std::vector<double> q_all = qualities();
      std::vector<std::pair<double, std::uint32_t>> slivers;
      for (std::uint32_t t = 0; t < tets_.size(); ++t)
        if (alive_[t] && q_all[t] < options_.target_angle) slivers.emplace_back(q_all[t], t);
      if (slivers.empty()) break;
      std::sort(slivers.begin(), slivers.end());
      ++report.passes;
      std::size_t changes = 0;
      for (std::size_t i = 0; i < slivers.size(); ++i) {
        const std::uint32_t t = slivers[i].second;
        check_stop();
        publish("sliver pass", i, slivers.size());
        if (!alive_[t] || quality(t) >= options_.target_angle) continue;
        if (try_edge_removals(t)) {
          ++report.edge_removals, ++changes;
          continue;
        }
        if (try_face_flips(t)) {
          ++report.face_flips, ++changes;
          continue;
        }
        // Last of the flips, as it changes a surface's triangles (in its plane).
        if (try_edge_removals(t, true)) {
          ++report.edge_removals, ++changes;
          continue;
        }
        const Tetrahedron tet = tets_[t];
        bool moved = false;
        for (std::uint32_t v : tet)
          if (smooth(v)) ++report.vertex_moves, ++changes, moved = true;
        // Two free vertices can hold each other in a sliver that no move of
        // one alone improves: contract an edge of it instead.
        if (moved || !alive_[t] || quality(t) >= options_.target_angle) continue;
        if (try_contractions(t)) {
          ++report.edge_contractions, ++changes;
          continue;
        }
        // What is left mostly leans on two fixed vertices of a feature curve:
        // a new vertex inside the stratum, placed by smoothing, splits it.
        if (report.edge_splits < max_splits && try_edge_splits(t)) ++report.edge_splits, ++changes;
      }
      if (changes == 0) break;
    }
    report.sliver_seconds = slivers_watch.seconds();
    const auto after = worst(&report.slivers_after);
    report.min_dihedral_after = after[0], report.max_dihedral_after = after[1];
    report.flat_on_surfaces = surface_diagonals_;
    write_back();
    return report;
  }

 private:
  // What the sliver removal maximises: the smallest dihedral angle, or the
  // largest one's distance from 180 scaled so that max_angle counts as
  // target_angle, when that is smaller (a 177-degree angle makes as poor a
  // zone as a 3-degree one, and the minimum alone let the removal make
  // them); negative when the tetrahedron is inverted or flat.
  double shape_from(const std::array<double, 2>& extremes) const {
    return extremes[0] < 0 ? extremes[0] : std::min(extremes[0], max_angle_scale_ * (180 - extremes[1]));
  }
  double shape_angle(const Point& p0, const Point& p1, const Point& p2, const Point& p3) const {
    if (bulk_mode_) return kBulkScale * tet_radius_ratio(p0, p1, p2, p3);
    return shape_from(dihedral_extremes(p0, p1, p2, p3));
  }
  // A tetrahedron's shape angle (above), remembered until one of its
  // vertices moves (each pass rescans every tetrahedron, and few change).
  double quality(std::uint32_t t) const {
    double& q = quality_[t];
    if (std::isnan(q)) {
      const Tetrahedron& k = tets_[t];
      q = shape_angle(points_[k[0]], points_[k[1]], points_[k[2]], points_[k[3]]);
    }
    return q;
  }
  void move(std::uint32_t v, const Point& p) {
    points_[v] = p;
    for (std::uint32_t t : incident_[v]) quality_[t] = kUnknown;
  }

  // Every live tetrahedron's quality into the cache, in parallel (each into
  // its own slot: the same values with any number of threads).
  void cache_qualities() const {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tets_.size(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t t = r.begin(); t != r.end(); ++t)
                          if (alive_[t]) quality(static_cast<std::uint32_t>(t));
                      });
  }

  // Every live tetrahedron's quality (180 for the dead), computed in parallel
  // (each into its own slot: the same values with any number of threads).
  std::vector<double> qualities() const {
    std::vector<double> q(tets_.size(), 180);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tets_.size(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t t = r.begin(); t != r.end(); ++t)
                          if (alive_[t]) q[t] = quality(static_cast<std::uint32_t>(t));
                      });
    return q;
  }

  // Counts the tetrahedra past the target into *below_target and returns
  // the smallest and largest dihedral angle of the mesh; fills the cache of
  // qualities on the way (one computation of the angles serves both).
  std::array<double, 2> worst(std::size_t* below_target) const {
    struct Tally {
      double smallest = 180, largest = 0;
      std::size_t below = 0;
    };
    const Tally all = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, tets_.size(), 4096), Tally{},
        [&](const tbb::blocked_range<std::size_t>& r, Tally tally) {
          for (std::size_t t = r.begin(); t != r.end(); ++t) {
            if (!alive_[t]) continue;
            const Tetrahedron& k = tets_[t];
            const auto x = dihedral_extremes(points_[k[0]], points_[k[1]], points_[k[2]], points_[k[3]]);
            const double q = shape_from(x);
            quality_[t] = q;  // its own slot: the same values with any number of threads
            tally.smallest = std::min(tally.smallest, x[0]);
            tally.largest = std::max(tally.largest, x[1]);
            tally.below += q < options_.target_angle;
          }
          return tally;
        },
        [](const Tally& a, const Tally& b) {
          return Tally{std::min(a.smallest, b.smallest), std::max(a.largest, b.largest), a.below + b.below};
        });
    *below_target = all.below;
    return {all.smallest, all.largest};
  }

  void classify_vertices() {
    const std::size_t n = points_.size();
    freedom_.assign(n, Freedom::free);
    axis_.assign(n, Point{0, 0, 0});
    surface_.assign(n, 0);
    part_.assign(n, 0);
    on_triangle_.assign(n, 0);
    // Faces of the mesh that are on a surface, or on its boundary or an
    // interface without a surface triangle (kept fixed, to be safe).
    surface_faces_.reserve(mesh_.triangles.size());
    surface_edges_.reserve(3 * mesh_.triangles.size() / 2 + mesh_.edges.size());
    curve_edges_.reserve(mesh_.edges.size());
    for (const Triangle& t : mesh_.triangles) {
      surface_faces_.insert(FaceKey(t[0], t[1], t[2]), static_cast<std::size_t>(&t - mesh_.triangles.data()));
      for (int i = 0; i < 3; ++i) surface_edges_.insert(edge_key(t[i], t[(i + 1) % 3]), 1);
    }
    // Each face is counted at its smallest vertex, among that vertex's
    // tetrahedra (a hash map of all faces took 0.6 s at 250k tetrahedra).
    struct FaceUse {
      std::uint32_t b, c;  // the face's other two vertices, b < c
      int ref;
      bool operator<(const FaceUse& o) const { return b != o.b ? b < o.b : c != o.c ? c < o.c : ref < o.ref; }
    };
    // In parallel: each thread lists the vertices to fix (the same set with
    // any number of threads).
    tbb::enumerable_thread_specific<std::vector<FaceUse>> uses_of;
    tbb::enumerable_thread_specific<std::vector<std::uint32_t>> to_fix;
    for_each_vertex(n, [&](std::uint32_t a) {
      std::vector<FaceUse>& uses = uses_of.local();
      std::vector<std::uint32_t>& fix = to_fix.local();
      uses.clear();
      for (std::uint32_t t : incident_[a]) {
        const Tetrahedron& k = tets_[t];
        for (int i = 0; i < 4; ++i) {
          std::uint32_t b = k[(i + 1) & 3], c = k[(i + 2) & 3], d = k[(i + 3) & 3];
          if (b != a && c != a && d != a) continue;  // the face opposite a
          if (b == a)
            b = d;
          else if (c == a)
            c = d;
          if (b > c) std::swap(b, c);
          if (b > a) uses.push_back({b, c, refs_[t]});
        }
      }
      std::sort(uses.begin(), uses.end());
      for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i + 1;
        while (j < uses.size() && uses[j].b == uses[i].b && uses[j].c == uses[i].c) ++j;
        // Used once (the mesh's boundary) or by two strata (an interface): it must be a surface triangle.
        const bool bounding = j - i == 1 || uses[i].ref != uses[j - 1].ref;
        if (bounding && !surface_faces_.contains(FaceKey(a, uses[i].b, uses[i].c)))
          fix.insert(fix.end(), {a, uses[i].b, uses[i].c});
        i = j;
      }
    });
    to_fix.combine_each([&](const std::vector<std::uint32_t>& fix) {
      for (std::uint32_t v : fix) freedom_[v] = Freedom::fixed;
    });

    // Curves first: a vertex on a curve moves only along a straight one.
    for (const Edge& edge : mesh_.edges) {
      surface_edges_.insert(edge_key(edge[0], edge[1]), 1);
      curve_edges_.insert(edge_key(edge[0], edge[1]), 1);
    }
    const Groups curve_edges = by_vertex(n, mesh_.edges);
    const Groups triangles_at = by_vertex(n, mesh_.triangles);
    // Each vertex on its own, in parallel (on curved surfaces a closest-point query each).
    for_each_vertex(n, [&](std::uint32_t v) {
      if (freedom_[v] == Freedom::fixed) return;
      const auto& ce = curve_edges[v];
      if (!ce.empty()) {
        freedom_[v] = Freedom::fixed;
        if (ce.size() == 2 && mesh_.edge_refs[ce[0]] == mesh_.edge_refs[ce[1]]) {
          const Edge& e0 = mesh_.edges[ce[0]];
          const Edge& e1 = mesh_.edges[ce[1]];
          const Point d0 = points_[e0[0] == v ? e0[1] : e0[0]] - points_[v];
          const Point d1 = points_[e1[0] == v ? e1[1] : e1[0]] - points_[v];
          if (parallel(d0, d1) && dot(d0, d1) < 0) freedom_[v] = Freedom::line, axis_[v] = unit(d0);
        }
        return;
      }
      const auto& tt = triangles_at[v];
      if (tt.empty()) return;  // free, unless on an unlabelled boundary face (fixed above)
      const int ref = mesh_.triangle_refs[tt.front()];
      bool one_surface = true, flat = true;
      Point normal{0, 0, 0};
      const Triangle& first = mesh_.triangles[tt.front()];
      const Point n0 = area_normal(points_[first[0]], points_[first[1]], points_[first[2]]);
      for (std::size_t t : tt) {
        const Triangle& tri = mesh_.triangles[t];
        one_surface = one_surface && mesh_.triangle_refs[t] == ref;
        Point nt = area_normal(points_[tri[0]], points_[tri[1]], points_[tri[2]]);
        if (dot(nt, n0) < 0) nt = -1.0 * nt;  // the triangles of one surface may face either way
        flat = flat && parallel(nt, n0);
        normal = normal + nt;
      }
      if (!one_surface) {
        freedom_[v] = Freedom::fixed;
      } else if (flat) {
        freedom_[v] = Freedom::plane, axis_[v] = unit(n0);
      } else if (surfaces_) {
        // It stays on the part of the input surface it is on now.
        const std::size_t near = surfaces_->closest(points_[v] + options_.origin).triangle;
        const TriangleRef& on = surfaces_->triangles()[near];
        if (static_cast<int>(on.surface) + 1 == ref) {
          freedom_[v] = Freedom::curved, axis_[v] = unit(normal);
          surface_[v] = ref, part_[v] = on.part;
          on_triangle_[v] = static_cast<std::uint32_t>(near);
        } else {
          freedom_[v] = Freedom::fixed;
        }
      } else {
        freedom_[v] = Freedom::fixed;
      }
    });
  }

  // f(v) for every vertex v < n, in parallel: f may write only v's own
  // slots and thread-local lists.
  template <class F>
  static void for_each_vertex(std::size_t n, const F& f) {
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, static_cast<std::uint32_t>(n), 512),
                      [&](const tbb::blocked_range<std::uint32_t>& range) {
                        for (std::uint32_t v = range.begin(); v != range.end(); ++v) f(v);
                      });
  }

  // The quality of the star of v with v at p: its worst tetrahedron's angle
  // (negative when one is inverted).
  double star_quality(std::uint32_t v, const Point& p, std::uint32_t* worst_tet = nullptr) const {
    double w = 180;
    for (std::uint32_t t : incident_[v]) {
      std::array<Point, 4> q;
      for (int i = 0; i < 4; ++i) q[i] = tets_[t][i] == v ? p : points_[tets_[t][i]];
      const double a = shape_angle(q[0], q[1], q[2], q[3]);
      if (a < w) {
        w = a;
        if (worst_tet) *worst_tet = t;
      }
      if (w < 0) break;
    }
    return w;
  }

  double tet_quality_with(std::uint32_t t, std::uint32_t v, const Point& p) const {
    std::array<Point, 4> q;
    for (int i = 0; i < 4; ++i) q[i] = tets_[t][i] == v ? p : points_[tets_[t][i]];
    return shape_angle(q[0], q[1], q[2], q[3]);
  }

  // The direction restricted to v's freedom; zero when what is left is
  // rounding (a gradient along a plane's normal would otherwise become a
  // unit step off the plane).
  Point constrain(std::uint32_t v, const Point& d) const {
    Point r{0, 0, 0};
    switch (freedom_[v]) {
      case Freedom::free: r = d; break;
      case Freedom::plane:
      case Freedom::curved: r = d - dot(d, axis_[v]) * axis_[v]; break;
      case Freedom::line: r = dot(d, axis_[v]) * axis_[v]; break;
      case Freedom::fixed: break;
    }
    return norm(r) > kFlatTolerance * norm(d) ? r : Point{0, 0, 0};
  }

  // A candidate position for v, brought back onto its surface where curved;
  // nothing when it lands on another surface.
  // A projection farther than kMaxProjection of the step is a jump to another
  // sheet of the surface, not the surface's curvature.
  bool place(std::uint32_t v, Point& p) const {
    if (freedom_[v] != Freedom::curved) return true;
    // First onto the input triangle the vertex was last placed on: where the
    // point lands inside it, that is the surface there (a closest-point query
    // of the whole surface took a quarter of RING A5's run, most of it here).
    {
      const std::array<Point, 3> t = surfaces_->corners(on_triangle_[v]);
      const Point& o = options_.origin;
      const ClosestPoint c = closest_point_on_triangle(p, t[0] - o, t[1] - o, t[2] - o);
      if (c.feature == ClosestFeature::face) {
        if (std::sqrt(c.squared_distance) > kMaxProjection * distance(p, points_[v])) return false;
        p = c.point;
        return true;
      }
    }
    const SurfaceIndex::Hit hit = surfaces_->closest(p + options_.origin);
    const TriangleRef& on = surfaces_->triangles()[hit.triangle];
    if (static_cast<int>(on.surface) + 1 != surface_[v] || on.part != part_[v]) return false;
    if (hit.distance > kMaxProjection * distance(p, points_[v])) return false;
    p = hit.point - options_.origin;
    on_triangle_[v] = static_cast<std::uint32_t>(hit.triangle);  // v's own slot: safe from v's task
    return true;
  }

  // Whether every surface triangle at v keeps its facing with v moved to p.
  // A surface vertex that leaves the polygon of its neighbours on the
  // surface, or a curve vertex that passes a neighbour on its curve, flips a
  // triangle there; the tetrahedra alone do not always see it: in a wedge a
  // fraction of a unit thin (a horizon meeting a wall at 1.8 degrees, soak
  // seed 7) a vertex on their straight curve slid 360 along it, out of the
  // box, with every tetrahedron still positive.
  // And v stays within the bounding box of its neighbours: in a star of
  // needles (the same wedge, two threads) every triangle kept its facing
  // while a curve vertex walked 800 along its line, one move at a time.
  bool keeps_surface(std::uint32_t v, const Point& p) const {
    if (freedom_[v] == Freedom::free || freedom_[v] == Freedom::fixed) return true;
    Point lo = p, hi = p;
    bool first = true;
    for (std::uint32_t t : incident_[v])
      for (std::uint32_t u : tets_[t])
        if (u != v) {
          for (int c = 0; c < 3; ++c) {
            lo[c] = first ? points_[u][c] : std::min(lo[c], points_[u][c]);
            hi[c] = first ? points_[u][c] : std::max(hi[c], points_[u][c]);
          }
          first = false;
        }
    for (int c = 0; c < 3; ++c)
      if (p[c] < lo[c] || p[c] > hi[c]) return false;
    for (std::uint32_t t : incident_[v]) {
      const Tetrahedron& k = tets_[t];
      for (int i = 0; i < 4; ++i) {
        if (k[i] == v) continue;  // the face opposite k[i] must hold v
        std::array<std::uint32_t, 3> face{};
        for (int j = 0, n = 0; j < 4; ++j)
          if (j != i) face[n++] = k[j];
        const std::size_t* index = surface_faces_.find(FaceKey(face[0], face[1], face[2]));
        if (!index) continue;
        const Triangle& tri = mesh_.triangles[*index];
        const Point was = area_normal(points_[tri[0]], points_[tri[1]], points_[tri[2]]);
        const auto at = [&](std::uint32_t u) { return u == v ? p : points_[u]; };
        const Point now = area_normal(at(tri[0]), at(tri[1]), at(tri[2]));
        if (!(dot(was, now) > 0)) return false;
      }
    }
    return true;
  }

  bool smooth(std::uint32_t v) {
    if (freedom_[v] == Freedom::fixed) return false;
    const Point start = points_[v];
    std::uint32_t worst_tet = 0;
    const double before = star_quality(v, start, &worst_tet);
    double best = before;
    Point best_point = start;
    double length = 0;
    std::size_t edges = 0;
    for (std::uint32_t t : incident_[v])
      for (std::uint32_t u : tets_[t])
        if (u != v) length += distance(points_[u], start), ++edges;
    length /= static_cast<double>(std::max<std::size_t>(1, edges));
    if (!(length > 0)) return false;
    const double h = 1e-4 * length;
    for (int iteration = 0; iteration < kSmoothingIterations; ++iteration) {
      // Ascend the worst tetrahedron's angle, as far as the star's worst improves.
      Point gradient{0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        Point plus = best_point, minus = best_point;
        plus[k] += h, minus[k] -= h;
        gradient[k] = (tet_quality_with(worst_tet, v, plus) - tet_quality_with(worst_tet, v, minus)) / (2 * h);
      }
      const Point direction = unit(constrain(v, gradient));
      if (norm(direction) == 0) break;
      bool improved = false;
      for (double step = 0.5 * length; step > 1e-3 * length; step *= 0.5) {
        Point candidate = best_point + step * direction;
        if (freedom_[v] == Freedom::plane) candidate = candidate - dot(candidate - start, axis_[v]) * axis_[v];
        if (!place(v, candidate) || !keeps_surface(v, candidate)) continue;
        std::uint32_t candidate_worst = 0;
        const double q = star_quality(v, candidate, &candidate_worst);
        if (q > best + kMinGain) {
          best = q, best_point = candidate, worst_tet = candidate_worst, improved = true;
          break;
        }
      }
      if (!improved) break;
    }
    if (best <= before + kMinGain) return false;
    move(v, best_point);
    return true;
  }

  // ---- The bulk: radius ratio raised everywhere, not only at slivers. ----

  // Vertices in classes that share no tetrahedron: the vertices of one class
  // can move at the same time, each seeing the others fixed, so that the
  // result does not depend on the thread count. The first sweep colours
  // them greedily, in vertex order; the later ones keep those colours and
  // recolour, in vertex order, only the vertices the flips in between gave a
  // neighbour of their colour before them (found in parallel): a serial
  // greedy colouring took a fifth of the smoothing on two threads.
  std::vector<std::vector<std::uint32_t>> independent_classes() {
    const std::size_t n = points_.size();
    const auto smooths = [&](std::uint32_t v) {
      return !removed_[v] && freedom_[v] != Freedom::fixed && !incident_[v].empty();
    };
    std::vector<std::uint32_t> recolour;
    if (colour_.size() != n) {
      colour_.assign(n, kNoColour);
      for (std::uint32_t v = 0; v < n; ++v)
        if (smooths(v)) recolour.push_back(v);
    } else {
      std::vector<char> clash(n, 0);
      for_each_vertex(n, [&](std::uint32_t v) {
        if (colour_[v] == kNoColour) return;
        for (std::uint32_t t : incident_[v])
          for (std::uint32_t u : tets_[t])
            if (u < v && colour_[u] == colour_[v]) {
              clash[v] = 1;
              return;
            }
      });
      for (std::uint32_t v = 0; v < n; ++v)
        if (clash[v]) recolour.push_back(v);
    }
    std::vector<std::uint32_t> seen;  // by colour: the last vertex that saw it used
    for (std::uint32_t c : colour_)
      if (c != kNoColour && c >= seen.size()) seen.resize(c + 1, kNoColour);
    for (std::uint32_t v : recolour) {
      for (std::uint32_t t : incident_[v])
        for (std::uint32_t u : tets_[t])
          if (u != v && colour_[u] != kNoColour) seen[colour_[u]] = v;
      std::uint32_t c = 0;
      while (c < seen.size() && seen[c] == v) ++c;
      if (c == seen.size()) seen.push_back(kNoColour);
      colour_[v] = c;
    }
    std::vector<std::vector<std::uint32_t>> classes(seen.size());
    for (std::uint32_t v = 0; v < n; ++v)
      if (colour_[v] != kNoColour) classes[colour_[v]].push_back(v);
    return classes;
  }

  // What the bulk smoothing judges a tetrahedron by: its radius ratio and,
  // under kShapeCheckedBelow, its shape angle.
  struct BulkValue {
    double ratio = kUnknown, shape = 180;
  };
  BulkValue bulk_value(const Point& p0, const Point& p1, const Point& p2, const Point& p3) const {
    BulkValue b;
    b.ratio = tet_radius_ratio(p0, p1, p2, p3);
    if (b.ratio < kShapeCheckedBelow) b.shape = shape_from(dihedral_extremes(p0, p1, p2, p3));
    return b;
  }
  // Tetrahedron t's, with its vertex v at p.
  BulkValue bulk_value(std::uint32_t t, std::uint32_t v, const Point& p) const {
    std::array<Point, 4> q;
    for (int i = 0; i < 4; ++i) q[i] = tets_[t][i] == v ? p : points_[tets_[t][i]];
    return bulk_value(q[0], q[1], q[2], q[3]);
  }

  struct StarBulk {
    double worst_ratio = 1, ratio_sum = 0, worst_shape = 180;
    std::size_t judged = 0;  // tetrahedra judged: all of the star, or up to the first inverted one
    void add(const BulkValue& b) {
      worst_ratio = std::min(worst_ratio, b.ratio);
      ratio_sum += b.ratio;
      worst_shape = std::min(worst_shape, b.shape);
      ++judged;
    }
  };
  // The star of v with v at p; each tetrahedron's values into `values`.
  StarBulk star_bulk(std::uint32_t v, const Point& p, std::vector<BulkValue>& values) const {
    StarBulk s;
    values.clear();
    for (std::uint32_t t : incident_[v]) {
      values.push_back(bulk_value(t, v, p));
      s.add(values.back());
      if (values.back().ratio <= 0) break;
    }
    return s;
  }
  // The star of v where it is, from the values its tetrahedra had when they
  // were last judged (the same numbers: the same points, in the same order).
  StarBulk star_bulk_here(std::uint32_t v) const {
    StarBulk s;
    for (std::uint32_t t : incident_[v]) {
      BulkValue& b = bulk_values_[t];
      if (std::isnan(b.ratio)) b = bulk_value(t, v, points_[v]);
      s.add(b);
      if (b.ratio <= 0) break;
    }
    return s;
  }

  // Where optimal Delaunay triangulation smoothing (Chen and Xu) puts v: the
  // volume-weighted mean of its tetrahedra's circumcentres.
  std::optional<Point> odt_point(std::uint32_t v) const {
    Point sum{0, 0, 0};
    double weight = 0;
    for (std::uint32_t t : incident_[v]) {
      const Tetrahedron& k = tets_[t];
      const Point& o = points_[k[0]];
      const Point a = points_[k[1]] - o, b = points_[k[2]] - o, c = points_[k[3]] - o;
      const double det = dot(a, cross(b, c));
      if (!(det > 0)) return std::nullopt;
      const Point centre =
          o + (1.0 / (2 * det)) * (dot(a, a) * cross(b, c) + dot(b, b) * cross(c, a) + dot(c, c) * cross(a, b));
      sum = sum + det * centre;
      weight += det;
    }
    if (!(weight > 0)) return std::nullopt;
    return (1.0 / weight) * sum;
  }

  // One vertex: towards its ODT point (the whole step, then half, then a
  // quarter), within its freedom, kept when the star's mean radius ratio
  // rises while its worst stays above kBulkFloor (or does not fall, if it
  // was below) and no angle passes the sliver targets that had not. On a
  // curved surface the step is judged in the tangent plane first and again
  // once brought back onto the surface (one closest-point query per step
  // that passes, the costly part).
  bool smooth_for_bulk(std::uint32_t v) {
    const Point start = points_[v];
    const StarBulk before = star_bulk_here(v);
    if (before.worst_ratio > kBulkSettled) return false;
    const std::optional<Point> target = odt_point(v);
    if (!target) return false;
    const Point step = constrain(v, *target - start);
    if (norm(step) == 0) return false;
    const double worst_shape = std::min(before.worst_shape, options_.target_angle);
    thread_local std::vector<BulkValue> values;  // of the star last judged
    StarBulk after;
    auto better = [&](const Point& p) {
      after = star_bulk(v, p, values);
      return after.worst_ratio >= std::min(before.worst_ratio, kBulkFloor) &&
             after.ratio_sum > before.ratio_sum * (1 + 1e-6) && after.worst_shape >= worst_shape;
    };
    for (double fraction : {1.0, 0.5, 0.25}) {
      Point candidate = start + fraction * step;
      if (freedom_[v] == Freedom::plane) candidate = candidate - dot(candidate - start, axis_[v]) * axis_[v];
      if (!better(candidate) || !keeps_surface(v, candidate)) continue;
      if (freedom_[v] == Freedom::curved && !(place(v, candidate) && better(candidate) && keeps_surface(v, candidate)))
        continue;
      move(v, candidate);
      // The values judged at the candidate are the star's now (v's
      // tetrahedra are its own within its class).
      const std::vector<std::uint32_t>& star = incident_[v];
      for (std::size_t i = 0; i < star.size(); ++i) bulk_values_[star[i]] = i < after.judged ? values[i] : BulkValue{};
      return true;
    }
    return false;
  }

  // Flips (edge removals, 2-3 face flips) that raise the worst radius ratio
  // of the tetrahedra they replace, on every tetrahedron below the bound,
  // worst first. Most run in parallel, in blocks of consecutive vertices (a
  // region of space: the vertices are in Hilbert order): a block flips a
  // tetrahedron only when every tetrahedron at its vertices has all its
  // vertices in the block, so that the blocks change disjoint parts of the
  // mesh, each into its own tetrahedron slots. A second round of blocks,
  // shifted by half a block, takes most of what lay across the first round's
  // borders; the rest is flipped on one thread. The blocks depend on the
  // vertex count alone: the same flips with any number of threads.
  std::size_t flip_for_bulk(double bound, ImproveReport& report) {
    bulk_mode_ = true;
    std::fill(quality_.begin(), quality_.end(), kUnknown);
    cache_qualities();  // in parallel: serially, the scan was a third of a later sweep's flips
    const double below = kBulkScale * bound;
    std::vector<PoorTet> poor;
    for (std::uint32_t t = 0; t < tets_.size(); ++t)
      if (alive_[t] && quality_[t] < below) poor.push_back({quality_[t], t, tets_[t]});
    std::sort(poor.begin(), poor.end(), [](const PoorTet& x, const PoorTet& y) {
      return x.quality != y.quality ? x.quality < y.quality : x.t < y.t;
    });
    std::vector<char> handled(poor.size(), 0);
    std::size_t flips = 0;
    const auto count = [&](FlipCounts c) {
      flips += c.edge_removals + c.face_flips;
      report.bulk_edge_removals += c.edge_removals, report.bulk_face_flips += c.face_flips;
    };
    const std::uint32_t block_size = std::max<std::uint32_t>(2, options_.flip_block_vertices);
    if (points_.size() > block_size) {
      count(flip_in_blocks(poor, handled, below, block_size, 0));
      count(flip_in_blocks(poor, handled, below, block_size, block_size / 2));
      report.bulk_block_flips += flips;
    }
    for (std::size_t i = 0; i < poor.size(); ++i) {
      if (handled[i]) continue;
      check_stop();
      publish("bulk flips", i, poor.size());
      const FlipCounts c = flip_poor(poor[i], below);
      count(c);
    }
    bulk_mode_ = false;
    std::fill(quality_.begin(), quality_.end(), kUnknown);
    return flips;
  }

  struct PoorTet {
    double quality;
    std::uint32_t t;
    Tetrahedron corners;  // a slot may hold a new tetrahedron by the time it is tried
  };
  struct FlipCounts {
    std::size_t edge_removals = 0, face_flips = 0;
  };
  // One tetrahedron of the poor list, if it is still there and poor.
  FlipCounts flip_poor(const PoorTet& p, double below) {
    FlipCounts c;
    if (!alive_[p.t] || tets_[p.t] != p.corners || quality(p.t) >= below) return c;
    if (try_edge_removals(p.t))
      ++c.edge_removals;
    else if (try_face_flips(p.t))
      ++c.face_flips;
    return c;
  }

  // The tetrahedron slots a block writes into: those of the tetrahedra it
  // removed, then a range reserved for it.
  struct FlipBlock {
    std::vector<std::size_t> poor;  // its entries of the poor list, worst first
    std::vector<std::uint32_t> free;
    std::uint32_t next = 0, end = 0;
    bool short_of_slots = false;
    FlipCounts made;
  };

  // One round of blocks (vertex v in block (v + shift) / size).
  FlipCounts flip_in_blocks(const std::vector<PoorTet>& poor, std::vector<char>& handled, double below,
                            std::uint32_t size, std::uint32_t shift) {
    const auto block_of = [&](std::uint32_t v) { return (v + shift) / size; };
    std::vector<FlipBlock> blocks(block_of(static_cast<std::uint32_t>(points_.size() - 1)) + 1);
    for (std::size_t i = 0; i < poor.size(); ++i) {
      if (handled[i]) continue;
      const Tetrahedron& k = poor[i].corners;
      const std::uint32_t b = block_of(k[0]);
      if (block_of(k[1]) == b && block_of(k[2]) == b && block_of(k[3]) == b) blocks[b].poor.push_back(i);
    }
    // Slots for what the flips add beyond what they remove (an edge removal
    // of 5, 6 or 7 tetrahedra adds 1 to 3 more, a 2-3 flip 1); a block short
    // of them leaves the rest to the next round.
    auto slot = static_cast<std::uint32_t>(tets_.size());
    for (FlipBlock& block : blocks) {
      block.next = slot;
      slot += static_cast<std::uint32_t>(block.poor.size() / 2 + 64);
      block.end = slot;
    }
    tets_.resize(slot), refs_.resize(slot, 0), alive_.resize(slot, 0), quality_.resize(slot, kUnknown);
    std::atomic<std::size_t> done{0};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t b = r.begin(); b != r.end(); ++b) {
                          FlipBlock& block = blocks[b];
                          const BlockScope scope(&block);
                          for (std::size_t i : block.poor) {
                            check_stop();
                            const PoorTet& p = poor[i];
                            if (!alive_[p.t] || tets_[p.t] != p.corners) {
                              handled[i] = 1;
                              continue;
                            }
                            if (!neighbourhood_in_block(p.t, block_of)) continue;
                            block.short_of_slots = false;
                            const FlipCounts c = flip_poor(p, below);
                            if (c.edge_removals + c.face_flips > 0 || !block.short_of_slots) handled[i] = 1;
                            block.made.edge_removals += c.edge_removals;
                            block.made.face_flips += c.face_flips;
                          }
                          publish("bulk flips", done += block.poor.size(), poor.size());
                        }
                      });
    FlipCounts all;
    for (const FlipBlock& block : blocks)
      all.edge_removals += block.made.edge_removals, all.face_flips += block.made.face_flips;
    return all;
  }

  // The thread's block while one is flipped (ImproveStopped may leave it).
  struct BlockScope {
    explicit BlockScope(FlipBlock* block) { block_ = block; }
    ~BlockScope() { block_ = nullptr; }
    BlockScope(const BlockScope&) = delete;
    BlockScope& operator=(const BlockScope&) = delete;
  };

  // Whether every tetrahedron at t's vertices has all its vertices in t's block.
  template <class BlockOf>
  bool neighbourhood_in_block(std::uint32_t t, const BlockOf& block_of) const {
    const std::uint32_t b = block_of(tets_[t][0]);
    for (std::uint32_t v : tets_[t])
      for (std::uint32_t u : incident_[v])
        for (std::uint32_t w : tets_[u])
          if (block_of(w) != b) return false;
    return true;
  }

  void check_stop() const {
    if (options_.stop && options_.stop->load(std::memory_order_relaxed)) throw ImproveStopped{};
  }
  void publish(const char* stage, std::size_t done, std::size_t total) const {
    if (!options_.live) return;
    options_.live->stage.store(stage, std::memory_order_relaxed);
    options_.live->done.store(done, std::memory_order_relaxed);
    options_.live->total.store(total, std::memory_order_relaxed);
  }

  void improve_bulk(ImproveReport& report) {
    for (int sweep = 0; sweep < options_.smoothing_sweeps; ++sweep) {
      const Stopwatch flips_watch;
      flip_for_bulk(sweep + 2 >= options_.smoothing_sweeps ? kBulkFlipBelowLastTwo : kBulkFlipBelow, report);
      report.bulk_flip_seconds += flips_watch.seconds();
      const Stopwatch smoothing_watch;
      bulk_values_.assign(tets_.size(), BulkValue{});  // the flips made new tetrahedra
      const std::vector<std::vector<std::uint32_t>> classes = independent_classes();
      std::size_t moved = 0;
      for (std::size_t c = 0; c < classes.size(); ++c) {
        const std::vector<std::uint32_t>& members = classes[c];
        check_stop();
        publish("smoothing", c, classes.size());
        moved += tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, members.size(), 256), std::size_t{0},
            [&](const tbb::blocked_range<std::size_t>& r, std::size_t count) {
              for (std::size_t i = r.begin(); i != r.end(); ++i) count += smooth_for_bulk(members[i]);
              return count;
            },
            std::plus<>());
      }
      report.smoothing_seconds += smoothing_watch.seconds();
      report.bulk_moves += moved;
      ++report.bulk_sweeps;
      if (moved == 0) break;
    }
  }

  // Unrolled: std::find over four corners was a call per tetrahedron, 6
  // percent of a one-thread run of the bundled example (perf).
  static bool has_corner(const Tetrahedron& k, std::uint32_t v) {
    return k[0] == v || k[1] == v || k[2] == v || k[3] == v;
  }
  std::vector<std::uint32_t> tets_with(std::uint32_t a, std::uint32_t b) const {
    std::vector<std::uint32_t> r;
    for (std::uint32_t t : incident_[a])
      if (has_corner(tets_[t], b)) r.push_back(t);
    return r;
  }

  void remove_tet(std::uint32_t t) {
    alive_[t] = 0;
    for (std::uint32_t v : tets_[t]) {
      auto& list = incident_[v];
      list.erase(std::find(list.begin(), list.end(), t));
    }
    if (block_) block_->free.push_back(t);
  }
  void add_tet(const Tetrahedron& k, int ref) {
    std::uint32_t t = 0;
    if (block_ && !block_->free.empty()) {
      t = block_->free.back();
      block_->free.pop_back();
    } else if (block_) {
      t = block_->next++;
    } else {
      t = static_cast<std::uint32_t>(tets_.size());
      tets_.emplace_back(), refs_.emplace_back(), alive_.emplace_back(), quality_.emplace_back();
    }
    tets_[t] = k, refs_[t] = ref, alive_[t] = 1, quality_[t] = kUnknown;
    for (std::uint32_t v : k) incident_[v].push_back(t);
  }
  // Whether a change that removes `removed` tetrahedra and adds `added` finds
  // slots for them (always, but in a block of the parallel flips).
  bool room_for(std::size_t added, std::size_t removed) const {
    if (!block_ || block_->free.size() + removed + (block_->end - block_->next) >= added) return true;
    block_->short_of_slots = true;
    return false;
  }

  double orient(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) const {
    return dot(points_[b] - points_[a], cross(points_[c] - points_[a], points_[d] - points_[a]));
  }

  // Removes an edge of t inside a stratum, or with `on_surface` one on a surface.
  // The two vertices of tetrahedron t other than a and b (t contains edge ab).
  std::array<std::uint32_t, 2> opposite(std::uint32_t t, std::uint32_t a, std::uint32_t b) const {
    std::array<std::uint32_t, 2> other{};
    int m = 0;
    for (std::uint32_t v : tets_[t])
      if (v != a && v != b) other[m++] = v;
    return other;
  }

  // In the bulk stage a flip, like a move, takes no tetrahedron past the
  // sliver targets unless one it replaces was past them as far: a flip for
  // the radius ratio had made the bundled example's one tetrahedron at 11.99
  // degrees, which the sliver passes could not take back. (Checked only
  // under kShapeCheckedBelow, like the moves, and on a flip already chosen.)
  bool keeps_sliver_targets(const std::uint32_t* replaced, std::size_t replaced_count, const Tetrahedron* made,
                            std::size_t made_count) const {
    if (!bulk_mode_) return true;
    const auto shape = [&](const Tetrahedron& k) {
      return bulk_value(points_[k[0]], points_[k[1]], points_[k[2]], points_[k[3]]).shape;
    };
    double before = options_.target_angle;
    for (std::size_t i = 0; i < replaced_count; ++i) before = std::min(before, shape(tets_[replaced[i]]));
    for (std::size_t i = 0; i < made_count; ++i)
      if (shape(made[i]) < before) return false;
    return true;
  }

  bool try_edge_removals(std::uint32_t t, bool on_surface = false) {
    const Tetrahedron k = tets_[t];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (surface_edges_.contains(edge_key(k[i], k[j])) == on_surface && remove_edge(k[i], k[j])) return true;
    return false;
  }

  // A tetrahedron around the surface edge ab that is flat, with both of its
  // faces at ab on the surface: one side of the surface triangulated with ab,
  // the other with the tetrahedron's opposite edge. CGAL's parallel mesher
  // leaves these on faults, horizons and sides (1 run in 6 of the faulted model
  // at 250k tetrahedra, every run of RING A2); its flat faces keep every other
  // flip from removing it.
  // Returns its index in `around`, or `around.size()`.
  std::size_t flat_on_surface(std::uint32_t a, std::uint32_t b, const std::vector<std::uint32_t>& around) const {
    std::size_t found = around.size(), faces = 0;
    for (std::size_t i = 0; i < around.size(); ++i) {
      const std::array<std::uint32_t, 2> other = opposite(around[i], a, b);
      const std::size_t* f0 = surface_faces_.find(FaceKey(a, b, other[0]));
      const std::size_t* f1 = surface_faces_.find(FaceKey(a, b, other[1]));
      faces += (f0 != nullptr) + (f1 != nullptr);
      if (!f0 || !f1) continue;
      if (mesh_.triangle_refs[*f0] != mesh_.triangle_refs[*f1] || found != around.size()) return around.size();
      double longest = 0;
      const Tetrahedron& k = tets_[around[i]];
      for (int x = 0; x < 4; ++x)
        for (int y = x + 1; y < 4; ++y) longest = std::max(longest, distance(points_[k[x]], points_[k[y]]));
      // Flat: its height over either surface triangle, by which the surface
      // moves where its diagonal moves, is a rounding of its size (on a
      // curved surface, where the two triangles are not quite in one plane:
      // 1.9e-7 of it for the one on RING A2's horizon that sent the parallel
      // mesh back to one thread). Its four vertices stay on the surface.
      const double six_volume = std::abs(orient(a, b, other[0], other[1]));
      // (Height over a face = six times the volume over twice its area, |area normal|.)
      const double smaller_normal = std::min(norm(area_normal(points_[a], points_[b], points_[other[0]])),
                                             norm(area_normal(points_[a], points_[b], points_[other[1]])));
      if (!(six_volume <= kFlatHeight * longest * smaller_normal)) return around.size();
      found = i;
    }
    // ab inside one surface (its two triangles the flat tetrahedron's faces,
    // each also a face of the tetrahedron across), or on the mesh's boundary
    // with the flat tetrahedron alone around it.
    return faces == 4 || (faces == 2 && around.size() == 1) ? found : around.size();
  }

  // Replaces the tetrahedra around the edge ab by the best triangulation of
  // their ring joined to a and b. An edge on a surface is removed only where
  // a flat tetrahedron sits on it (flat_on_surface): the surface's two
  // triangles at ab then become the flat one's other two faces, in the same
  // plane, and the new tetrahedra are all of the stratum across.
  bool remove_edge(std::uint32_t a, std::uint32_t b) {
    const bool on_surface = surface_edges_.contains(edge_key(a, b));
    if (on_surface && curve_edges_.contains(edge_key(a, b))) return false;
    const std::vector<std::uint32_t> around = tets_with(a, b);
    const std::size_t n = around.size();
    if (on_surface && n == 1 && flat_on_surface(a, b, around) == 0) {
      // On the boundary: the flat tetrahedron goes, the faces behind it are the boundary now.
      const std::array<std::uint32_t, 2> other = opposite(around[0], a, b);
      remove_tet(around[0]);
      move_surface_diagonal(a, b, other[0], other[1]);
      return true;
    }
    if (n < 3 || n > kMaxRing) return false;
    const std::size_t flat = on_surface ? flat_on_surface(a, b, around) : n;
    if (on_surface && flat == n) return false;
    const int ref = refs_[around[flat == 0 ? 1 : 0]];
    // The ring, ordered so that (a, b, r[i], r[i+1]) is positively oriented.
    // The cycle comes from which tetrahedra share a vertex, its direction
    // from the most clearly oriented one: a flat tetrahedron (the one to
    // remove, often) has no reliable orientation of its own.
    // Each ring vertex's two neighbours on the ring (a linear search: n <= kMaxRing).
    struct Link {
      std::uint32_t v;
      std::array<std::uint32_t, 2> to;
      int count;
    };
    std::array<Link, 2 * kMaxRing> links;
    std::size_t linked = 0;
    auto link_of = [&](std::uint32_t v) -> Link& {
      for (std::size_t i = 0; i < linked; ++i)
        if (links[i].v == v) return links[i];
      links[linked] = Link{v, {0, 0}, 0};
      return links[linked++];
    };
    auto join = [&](std::uint32_t v, std::uint32_t w) {
      Link& l = link_of(v);
      if (l.count == 2) return false;  // a third neighbour: not a ring
      l.to[l.count++] = w;
      return true;
    };
    double before = 180, clearest = 0;
    std::array<std::uint32_t, 2> reference{};
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t t = around[i];
      if (i != flat && refs_[t] != ref) return false;
      before = std::min(before, quality(t));
      const std::array<std::uint32_t, 2> other = opposite(t, a, b);
      if (!join(other[0], other[1]) || !join(other[1], other[0])) return false;
      const double o = orient(a, b, other[0], other[1]);
      if (std::abs(o) > clearest) clearest = std::abs(o), reference = o > 0 ? other : std::array{other[1], other[0]};
    }
    if (clearest == 0 || linked != n) return false;
    for (std::size_t i = 0; i < linked; ++i)
      if (links[i].count != 2) return false;
    std::vector<std::uint32_t> ring{reference[0], reference[1]};
    while (ring.size() < n) {
      const Link& l = link_of(ring.back());
      ring.push_back(l.to[0] == ring[ring.size() - 2] ? l.to[1] : l.to[0]);
    }
    {
      const Link& last = link_of(ring.back());
      if (last.to[0] != ring.front() && last.to[1] != ring.front()) return false;
    }
    // The flat tetrahedron's pair of the ring last and first: the polygon's
    // edge between them becomes the surface's new diagonal.
    std::array<std::uint32_t, 2> flat_pair{};
    if (flat != n) {
      flat_pair = opposite(around[flat], a, b);
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t u = ring[i], w = ring[(i + 1) % n];
        if ((u == flat_pair[0] && w == flat_pair[1]) || (u == flat_pair[1] && w == flat_pair[0])) {
          std::rotate(ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>((i + 1) % n), ring.end());
          break;
        }
      }
    }

    // Dynamic programme over the triangulations of the ring polygon, for the
    // one whose worst tetrahedron is best. Only a result above `floor` is
    // taken, so a candidate is judged no further once it is at or under it:
    // the same choice, for fewer tetrahedra judged (most poor tetrahedra of
    // the bulk stage cannot be flipped, and were judged in full).
    const double floor = std::max(before + kMinGain, 0.0);
    auto new_pair = [&](std::size_t i, std::size_t k, std::size_t j) {
      const Point& pi = points_[ring[i]];
      const Point& pk = points_[ring[k]];
      const Point& pj = points_[ring[j]];
      const double below_b = shape_angle(pi, pk, pj, points_[b]);
      return below_b <= floor ? below_b : std::min(below_b, shape_angle(pi, pj, pk, points_[a]));
    };
    constexpr double kNone = std::numeric_limits<double>::infinity();
    std::array<std::array<double, kMaxRing>, kMaxRing> best{};
    std::array<std::array<std::size_t, kMaxRing>, kMaxRing> split{};
    for (std::size_t span = 1; span < n; ++span)
      for (std::size_t i = 0; i + span < n; ++i) {
        const std::size_t j = i + span;
        best[i][j] = span == 1 ? kNone : -kNone;
        for (std::size_t k = i + 1; k < j; ++k) {
          const double parts = std::min(best[i][k], best[k][j]);
          if (!(parts > floor)) continue;  // every triangulation through k stays at or under the floor
          const double q = std::min(parts, new_pair(i, k, j));
          if (q > best[i][j]) best[i][j] = q, split[i][j] = k;
        }
      }
    if (!(best[0][n - 1] > floor)) return false;
    std::array<Tetrahedron, 2 * (kMaxRing - 2)> made;
    std::size_t count = 0;
    std::array<std::pair<std::size_t, std::size_t>, kMaxRing> stack{{{0, n - 1}}};
    for (std::size_t depth = 1; depth > 0;) {
      const auto [i, j] = stack[--depth];
      if (j - i < 2) continue;
      const std::size_t k = split[i][j];
      made[count++] = Tetrahedron{ring[i], ring[k], ring[j], b};
      made[count++] = Tetrahedron{ring[i], ring[j], ring[k], a};
      stack[depth++] = {i, k};
      stack[depth++] = {k, j};
    }
    if (!keeps_sliver_targets(around.data(), n, made.data(), count) || !room_for(count, n)) return false;
    for (std::uint32_t t : around) remove_tet(t);
    if (flat != n) move_surface_diagonal(a, b, flat_pair[0], flat_pair[1]);
    for (std::size_t i = 0; i < count; ++i) add_tet(made[i], ref);
    return true;
  }

  // The surface triangles (a, b, c) and (a, b, d) become (c, d, a) and (c, d, b),
  // facing the same way.
  void move_surface_diagonal(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    for (const std::uint32_t apex : {a, b}) {
      const FaceKey old(a, b, apex == a ? c : d);
      const std::size_t index = *surface_faces_.find(old);
      surface_faces_.erase(old);
      const Triangle& was = mesh_.triangles[index];
      const Point facing = area_normal(points_[was[0]], points_[was[1]], points_[was[2]]);
      Triangle now{c, d, apex};
      if (dot(area_normal(points_[c], points_[d], points_[apex]), facing) < 0) std::swap(now[0], now[1]);
      mesh_.triangles[index] = now;
      surface_faces_.insert(FaceKey(c, d, apex), index);
    }
    surface_edges_.erase(edge_key(a, b));
    surface_edges_.insert(edge_key(c, d), 1);
    ++surface_diagonals_;
  }

  bool try_face_flips(std::uint32_t t) {
    const Tetrahedron k = tets_[t];
    for (int i = 0; i < 4; ++i)
      if (flip_face(t, k[(i + 1) & 3], k[(i + 2) & 3], k[(i + 3) & 3], k[i])) return true;
    return false;
  }

  // 2-3 flip of face abc between tetrahedron t (apex d) and its neighbour.
  bool flip_face(std::uint32_t t, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    if (surface_faces_.contains(FaceKey(a, b, c))) return false;
    std::uint32_t other = 0;
    bool found = false;
    for (std::uint32_t u : incident_[a]) {
      if (u == t) continue;
      const Tetrahedron& k = tets_[u];
      if (has_corner(k, b) && has_corner(k, c)) {
        other = u, found = true;
        break;
      }
    }
    if (!found || refs_[other] != refs_[t]) return false;
    std::uint32_t e = 0;
    for (std::uint32_t v : tets_[other])
      if (v != a && v != b && v != c) e = v;
    // d above abc, e below: judged by the clearer of the two tetrahedra (a
    // flat t, often the one to remove, has no reliable side of its own).
    const double od = orient(a, b, c, d), oe = orient(a, b, c, e);
    if (std::abs(od) >= std::abs(oe) ? od < 0 : oe > 0) std::swap(a, b);
    const std::array<Tetrahedron, 3> made{Tetrahedron{a, b, e, d}, Tetrahedron{b, c, e, d}, Tetrahedron{c, a, e, d}};
    const double floor = std::max(std::min(quality(t), quality(other)) + kMinGain, 0.0);  // as in remove_edge
    double after = 180;
    for (const Tetrahedron& k : made) {
      after = std::min(after, shape_angle(points_[k[0]], points_[k[1]], points_[k[2]], points_[k[3]]));
      if (after <= floor) return false;
    }
    const std::array<std::uint32_t, 2> replaced{t, other};
    if (!keeps_sliver_targets(replaced.data(), 2, made.data(), 3) || !room_for(3, 2)) return false;
    const int ref = refs_[t];
    remove_tet(t);
    remove_tet(other);
    for (const Tetrahedron& k : made) add_tet(k, ref);
    return true;
  }

  bool try_contractions(std::uint32_t t) {
    const Tetrahedron k = tets_[t];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        if (i != j && contract(k[i], k[j])) return true;
    return false;
  }

  // Contracts edge ab into b, a being free (inside one stratum): the star of
  // a becomes the cone from b over its faces that do not contain b. Where
  // every tetrahedron of that cone is positively oriented, b sees the whole
  // boundary of a's star and the cone fills it exactly: no surface, curve or
  // label changes, and no volume moves. Taken when the cone's worst angle is
  // better than the star's.
  bool contract(std::uint32_t a, std::uint32_t b) {
    if (freedom_[a] != Freedom::free || removed_[a]) return false;
    double before = 180, after = 180;
    std::vector<Tetrahedron> cone;
    bool touches_b = false;
    for (std::uint32_t u : incident_[a]) {
      before = std::min(before, quality(u));
      Tetrahedron k = tets_[u];
      if (has_corner(k, b)) {
        touches_b = true;
        continue;
      }
      std::replace(k.begin(), k.end(), a, b);
      const double q = shape_angle(points_[k[0]], points_[k[1]], points_[k[2]], points_[k[3]]);
      after = std::min(after, q);
      if (after <= 0) return false;
      cone.push_back(k);
    }
    if (!touches_b || !(after > before + kMinGain)) return false;
    const int ref = refs_[incident_[a].front()];
    const std::vector<std::uint32_t> star = incident_[a];
    for (std::uint32_t u : star) remove_tet(u);
    for (const Tetrahedron& k : cone) add_tet(k, ref);
    removed_[a] = 1;
    return true;
  }

  bool try_edge_splits(std::uint32_t t) {
    const Tetrahedron k = tets_[t];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (!surface_edges_.contains(edge_key(k[i], k[j])) && split_edge(k[i], k[j])) return true;
    return false;
  }

  // Splits the edge ab inside a stratum at a new free vertex m: each
  // tetrahedron around ab becomes two, one on each side of m; then m moves
  // where its star is best. Kept when the star's worst angle beats the worst
  // of the tetrahedra it replaced, else undone (the old tetrahedra come back
  // in their own slots).
  bool split_edge(std::uint32_t a, std::uint32_t b) {
    const std::vector<std::uint32_t> around = tets_with(a, b);
    if (around.empty()) return false;
    const int ref = refs_[around.front()];
    double before = 180;
    for (std::uint32_t t : around) {
      if (refs_[t] != ref) return false;
      before = std::min(before, quality(t));
    }
    const auto m = static_cast<std::uint32_t>(points_.size());
    points_.push_back(0.5 * (points_[a] + points_[b]));
    freedom_.push_back(Freedom::free);
    axis_.push_back(Point{0, 0, 0});
    surface_.push_back(0);
    part_.push_back(0);
    on_triangle_.push_back(0);
    removed_.push_back(0);
    incident_.emplace_back();
    const std::size_t first_new = tets_.size();
    for (std::uint32_t t : around) {
      remove_tet(t);
      Tetrahedron with_a = tets_[t], with_b = tets_[t];
      std::replace(with_a.begin(), with_a.end(), b, m);
      std::replace(with_b.begin(), with_b.end(), a, m);
      add_tet(with_a, ref);
      add_tet(with_b, ref);
    }
    smooth(m);
    if (star_quality(m, points_[m]) > before + kMinGain) return true;
    for (std::size_t t = first_new; t < tets_.size(); ++t) remove_tet(static_cast<std::uint32_t>(t));
    for (std::uint32_t t : around) {
      alive_[t] = 1;
      for (std::uint32_t v : tets_[t]) incident_[v].push_back(t);
    }
    tets_.resize(first_new), refs_.resize(first_new), alive_.resize(first_new), quality_.resize(first_new);
    points_.pop_back(), freedom_.pop_back(), axis_.pop_back(), surface_.pop_back(), part_.pop_back();
    on_triangle_.pop_back();
    removed_.pop_back(), incident_.pop_back();
    return false;
  }

  // The mesh without the contracted vertices (and with its indices renumbered).
  void write_back() {
    std::vector<std::uint32_t> renumber(points_.size());
    mesh_.vertices.clear();
    mesh_.vertices.reserve(points_.size());
    std::vector<int> vertex_refs;
    for (std::uint32_t v = 0; v < points_.size(); ++v) {
      renumber[v] = static_cast<std::uint32_t>(mesh_.vertices.size());
      if (removed_[v]) continue;
      mesh_.vertices.push_back(points_[v]);
      vertex_refs.push_back(v < mesh_.vertex_refs.size() ? mesh_.vertex_refs[v] : 0);  // 0 for split vertices
    }
    if (!mesh_.vertex_refs.empty()) mesh_.vertex_refs = std::move(vertex_refs);
    mesh_.tetrahedra.clear();
    mesh_.tetrahedron_refs.clear();
    mesh_.tetrahedra.reserve(tets_.size());
    mesh_.tetrahedron_refs.reserve(tets_.size());
    for (std::size_t t = 0; t < tets_.size(); ++t) {
      if (!alive_[t]) continue;
      Tetrahedron k = tets_[t];
      for (std::uint32_t& v : k) v = renumber[v];
      mesh_.tetrahedra.push_back(k), mesh_.tetrahedron_refs.push_back(refs_[t]);
    }
    for (Triangle& tri : mesh_.triangles)
      for (std::uint32_t& v : tri) v = renumber[v];
    for (Edge& e : mesh_.edges)
      for (std::uint32_t& v : e) v = renumber[v];
  }

  Stopwatch setup_;  // first member: it times the constructor
  TetMesh& mesh_;
  std::vector<Point> points_;
  const SurfaceIndex* surfaces_;
  ImproveOptions options_;
  double max_angle_scale_;  // target_angle / (180 - max_angle)
  std::vector<Tetrahedron> tets_;
  std::vector<int> refs_;
  std::vector<char> alive_;
  mutable std::vector<double> quality_;  // quality(t) once known, else kUnknown
  std::vector<char> removed_;            // vertices contracted away
  std::vector<std::vector<std::uint32_t>> incident_;
  std::vector<Freedom> freedom_;
  std::vector<Point> axis_;
  std::vector<int> surface_;                        // curved vertices: the 1-based surface they stay on,
  std::vector<std::uint32_t> part_;                 // and its part
  mutable std::vector<std::uint32_t> on_triangle_;  // curved vertices: the input triangle place() last used
  EdgeSet surface_edges_{kNoEdge};                  // edges of surface triangles and feature curves
  EdgeSet curve_edges_{kNoEdge};                    // edges of feature curves
  detail::FlatMap<FaceKey, std::size_t, FaceHash> surface_faces_{kNoFace};  // -> index in mesh_.triangles
  std::size_t surface_diagonals_ = 0;                                       // flat tetrahedra taken off a surface
  bool bulk_mode_ = false;  // shape_angle is the radius ratio (scaled), for the bulk's flips
  // The block of the parallel flips this thread works on, if any.
  static inline thread_local FlipBlock* block_ = nullptr;
  static constexpr std::uint32_t kNoColour = ~0u;
  std::vector<std::uint32_t> colour_;  // the bulk smoothing's class of each vertex, or kNoColour
  // The bulk smoothing's values of each tetrahedron where its vertices are,
  // kept through the moves of a sweep, so that judging a star before a move
  // costs nothing (each slot written only from the task of one of its
  // vertices: a class's vertices share no tetrahedron).
  mutable std::vector<BulkValue> bulk_values_;
};

}  // namespace

std::array<double, 2> dihedral_extremes(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  const std::array<const Point*, 4> p{&p0, &p1, &p2, &p3};
  const double volume6 = dot(p1 - p0, cross(p2 - p0, p3 - p0));
  double longest = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) longest = std::max(longest, dot(*p[i] - *p[j], *p[i] - *p[j]));
  if (!(volume6 > 1e-12 * longest * std::sqrt(longest))) return {-1, 180};
  // Outward area normals of the faces opposite each vertex.
  std::array<Point, 4> normal;
  std::array<double, 4> length;
  for (int i = 0; i < 4; ++i) {
    const Point& a = *p[(i + 1) & 3];
    const Point& b = *p[(i + 2) & 3];
    const Point& c = *p[(i + 3) & 3];
    Point n = area_normal(a, b, c);
    if (dot(n, *p[i] - a) > 0) n = -1.0 * n;
    normal[i] = n;
    length[i] = norm(n);
  }
  double largest_cosine = -1, smallest_cosine = 1;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double cosine = -dot(normal[i], normal[j]) / (length[i] * length[j]);
      largest_cosine = std::max(largest_cosine, cosine);
      smallest_cosine = std::min(smallest_cosine, cosine);
    }
  return {std::acos(std::clamp(largest_cosine, -1.0, 1.0)) * kRadiansToDegrees,
          std::acos(std::clamp(smallest_cosine, -1.0, 1.0)) * kRadiansToDegrees};
}

double tet_radius_ratio(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  const Point a = p1 - p0, b = p2 - p0, c = p3 - p0;
  const double det = dot(a, cross(b, c));
  // Twice the face areas; the circumcentre relative to p0 is N / (2 det).
  const double area2 = norm(cross(b, c)) + norm(cross(c, a)) + norm(cross(a, b)) + norm(cross(b - a, c - a));
  const double n = norm(dot(a, a) * cross(b, c) + dot(b, b) * cross(c, a) + dot(c, c) * cross(a, b));
  // r = |det| / area2, R = n / (2 |det|): 3r/R = 6 det^2 / (area2 n), signed like the volume.
  return area2 * n > 0 ? 6 * det * std::abs(det) / (area2 * n) : 0.0;
}

double min_dihedral_angle(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  return dihedral_extremes(p0, p1, p2, p3)[0];
}

ImproveReport improve_mesh(TetMesh& mesh, const SurfaceIndex* surfaces, const ImproveOptions& options) {
  return Improver(mesh, surfaces, options).run();
}

}  // namespace geotet
