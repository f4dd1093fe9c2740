// geo-quality's metrics: one tetrahedron's, the whole mesh's per subdomain
// (statistics, bands, histograms), the structure check and the verdict.
// Requirements, fidelity and the report writers have files of their own.
#include "geotet/quality.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/topology.hpp"
#include "quality_format.hpp"

namespace geotet {

using namespace quality_format;

namespace {

// Exact orientation: a tetrahedron's sign decides whether it is inverted or flat.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
Kernel::Point_3 cgal_point(const Point& p) { return {p[0], p[1], p[2]}; }

constexpr double kPi = 3.14159265358979323846;
const double kSqrt2 = std::sqrt(2.0);
const double kSqrt3 = std::sqrt(3.0);

// name, title, higher is better, ideal, histogram lo, hi (NaN: from the data), paper bands, Ansys bands
const std::array<MetricInfo, kMetricCount> kMetrics = {{
    {Metric::volume, "volume", "Signed volume V", true, kNaN, 0.0, kNaN, false, false},
    {Metric::b, "b", "Volume over shortest edge cubed, V/Lmin^3", true, 1.0 / (6.0 * std::sqrt(2.0)), 0.0, kNaN, false,
     false},
    {Metric::b_normalized, "b_normalized", "Normalised volume-edge ratio, 6*sqrt(2)*V/Lmin^3", true, 1.0, 0.0, kNaN,
     true, false},
    {Metric::skew, "skew", "Equivolume skew, (V_ideal - V)/V_ideal", false, 0.0, 0.0, 1.0, true, true},
    {Metric::aspect_ratio, "aspect_ratio", "Aspect ratio, Lmax/Lmin", false, 1.0, 1.0, kNaN, false, false},
    {Metric::orthogonality, "orthogonality", "Orthogonal quality (minimum over faces)", true, 1.0, 0.0, 1.0, true,
     false},
    {Metric::ortho_skew, "ortho_skew", "Orthogonal skew, 1 - orthogonal quality", false, 0.0, 0.0, 1.0, true, true},
    {Metric::radius_ratio, "radius_ratio", "Radius ratio, 3r/R", true, 1.0, 0.0, 1.0, true, false},
    {Metric::min_dihedral, "min_dihedral", "Minimum dihedral angle (degrees)", true, 70.528779365509308, 0.0, 80.0,
     false, false},
    {Metric::max_dihedral, "max_dihedral", "Maximum dihedral angle (degrees)", false, 70.528779365509308, 60.0, 180.0,
     false, false},
    {Metric::radius_edge, "radius_edge", "Radius-edge ratio, R/Lmin", false, 0.61237243569579447, 0.5, kNaN, false,
     false},
    {Metric::mmg_q, "mmg_q", "MMG quality, 12*sqrt(3)*6V/(sum of squared edges)^(3/2)", true, 1.0, 0.0, 1.0, true,
     false},
}};

constexpr const char* kStatNames[kStatCount] = {"min", "p1", "p5", "median", "mean", "p99", "max"};

// ---------------------------------------------------------------- summaries

// The k-th smallest (nearest rank ceil(num/den * n)) for the four percentiles,
// found with nth_element on successively smaller ranges.
void percentiles(double* v, std::size_t n, MetricSummary& s) {
  auto rank = [n](std::size_t num, std::size_t den) { return (num * n + den - 1) / den - 1; };
  const std::size_t k1 = rank(1, 100), k5 = rank(5, 100), k50 = rank(1, 2), k99 = rank(99, 100);
  std::nth_element(v, v + k50, v + n);
  std::nth_element(v, v + k5, v + k50);
  std::nth_element(v, v + k1, v + k5);
  if (k99 > k50) std::nth_element(v + k50 + 1, v + k99, v + n);
  s.stats[static_cast<int>(Stat::p1)] = v[k1];
  s.stats[static_cast<int>(Stat::p5)] = v[k5];
  s.stats[static_cast<int>(Stat::median)] = v[k50];
  s.stats[static_cast<int>(Stat::p99)] = v[k99];
}

// Statistics, band shares and histogram of one metric over v[0..n) (reordered).
// `range` gives the histogram range; without one it comes from the metric and the data.
// The nearest-rank p-th percentile of v[0..n) (reordered), as percentiles() ranks them.
double percentile_of(double* v, std::size_t n, double p) {
  if (n == 0) return kNaN;
  const double rank = std::ceil(p / 100 * static_cast<double>(n));
  const std::size_t k = rank < 1 ? 0 : std::min(n - 1, static_cast<std::size_t>(rank) - 1);
  std::nth_element(v, v + k, v + n);
  return v[k];
}

MetricSummary summarize(double* v, std::size_t n, const MetricInfo& info, int bins, const Histogram* range,
                        const std::vector<double>& extra_percentiles) {
  MetricSummary s;
  s.stats.fill(kNaN);
  s.paper_bands.fill(kNaN);
  s.ansys_bands.fill(kNaN);
  double lo = info.hist_lo, hi = info.hist_hi, top = kNaN;
  if (n > 0) {
    double mn = kInf, mx = -kInf, sum = 0, max_finite = -kInf;
    std::array<std::size_t, 3> paper{};
    std::array<std::size_t, 5> ansys{};
    for (std::size_t i = 0; i < n; ++i) {
      const double x = v[i];
      mn = std::min(mn, x);
      mx = std::max(mx, x);
      if (x < kInf) max_finite = std::max(max_finite, x);
      sum += x;
    }
    // Branch-free counts (the values come in no particular order).
    if (info.paper_bands || info.ansys_bands)
      for (std::size_t i = 0; i < n; ++i) {
        const double x = v[i];
        paper[0] += x <= 0.2;
        paper[1] += x >= 0.5;
        paper[2] += x > 0.4;
        ansys[(x >= 0.25) + (x >= 0.5) + (x >= 0.75) + (x >= 0.9)]++;
      }
    s.stats[static_cast<int>(Stat::min)] = mn;
    s.stats[static_cast<int>(Stat::max)] = mx;
    s.stats[static_cast<int>(Stat::mean)] = sum / static_cast<double>(n);
    if (info.paper_bands)
      for (int i = 0; i < 3; ++i) s.paper_bands[i] = static_cast<double>(paper[i]) / static_cast<double>(n);
    if (info.ansys_bands)
      for (int i = 0; i < 5; ++i) s.ansys_bands[i] = static_cast<double>(ansys[i]) / static_cast<double>(n);
    percentiles(v, n, s);
    // The data's top for the histogram range: p99, or the largest finite value when p99 is infinite.
    top = std::isfinite(s.stat(Stat::p99)) ? s.stat(Stat::p99) : max_finite;
  }
  if (range) {
    lo = range->lo;
    hi = range->hi;
  } else if (std::isnan(hi)) {
    if (!std::isnan(info.ideal)) top = std::isfinite(top) ? std::max(top, info.ideal) : info.ideal;
    hi = nice_ceiling(top - lo) + lo;
  }
  s.histogram.lo = lo;
  s.histogram.hi = hi;
  s.histogram.counts.assign(static_cast<std::size_t>(bins), 0);
  const double scale = bins / (hi - lo);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = v[i];
    if (x < lo) {
      ++s.histogram.below;
    } else if (!(x <= hi)) {
      ++s.histogram.above;
    } else {
      const auto k = std::min(static_cast<std::size_t>((x - lo) * scale), static_cast<std::size_t>(bins - 1));
      ++s.histogram.counts[k];
    }
  }
  // Last: they reorder v, which the histogram above no longer needs.
  for (double p : extra_percentiles) s.percentiles.emplace_back(p, percentile_of(v, n, p));
  return s;
}

}  // namespace

const MetricInfo& metric_info(Metric metric) { return kMetrics[static_cast<int>(metric)]; }
const std::array<MetricInfo, kMetricCount>& all_metrics() { return kMetrics; }
const char* to_string(Stat stat) { return kStatNames[static_cast<int>(stat)]; }

// ---------------------------------------------------------------- one tetrahedron

namespace {
// Signed volume, by tet_quality's own expression (the same bits; geometry's
// signed_volume groups the terms otherwise).
double metric_volume(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  const Point a = p1 - p0, b = p2 - p0, c = p3 - p0;
  return dot(a, cross(b, c)) / 6.0;
}
}  // namespace

TetQuality tet_quality(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  const Point a = p1 - p0, b = p2 - p0, c = p3 - p0;
  const Point edges[6] = {a, b, c, b - a, c - a, c - b};
  double min2 = kInf, max2 = 0, sum2 = 0;
  std::array<double, 3> l2{};
  for (int i = 0; i < 6; ++i) {
    const double q = dot(edges[i], edges[i]);
    if (i < 3) l2[i] = q;
    min2 = std::min(min2, q);
    max2 = std::max(max2, q);
    sum2 += q;
  }
  const double det = dot(a, cross(b, c));
  const double volume = det / 6.0;
  const double adet = std::fabs(det);
  // Face area vectors (twice the area), face i opposite vertex i, outward when det > 0.
  const Point n[4] = {cross(b - a, c - a), cross(c, b), cross(a, c), cross(b, a)};
  double nl[4];
  double area2 = 0;
  for (int i = 0; i < 4; ++i) area2 += nl[i] = norm(n[i]);
  // Circumcentre relative to p0 is N / (2 det), so R = |N| / (2 |det|).
  const double nN = norm(l2[0] * cross(b, c) + l2[1] * cross(c, a) + l2[2] * cross(a, b));
  const double R = adet > 0 ? nN / (2 * adet) : kInf;
  const double lmin = std::sqrt(min2), lmax = std::sqrt(max2);

  TetQuality q;
  q[Metric::volume] = volume;
  q[Metric::b] = lmin > 0 ? volume / (lmin * lmin * lmin) : 0.0;
  q[Metric::b_normalized] = 6 * kSqrt2 * q[Metric::b];
  // V_ideal = volume of the regular tetrahedron with circumradius R = 8 R^3 / (9 sqrt 3).
  q[Metric::skew] = adet > 0 ? 1 - 9 * kSqrt3 * volume / (8 * R * R * R) : 1.0;
  q[Metric::aspect_ratio] = lmin > 0 ? lmax / lmin : kInf;
  // r = 3|V| / area = |det| / area2; 3r/R = 6 det^2 / (area2 |N|), signed like V.
  q[Metric::radius_ratio] = area2 * nN > 0 ? 6 * det * adet / (area2 * nN) : 0.0;
  q[Metric::radius_edge] = adet > 0 ? R / lmin : kInf;
  q[Metric::mmg_q] = sum2 > 0 ? 72 * kSqrt3 * volume / (sum2 * std::sqrt(sum2)) : 0.0;

  // Dihedral angle at the edge shared by faces k and l: pi minus the angle of
  // their outward normals, by atan2 (accurate near 0 and 180 degrees). The
  // angle falls as the normals' cosine rises, so the cosines pick the pairs
  // of the smallest and the largest, and atan2 runs for those two only (six
  // atan2 a tetrahedron were half of geo-quality's metrics).
  static constexpr int kPairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  const auto dihedral = [&](int pair) {
    const Point& nk = n[kPairs[pair][0]];
    const Point& nl_ = n[kPairs[pair][1]];
    return std::atan2(norm(cross(nk, nl_)), -dot(nk, nl_)) * (180.0 / kPi);
  };
  bool picked = nl[0] > 0 && nl[1] > 0 && nl[2] > 0 && nl[3] > 0;
  int smallest = 0, largest = 0;
  double highest = -kInf, lowest = kInf;
  for (int pair = 0; picked && pair < 6; ++pair) {
    const int k = kPairs[pair][0], l = kPairs[pair][1];
    const double cosine = dot(n[k], n[l]) / (nl[k] * nl[l]);  // of the normals: the angle's is minus this
    if (std::isnan(cosine)) picked = false;                   // overflowing coordinates: every angle, below
    if (cosine > highest) highest = cosine, largest = pair;
    if (cosine < lowest) lowest = cosine, smallest = pair;
  }
  if (picked) {
    q[Metric::min_dihedral] = dihedral(smallest);
    q[Metric::max_dihedral] = dihedral(largest);
  } else {
    // A degenerate face has no normal: its angles count as 0 (atan2(0, -0) would be 180).
    double dmin = kInf, dmax = -kInf;
    for (int pair = 0; pair < 6; ++pair) {
      const double angle = nl[kPairs[pair][0]] > 0 && nl[kPairs[pair][1]] > 0 ? dihedral(pair) : 0.0;
      dmin = std::min(dmin, angle);
      dmax = std::max(dmax, angle);
    }
    q[Metric::min_dihedral] = dmin;
    q[Metric::max_dihedral] = dmax;
  }

  // Face i: the vector from the centroid to the face centroid is (f_i - p_i)/4, so the cosine
  // with the outward normal is the height of p_i over the face over |p_i - f_i|.
  const Point corner[4] = {{0, 0, 0}, a, b, c};
  const Point sum = a + b + c;
  double ortho = kInf;
  for (int i = 0; i < 4; ++i) {
    const double d = norm((1.0 / 3.0) * (4.0 * corner[i] - sum));
    const double cosine = nl[i] > 0 && d > 0 ? std::min(1.0, adet / nl[i] / d) : 0.0;
    ortho = std::min(ortho, cosine);
  }
  q[Metric::orthogonality] = ortho;
  q[Metric::ortho_skew] = 1 - ortho;
  return q;
}

// ---------------------------------------------------------------- the whole mesh

std::string GroupQuality::label() const {
  if (whole_mesh) return "whole mesh";
  return "subdomain " + std::to_string(id) + quoted_name(name);
}

const GroupQuality* QualityReport::find_group(const std::string& subdomain) const {
  for (const GroupQuality& g : subdomains)
    if (!g.name.empty() && g.name == subdomain) return &g;
  int id = 0;
  auto [ptr, ec] = std::from_chars(subdomain.data(), subdomain.data() + subdomain.size(), id);
  if (ec != std::errc() || ptr != subdomain.data() + subdomain.size()) return nullptr;
  for (const GroupQuality& g : subdomains)
    if (g.id == id) return &g;
  return nullptr;
}

namespace {

// Every face of every tetrahedron and every triangle, grouped by its smallest
// vertex (Groups, topology.hpp) and sorted within each group, so the uses of
// one face are adjacent. (One sort of all of them took 0.9 s for 1M
// tetrahedra, more than the metrics; a group is a few dozen uses.) Run after
// the vertex ids are checked.
MeshStructure check_structure(const TetMesh& mesh) {
  MeshStructure s;
  // Use u < 4 n is face u % 4 of tetrahedron u / 4 (opposite that corner),
  // then the triangles.
  const std::size_t tet_uses = 4 * mesh.tetrahedra.size();
  struct FaceUse {
    std::array<std::uint32_t, 3> v;  // sorted
    std::size_t use;
    // Element-wise: std::array's operators go through memcmp, a tenth of this check's time.
    bool operator<(const FaceUse& o) const {
      if (v[0] != o.v[0]) return v[0] < o.v[0];
      if (v[1] != o.v[1]) return v[1] < o.v[1];
      if (v[2] != o.v[2]) return v[2] < o.v[2];
      return use < o.use;
    }
  };
  auto face_use = [&](std::size_t u) {
    std::array<std::uint32_t, 3> v;
    if (u < tet_uses) {
      const Tetrahedron& e = mesh.tetrahedra[u / 4];
      const std::size_t i = u % 4;
      v = {e[(i + 1) & 3], e[(i + 2) & 3], e[(i + 3) & 3]};
    } else {
      v = mesh.triangles[u - tet_uses];
    }
    std::sort(v.begin(), v.end());
    return FaceUse{v, u};
  };
  const std::size_t nv = mesh.vertices.size();
  const Groups by_smallest(nv, tet_uses + mesh.triangles.size(),
                           [&](std::size_t u, const auto& add) { add(face_use(u).v[0]); });

  std::vector<char> used(nv, 0);
  for (const Tetrahedron& e : mesh.tetrahedra)
    for (std::uint32_t v : e) used[v] = 1;
  for (std::size_t v = 0; v < nv; ++v)
    if (!used[v] && s.isolated_vertices++ == 0) s.first_isolated = v;

  auto ref_of = [&](std::size_t u) {
    const std::size_t t = u / 4;
    return t < mesh.tetrahedron_refs.size() ? mesh.tetrahedron_refs[t] : 0;
  };
  s.covered_checked = !mesh.triangles.empty();
  std::size_t first_stray = std::numeric_limits<std::size_t>::max();
  std::vector<FaceUse> group;
  for (std::size_t a = 0; a < nv; ++a) {
    group.clear();
    for (std::size_t u : by_smallest[a]) group.push_back(face_use(u));
    std::sort(group.begin(), group.end());  // a face's tetrahedra before its triangles
    for (std::size_t i = 0; i < group.size();) {
      std::size_t j = i, tets = 0;
      while (j < group.size() && group[j].v[0] == group[i].v[0] && group[j].v[1] == group[i].v[1] &&
             group[j].v[2] == group[i].v[2])
        tets += group[j++].use < tet_uses;
      if (tets > 2) ++s.crowded_faces;
      if (tets == 0) {
        s.stray_triangles += j - i;
        first_stray = std::min(first_stray, group[i].use - tet_uses);
      } else if (s.covered_checked && j - i == tets &&
                 (tets == 1 || (tets == 2 && ref_of(group[i].use) != ref_of(group[i + 1].use)))) {
        ++s.uncovered_faces;
      }
      i = j;
    }
  }
  if (s.stray_triangles > 0) s.first_stray = first_stray;
  return s;
}

}  // namespace

QualityReport compute_quality(const TetMesh& mesh, const QualityOptions& options, const std::string& label) {
  if (options.bins < 1 || options.bins > 1000) throw Error("--bins", "the number of histogram bins must be 1 to 1000");
  const std::size_t n = mesh.tetrahedra.size();
  const std::size_t nv = mesh.vertices.size();
  QualityReport report;
  report.mesh = label;
  report.vertices = nv;
  report.triangles = mesh.triangles.size();

  // Subdomain ids, and each tetrahedron's slot in subdomain order (counting
  // sort), so that each subdomain's values are one contiguous range.
  auto ref_of = [&](std::size_t t) { return t < mesh.tetrahedron_refs.size() ? mesh.tetrahedron_refs[t] : 0; };
  std::vector<int> ids;
  for (std::size_t t = 0; t < n; ++t)
    if (ids.empty() || ids.back() != ref_of(t)) ids.push_back(ref_of(t));  // cheap for sorted refs
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<std::uint32_t> group_of(n);
  std::vector<std::size_t> start(ids.size() + 1, 0);
  for (std::size_t t = 0; t < n; ++t) {
    group_of[t] = static_cast<std::uint32_t>(std::lower_bound(ids.begin(), ids.end(), ref_of(t)) - ids.begin());
    ++start[group_of[t] + 1];
  }
  for (std::size_t g = 0; g < ids.size(); ++g) start[g + 1] += start[g];
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  report.subdomains.resize(ids.size());
  for (std::size_t g = 0; g < ids.size(); ++g) {
    report.subdomains[g].id = ids[g];
    if (auto it = mesh.subdomain_names.find(ids[g]); it != mesh.subdomain_names.end())
      report.subdomains[g].name = it->second;
  }

  for (std::size_t t = 0; t < n; ++t)
    for (std::uint32_t v : mesh.tetrahedra[t])
      if (v >= nv)
        throw Error(label, "tetrahedron " + std::to_string(t + 1) + " refers to vertex " + std::to_string(v + 1) +
                               ", the mesh has " + std::to_string(nv));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t v : mesh.triangles[t])
      if (v >= nv)
        throw Error(label, "triangle " + std::to_string(t + 1) + " refers to vertex " + std::to_string(v + 1) +
                               ", the mesh has " + std::to_string(nv));
  std::vector<std::uint32_t> slot(n);  // each tetrahedron's place in its subdomain's range
  for (std::size_t t = 0; t < n; ++t) slot[t] = static_cast<std::uint32_t>(next[group_of[t]]++);

  // Every metric of every tetrahedron, struct of arrays in subdomain order,
  // and its exact orientation; in parallel, each tetrahedron into its own
  // slots (the same values with any number of threads), in chunks for the
  // progress line. The structure check (one thread) runs beside it.
  std::array<std::unique_ptr<double[]>, kMetricCount> values;
  for (auto& v : values) v.reset(new double[std::max<std::size_t>(n, 1)]);
  std::vector<signed char> orientation(n);
  const auto measure = [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const Tetrahedron& tet = mesh.tetrahedra[t];
      const Point& p0 = mesh.vertices[tet[0]];
      const Point& p1 = mesh.vertices[tet[1]];
      const Point& p2 = mesh.vertices[tet[2]];
      const Point& p3 = mesh.vertices[tet[3]];
      const TetQuality q = tet_quality(p0, p1, p2, p3);
      for (int m = 0; m < kMetricCount; ++m) {
        double x = q.values[m];
        if (std::isnan(x)) x = kMetrics[m].higher_is_better ? -kInf : kInf;  // overflowing coordinates
        values[m][slot[t]] = x;
      }
      orientation[t] =
          static_cast<signed char>(CGAL::orientation(cgal_point(p0), cgal_point(p1), cgal_point(p2), cgal_point(p3)));
    }
  };
  tbb::parallel_invoke([&] { report.structure = check_structure(mesh); },
                       [&] {
                         constexpr std::size_t kChunk = std::size_t{1} << 18;
                         ThrottledProgress shown(options.progress, "metrics", 1);
                         for (std::size_t first = 0; first < n; first += kChunk) {
                           shown.update(first, n);
                           tbb::parallel_for(tbb::blocked_range<std::size_t>(first, std::min(n, first + kChunk), 4096),
                                             measure);
                         }
                       });
  // Volumes summed, and the inverted and flat counted, in tetrahedron order.
  for (std::size_t t = 0; t < n; ++t) {
    const Tetrahedron& tet = mesh.tetrahedra[t];
    const double volume =
        metric_volume(mesh.vertices[tet[0]], mesh.vertices[tet[1]], mesh.vertices[tet[2]], mesh.vertices[tet[3]]);
    GroupQuality& g = report.subdomains[group_of[t]];
    g.volume += volume;
    if (orientation[t] == CGAL::POSITIVE) continue;
    const bool negative = orientation[t] == CGAL::NEGATIVE;
    ++(negative ? g.negative_volumes : g.zero_volumes);
    if (report.bad.size() < options.listed_bad) report.bad.push_back({t, ref_of(t), volume, negative});
  }

  report.whole.whole_mesh = true;
  for (std::size_t g = 0; g < ids.size(); ++g) {
    GroupQuality& q = report.subdomains[g];
    q.tetrahedra = start[g + 1] - start[g];
    report.whole.tetrahedra += q.tetrahedra;
    report.whole.negative_volumes += q.negative_volumes;
    report.whole.zero_volumes += q.zero_volumes;
    report.whole.volume += q.volume;
  }

  // The whole mesh on a copy (selection reorders it), then each subdomain in
  // place; the metrics in parallel, each into its own summaries.
  tbb::enumerable_thread_specific<std::unique_ptr<double[]>> buffers;
  tbb::parallel_for(0, kMetricCount, [&](int m) {
    std::unique_ptr<double[]>& buffer = buffers.local();
    if (!buffer) buffer.reset(new double[std::max<std::size_t>(n, 1)]);
    std::copy(values[m].get(), values[m].get() + n, buffer.get());
    MetricSummary& whole = report.whole.metrics[m];
    whole = summarize(buffer.get(), n, kMetrics[m], options.bins, nullptr, options.percentiles);
    for (std::size_t g = 0; g < ids.size(); ++g)
      report.subdomains[g].metrics[m] =
          ids.size() == 1 ? whole
                          : summarize(values[m].get() + start[g], start[g + 1] - start[g], kMetrics[m], options.bins,
                                      &whole.histogram, options.percentiles);
  });
  return report;
}

double MetricSummary::percentile(double p) const {
  for (const auto& [q, value] : percentiles)
    if (q == p) return value;
  return kNaN;
}

// ---------------------------------------------------------------- verdict

void collect_failures(QualityReport& report) {
  report.failures.clear();
  if (report.whole.tetrahedra == 0) report.failures.push_back(report.mesh + ": the mesh has no tetrahedra");
  auto list_bad = [&](bool negative, std::size_t count) {
    if (count == 0) return;
    std::string first;
    for (const BadTetrahedron& b : report.bad)
      if (b.negative == negative)
        first += (first.empty() ? "" : ", ") + std::to_string(b.index + 1) + " (subdomain " +
                 std::to_string(b.subdomain) + ")";
    report.failures.push_back(report.mesh + ": " + std::to_string(count) + " tetrahedra with " +
                              (negative ? "negative" : "zero") + " volume" +
                              (first.empty() ? "" : "; first: " + first + ", numbered from 1 as in the file"));
  };
  list_bad(true, report.whole.negative_volumes);
  list_bad(false, report.whole.zero_volumes);
  const MeshStructure& s = report.structure;
  if (s.isolated_vertices > 0)
    report.failures.push_back(report.mesh + ": " + std::to_string(s.isolated_vertices) +
                              " vertices are used by no tetrahedron; first: " + std::to_string(s.first_isolated + 1) +
                              ", numbered from 1 as in the file");
  if (s.stray_triangles > 0)
    report.failures.push_back(report.mesh + ": " + std::to_string(s.stray_triangles) +
                              " triangles are not a face of any tetrahedron (FLAC3D face groups must be zone faces); "
                              "first: " +
                              std::to_string(s.first_stray + 1) + ", numbered from 1 as in the file");
  if (s.crowded_faces > 0)
    report.failures.push_back(report.mesh + ": " + std::to_string(s.crowded_faces) +
                              " faces are shared by three or more tetrahedra: the tetrahedra overlap");
  if (report.fidelity) {
    for (const StratumFidelity& s : report.fidelity->strata)
      for (const std::string& f : s.failures)
        report.failures.push_back("stratum " + std::to_string(s.id) + quoted_name(s.name) + ": " + f);
    for (const SurfaceFidelity& s : report.fidelity->surfaces)
      for (const std::string& f : s.failures)
        report.failures.push_back("surface " + std::to_string(s.id) + quoted_name(s.name) + ": " + f);
  }
  for (const RequirementResult& r : report.requirements)
    if (!r.passed) report.failures.push_back("--require '" + r.requirement.text + "': " + r.message);
}

}  // namespace geotet
