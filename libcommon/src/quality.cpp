#include "geotet/quality.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <sys/stat.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "geotet/atomic_output.hpp"
#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/text_reader.hpp"
#include "geotet/topology.hpp"

namespace geotet {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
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
constexpr const char* kPaperBandNames[3] = {"<=0.2", ">=0.5", ">0.4"};
constexpr const char* kAnsysBandNames[5] = {"excellent", "good", "fair", "poor", "bad"};
constexpr const char* kCountNames[3] = {"tetrahedra", "negative_volumes", "zero_volumes"};

std::size_t count_of(const GroupQuality& g, Count c) {
  switch (c) {
    case Count::tetrahedra: return g.tetrahedra;
    case Count::negative_volumes: return g.negative_volumes;
    case Count::zero_volumes: return g.zero_volumes;
  }
  return 0;
}

// The smallest of 1, 2, 2.5, 5 times a power of ten that is >= x (x > 0).
double nice_ceiling(double x) {
  if (!(x > 0) || !std::isfinite(x)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= x * (1 - 1e-12)) return m * p;
  return 10 * p;
}

// "%.6g", with "-" for NaN and "inf" for infinities.
std::string num(double v, int digits = 6) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// The shortest text that reads back as the same double (for numbers the user wrote).
std::string shortest(double v) {
  if (!std::isfinite(v)) return num(v);
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string percent(double share) {
  if (std::isnan(share)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f%%", 100.0 * share);
  return buf;
}

std::string quoted_name(const std::string& name) { return name.empty() ? std::string() : " '" + name + "'"; }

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

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

Kernel::Point_3 cgal_point(const Point& p) { return {p[0], p[1], p[2]}; }

}  // namespace

const MetricInfo& metric_info(Metric metric) { return kMetrics[static_cast<int>(metric)]; }
const std::array<MetricInfo, kMetricCount>& all_metrics() { return kMetrics; }
const char* to_string(Stat stat) { return kStatNames[static_cast<int>(stat)]; }

// ---------------------------------------------------------------- one tetrahedron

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

  // Dihedral angle at the edge shared by faces k and l: pi minus the angle of their outward normals.
  static constexpr int kPairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  double dmin = kInf, dmax = -kInf;
  for (const auto& kl : kPairs) {
    const Point& nk = n[kl[0]];
    const Point& nl_ = n[kl[1]];
    // A degenerate face has no normal: its angles count as 0 (atan2(0, -0) would be 180).
    const double angle = nl[kl[0]] > 0 && nl[kl[1]] > 0 ? std::atan2(norm(cross(nk, nl_)), -dot(nk, nl_)) * (180.0 / kPi) : 0.0;
    dmin = std::min(dmin, angle);
    dmax = std::max(dmax, angle);
  }
  q[Metric::min_dihedral] = dmin;
  q[Metric::max_dihedral] = dmax;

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
    bool operator<(const FaceUse& o) const { return v != o.v ? v < o.v : use < o.use; }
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
      while (j < group.size() && group[j].v == group[i].v) tets += group[j++].use < tet_uses;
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
  std::vector<std::uint32_t> slot(n);
  std::vector<std::size_t> start(ids.size() + 1, 0);
  for (std::size_t t = 0; t < n; ++t) {
    slot[t] = static_cast<std::uint32_t>(std::lower_bound(ids.begin(), ids.end(), ref_of(t)) - ids.begin());
    ++start[slot[t] + 1];
  }
  for (std::size_t g = 0; g < ids.size(); ++g) start[g + 1] += start[g];
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  report.subdomains.resize(ids.size());
  for (std::size_t g = 0; g < ids.size(); ++g) {
    report.subdomains[g].id = ids[g];
    if (auto it = mesh.subdomain_names.find(ids[g]); it != mesh.subdomain_names.end()) report.subdomains[g].name = it->second;
  }

  // One pass: every metric of every tetrahedron, struct of arrays in subdomain order.
  std::array<std::unique_ptr<double[]>, kMetricCount> values;
  for (auto& v : values) v.reset(new double[std::max<std::size_t>(n, 1)]);
  ThrottledProgress shown(options.progress, "metrics");
  for (std::size_t t = 0; t < n; ++t) {
    shown.update(t, n);
    const Tetrahedron& tet = mesh.tetrahedra[t];
    for (std::uint32_t v : tet)
      if (v >= nv)
        throw Error(label, "tetrahedron " + std::to_string(t + 1) + " refers to vertex " + std::to_string(v + 1) +
                               ", the mesh has " + std::to_string(nv));
    const Point& p0 = mesh.vertices[tet[0]];
    const Point& p1 = mesh.vertices[tet[1]];
    const Point& p2 = mesh.vertices[tet[2]];
    const Point& p3 = mesh.vertices[tet[3]];
    const TetQuality q = tet_quality(p0, p1, p2, p3);
    GroupQuality& g = report.subdomains[slot[t]];
    const std::size_t i = next[slot[t]]++;
    for (int m = 0; m < kMetricCount; ++m) {
      double x = q.values[m];
      if (std::isnan(x)) x = kMetrics[m].higher_is_better ? -kInf : kInf;  // overflowing coordinates
      values[m][i] = x;
    }
    g.volume += q[Metric::volume];
    const auto sign = CGAL::orientation(cgal_point(p0), cgal_point(p1), cgal_point(p2), cgal_point(p3));
    if (sign == CGAL::POSITIVE) continue;
    ++(sign == CGAL::NEGATIVE ? g.negative_volumes : g.zero_volumes);
    if (report.bad.size() < options.listed_bad) report.bad.push_back({t, ref_of(t), q[Metric::volume], sign == CGAL::NEGATIVE});
  }

  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t v : mesh.triangles[t])
      if (v >= nv)
        throw Error(label, "triangle " + std::to_string(t + 1) + " refers to vertex " + std::to_string(v + 1) +
                               ", the mesh has " + std::to_string(nv));
  report.structure = check_structure(mesh);

  report.whole.whole_mesh = true;
  for (std::size_t g = 0; g < ids.size(); ++g) {
    GroupQuality& q = report.subdomains[g];
    q.tetrahedra = start[g + 1] - start[g];
    report.whole.tetrahedra += q.tetrahedra;
    report.whole.negative_volumes += q.negative_volumes;
    report.whole.zero_volumes += q.zero_volumes;
    report.whole.volume += q.volume;
  }

  // The whole mesh on a copy (selection reorders it), then each subdomain in place.
  std::unique_ptr<double[]> buffer(new double[std::max<std::size_t>(n, 1)]);
  for (int m = 0; m < kMetricCount; ++m) {
    std::copy(values[m].get(), values[m].get() + n, buffer.get());
    MetricSummary& whole = report.whole.metrics[m];
    whole = summarize(buffer.get(), n, kMetrics[m], options.bins, nullptr, options.percentiles);
    for (std::size_t g = 0; g < ids.size(); ++g)
      report.subdomains[g].metrics[m] = ids.size() == 1 ? whole
                                                        : summarize(values[m].get() + start[g], start[g + 1] - start[g],
                                                                    kMetrics[m], options.bins, &whole.histogram,
                                                                    options.percentiles);
  }
  return report;
}

// ---------------------------------------------------------------- requirements

std::string Requirement::subject() const {
  std::string s = subdomain.empty() ? std::string() : subdomain + ":";
  if (is_count) return s + kCountNames[static_cast<int>(count)];
  return s + metric_info(metric).name + "." + stat_text();
}

std::string Requirement::stat_text() const { return percentile >= 0 ? "p" + shortest(percentile) : to_string(stat); }

double MetricSummary::percentile(double p) const {
  for (const auto& [q, value] : percentiles)
    if (q == p) return value;
  return kNaN;
}

Requirement parse_requirement(const std::string& text) {
  const std::string where = "--require '" + text + "'";
  const std::string form =
      "expected [SUBDOMAIN:]METRIC[.STAT] OP NUMBER, e.g. 'min_dihedral>=10' or 'sandstone:skew.p99<0.9', with OP one "
      "of < <= > >= == !=";
  Requirement r;
  r.text = text;
  const auto pos = text.find_first_of("<>=!");
  if (pos == std::string::npos) throw Error(where, "no comparison; " + form);
  std::size_t op_len = 1;
  const char c0 = text[pos];
  const char c1 = pos + 1 < text.size() ? text[pos + 1] : '\0';
  if (c1 == '=') op_len = 2;
  if (c0 == '<') r.op = op_len == 2 ? CompareOp::le : CompareOp::lt;
  else if (c0 == '>') r.op = op_len == 2 ? CompareOp::ge : CompareOp::gt;
  else if (c0 == '=' && op_len == 2) r.op = CompareOp::eq;
  else if (c0 == '!' && op_len == 2) r.op = CompareOp::ne;
  else throw Error(where, "'" + std::string(1, c0) + "' is not a comparison; " + form);

  const std::string_view rhs = trim(std::string_view(text).substr(pos + op_len));
  double number = 0;
  const char* first = rhs.data();
  const char* last = rhs.data() + rhs.size();
  if (first != last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, number);
  if (rhs.empty() || ec != std::errc() || ptr != last || !std::isfinite(number))
    throw Error(where, "expected a finite number after the comparison, found '" + std::string(rhs) + "'; " + form);
  r.number = number;

  std::string_view lhs = trim(std::string_view(text).substr(0, pos));
  if (const auto colon = lhs.rfind(':'); colon != std::string_view::npos) {
    r.subdomain = std::string(trim(lhs.substr(0, colon)));
    if (r.subdomain.empty()) throw Error(where, "empty subdomain before ':'; " + form);
    lhs = trim(lhs.substr(colon + 1));
  }
  std::string_view name = lhs, stat;
  const bool has_stat = lhs.find('.') != std::string_view::npos;
  if (has_stat) {
    name = lhs.substr(0, lhs.find('.'));
    stat = lhs.substr(lhs.find('.') + 1);
  }
  for (int c = 0; c < 3; ++c)
    if (name == kCountNames[c]) {
      if (has_stat) throw Error(where, "'" + std::string(name) + "' is a count and takes no statistic; " + form);
      r.is_count = true;
      r.count = static_cast<Count>(c);
      return r;
    }
  bool found = false;
  for (const MetricInfo& m : kMetrics)
    if (name == m.name) {
      r.metric = m.metric;
      r.stat = m.higher_is_better ? Stat::min : Stat::max;
      found = true;
    }
  if (!found) {
    std::string names;
    for (const MetricInfo& m : kMetrics) names += std::string(names.empty() ? "" : ", ") + m.name;
    throw Error(where, (name.empty() ? std::string("no metric") : "unknown metric '" + std::string(name) + "'") +
                           "; expected one of " + names + ", or a count: tetrahedra, negative_volumes, zero_volumes (" +
                           form + ")");
  }
  if (has_stat) {
    found = false;
    for (int s = 0; s < kStatCount; ++s)
      if (stat == kStatNames[s]) {
        r.stat = static_cast<Stat>(s);
        found = true;
      }
    // Any other percentile: p followed by a number from 0 to 100.
    if (!found && stat.size() > 1 && stat[0] == 'p') {
      double p = -1;
      const auto [end, error] = std::from_chars(stat.data() + 1, stat.data() + stat.size(), p);
      found = error == std::errc() && end == stat.data() + stat.size() && p >= 0 && p <= 100;
      if (found) {
        r.percentile = p;
        // The fixed ones under another spelling ("p5.0", "p50") are those.
        for (const auto& [q, fixed] : {std::pair{1.0, Stat::p1}, {5.0, Stat::p5}, {50.0, Stat::median}, {99.0, Stat::p99}})
          if (p == q) r.stat = fixed, r.percentile = -1;
      }
    }
    if (!found)
      throw Error(where, "unknown statistic '" + std::string(stat) +
                             "'; expected one of min, p1, p5, median, mean, p99, max, or pN for another percentile "
                             "(N from 0 to 100, such as p10 or p97.5)");
  }
  return r;
}

std::vector<Requirement> parse_requirements(const std::vector<std::string>& texts) {
  std::vector<Requirement> out;
  out.reserve(texts.size());
  for (const std::string& t : texts) out.push_back(parse_requirement(t));
  return out;
}

namespace {

const char* op_text(CompareOp op) {
  switch (op) {
    case CompareOp::lt: return "<";
    case CompareOp::le: return "<=";
    case CompareOp::gt: return ">";
    case CompareOp::ge: return ">=";
    case CompareOp::eq: return "==";
    case CompareOp::ne: return "!=";
  }
  return "?";
}

bool compare(double v, CompareOp op, double x) {
  if (std::isnan(v)) return false;
  switch (op) {
    case CompareOp::lt: return v < x;
    case CompareOp::le: return v <= x;
    case CompareOp::gt: return v > x;
    case CompareOp::ge: return v >= x;
    case CompareOp::eq: return v == x;
    case CompareOp::ne: return v != x;
  }
  return false;
}

}  // namespace

std::vector<RequirementResult> evaluate(const std::vector<Requirement>& requirements, const QualityReport& report) {
  std::vector<RequirementResult> results;
  for (const Requirement& r : requirements) {
    const GroupQuality* g = r.subdomain.empty() ? &report.whole : report.find_group(r.subdomain);
    if (!g) {
      std::string have;
      for (const GroupQuality& s : report.subdomains) have += (have.empty() ? "" : ", ") + std::to_string(s.id) + quoted_name(s.name);
      throw Error("--require '" + r.text + "'", "the mesh has no subdomain '" + r.subdomain + "'; it has " +
                                                   (have.empty() ? std::string("none") : have) + " (name or id)");
    }
    RequirementResult res;
    res.requirement = r;
    if (r.is_count) {
      res.value = static_cast<double>(count_of(*g, r.count));
      res.message = std::string(kCountNames[static_cast<int>(r.count)]) + " is " + shortest(res.value);
    } else {
      res.value = r.percentile >= 0 ? (*g)[r.metric].percentile(r.percentile) : (*g)[r.metric].stat(r.stat);
      res.message = std::string(metric_info(r.metric).name) + " " + r.stat_text() + " is " + num(res.value, 10);
      if (g->tetrahedra == 0) res.message += " (no tetrahedra)";
    }
    res.passed = compare(res.value, r.op, r.number);
    res.message += " in the " + g->label() + ", required " + op_text(r.op) + " " + shortest(r.number);
    results.push_back(std::move(res));
  }
  return results;
}

// ---------------------------------------------------------------- fidelity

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
  using Tri = Kernel::Triangle_3;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_triangle_primitive<Kernel, std::vector<Tri>::const_iterator>>>;
  std::vector<Tri> triangles;
  for (const Surface& surface : model.surfaces)
    for (const Part& part : surface.parts)
      for (const Triangle& t : part.triangles) {
        Tri tri(cgal_point(model.vertices[t[0]] - o), cgal_point(model.vertices[t[1]] - o),
                cgal_point(model.vertices[t[2]] - o));
        if (!tri.is_degenerate()) triangles.push_back(tri);
      }
  std::vector<double> dist(mesh.vertices.size(), kNaN);
  if (mesh.triangles.empty()) {
    report.notes.push_back("the mesh has no triangles, so the distance of its boundary and interface to the model was not measured");
  } else if (triangles.empty()) {
    report.notes.push_back("the model has no non-degenerate triangles; distances were not measured");
  } else {
    Tree tree(triangles.begin(), triangles.end());
    tree.accelerate_distance_queries();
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
      dist[v] = std::sqrt(CGAL::to_double(tree.squared_distance(cgal_point(mesh.vertices[v] - o)))) / diagonal;
    };
    measure(surface_vertices.front());  // builds the tree's search structures before the threads share it
    tbb::parallel_for(tbb::blocked_range<std::size_t>(1, surface_vertices.size(), 256),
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

  if (!mesh.triangles.empty()) report.surfaces = surface_fidelity(mesh, model, diagonal, options, report.notes);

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
      if (s.mesh_volume == 0 && n > 0) why = " (the stratum is missing from the mesh)";
      else if (s.model_volume == 0) why = " (the model has no such stratum)";
      s.failures.push_back("mesh volume " + num(s.mesh_volume, 10) + " against " + num(s.model_volume, 10) +
                           " enclosed by the model's surfaces, relative error " + num(s.relative_error, 4) +
                           " exceeds --max-volume-error " + shortest(options.max_volume_error) + why);
    }
    if (s.max_distance > options.max_distance)
      s.failures.push_back("boundary and interface vertices are up to " + num(s.max_distance, 4) +
                           " of the bounding-box diagonal (" + num(report.diagonal) +
                           ") away from the model's surfaces, more than --max-distance " + shortest(options.max_distance));
  }
  return report;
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
        first += (first.empty() ? "" : ", ") + std::to_string(b.index + 1) + " (subdomain " + std::to_string(b.subdomain) + ")";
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
                              "first: " + std::to_string(s.first_stray + 1) + ", numbered from 1 as in the file");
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

// ---------------------------------------------------------------- text

namespace {

std::string pad(const std::string& s, std::size_t width, bool left = false) {
  if (s.size() >= width) return s;
  return left ? s + std::string(width - s.size(), ' ') : std::string(width - s.size(), ' ') + s;
}

void write_group_text(std::ostream& out, const GroupQuality& g) {
  std::string head = g.whole_mesh ? std::string("Whole mesh") : "Subdomain " + std::to_string(g.id) + quoted_name(g.name);
  out << head << ": " << g.tetrahedra << " tetrahedra, volume " << num(g.volume, 10) << ", " << g.negative_volumes
      << " negative, " << g.zero_volumes << " zero\n";
  out << "  " << pad("metric", 15, true);
  for (const char* s : kStatNames) out << pad(s, 12);
  out << pad("ideal", 10) << "\n";
  for (const MetricInfo& m : kMetrics) {
    out << "  " << pad(m.name, 15, true);
    for (double v : g[m.metric].stats) out << pad(num(v), 12);
    out << pad(num(m.ideal, 4), 10) << "\n";
  }
  out << "  " << pad("bands", 15, true);
  for (const char* b : kPaperBandNames) out << pad(b, 9);
  for (const char* b : kAnsysBandNames) out << pad(b, 10);
  out << "\n";
  for (const MetricInfo& m : kMetrics) {
    if (!m.paper_bands && !m.ansys_bands) continue;
    out << "  " << pad(m.name, 15, true);
    for (double s : g[m.metric].paper_bands) out << pad(percent(s), 9);
    for (double s : g[m.metric].ansys_bands) out << pad(percent(s), 10);
    out << "\n";
  }
  out << "\n";
}

void write_histogram_text(std::ostream& out, const MetricInfo& m, const Histogram& h) {
  out << m.name << ": " << m.title << (m.higher_is_better ? " (higher is better" : " (lower is better");
  if (!std::isnan(m.ideal)) out << ", ideal " << num(m.ideal, 4);
  out << ")\n";
  std::size_t top = 0;
  for (std::size_t c : h.counts) top = std::max(top, c);
  const std::size_t bins = h.counts.size();
  const double width = (h.hi - h.lo) / static_cast<double>(bins);
  if (h.below) out << "  " << pad("< " + num(h.lo, 4), 21) << " | " << h.below << "\n";
  for (std::size_t k = 0; k < bins; ++k) {
    const double a = h.lo + width * static_cast<double>(k), b = h.lo + width * static_cast<double>(k + 1);
    std::size_t len = top ? (h.counts[k] * 50 + top / 2) / top : 0;
    if (h.counts[k] && len == 0) len = 1;
    out << "  " << pad(num(a, 4), 9) << " - " << pad(num(b, 4), 9) << " |" << pad(std::string(len, '#'), 50, true) << ' '
        << h.counts[k] << "\n";
  }
  if (h.above) out << "  " << pad("> " + num(h.hi, 4), 21) << " | " << h.above << "\n";
  out << "\n";
}

}  // namespace

void write_quality_text(std::ostream& out, const QualityReport& r) {
  out << "geo-quality report: " << r.mesh << "\n";
  out << r.vertices << " vertices, " << r.triangles << " triangles, " << r.whole.tetrahedra << " tetrahedra in "
      << r.subdomains.size() << " subdomain(s)\n";
  const MeshStructure& st = r.structure;
  out << "Structure: " << st.isolated_vertices << " isolated vertices, " << st.stray_triangles
      << " triangles on no tetrahedron, " << st.crowded_faces << " faces of three or more tetrahedra, ";
  if (st.covered_checked)
    out << st.uncovered_faces << " boundary and interface faces with no triangle"
        << (st.uncovered_faces > 0 ? " (their surfaces' face groups have holes there)" : "") << "\n";
  else
    out << "boundary and interface faces not checked (the mesh has no triangles)\n";
  out << "Percentiles are nearest-rank; b = V/Lmin^3 (regular 0.1179), b_normalized = 6*sqrt(2)*V/Lmin^3 (regular 1); "
         "angles in degrees.\n\n";
  write_group_text(out, r.whole);
  for (const GroupQuality& g : r.subdomains) write_group_text(out, g);

  out << "Histograms (whole mesh, " << (r.whole.metrics[0].histogram.counts.size()) << " bins)\n\n";
  for (const MetricInfo& m : kMetrics) write_histogram_text(out, m, r.whole[m.metric].histogram);

  if (r.fidelity) {
    const FidelityReport& f = *r.fidelity;
    out << "Fidelity against the model (bounding-box diagonal " << num(f.diagonal) << "; limits: volume error "
        << num(f.options.max_volume_error) << ", distance " << num(f.options.max_distance) << " of the diagonal)\n";
    out << "  " << pad("stratum", 24, true) << pad("mesh volume", 15) << pad("model volume", 15) << pad("rel. error", 12)
        << pad("vertices", 10) << pad("max dist", 11) << pad("mean dist", 11) << "  status\n";
    for (const StratumFidelity& s : f.strata) {
      out << "  " << pad(std::to_string(s.id) + quoted_name(s.name), 24, true) << pad(num(s.mesh_volume, 10), 15)
          << pad(num(s.model_volume, 10), 15) << pad(num(s.relative_error, 4), 12) << pad(std::to_string(s.surface_vertices), 10)
          << pad(num(s.max_distance, 4), 11) << pad(num(s.mean_distance, 4), 11) << "  "
          << (s.failures.empty() ? "ok" : "FAIL") << "\n";
    }
    out << "  all surface vertices: " << f.surface_vertices << ", max distance " << num(f.max_distance, 4)
        << ", mean " << num(f.mean_distance, 4) << "\n";
    if (!f.surfaces.empty()) {
      out << "  Surfaces against their own (vertices, centroids, edge midpoints; limit "
          << (f.options.max_surface_distance >= 0 ? num(f.options.max_surface_distance) + " of the diagonal"
                                                  : std::string("none, --max-surface-distance sets one"))
          << ")\n";
      out << "  " << pad("surface", 24, true) << pad("triangles", 10) << pad("max dist", 11) << pad("mean dist", 11)
          << "  " << pad("worst at", 36, true) << "  status\n";
      for (const SurfaceFidelity& s : f.surfaces)
        out << "  " << pad(std::to_string(s.id) + quoted_name(s.name), 24, true) << pad(std::to_string(s.triangles), 10)
            << pad(num(s.max_distance, 4), 11) << pad(num(s.mean_distance, 4), 11) << "  "
            << pad(format_point(s.worst), 36, true) << "  " << (s.failures.empty() ? "ok" : "FAIL") << "\n";
    }
    for (const std::string& note : f.notes) out << "  note: " << note << "\n";
    out << "\n";
  }
  if (!r.requirements.empty()) {
    out << "Requirements\n";
    for (const RequirementResult& q : r.requirements)
      out << "  " << (q.passed ? "ok    " : "FAIL  ") << pad(q.requirement.text, 28, true) << ' ' << q.message << "\n";
    out << "\n";
  }
  out << "Result: " << (r.failures.empty() ? "PASS" : "FAIL") << "\n";
  for (const std::string& f : r.failures) out << "  " << f << "\n";
}

// ---------------------------------------------------------------- JSON

namespace {

// A small streaming JSON writer: objects and arrays nest, numbers keep the
// shortest representation that reads back exactly, non-finite numbers are null.
class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out) : out_(out) {}

  void begin_object() { open('{', false); }
  void end_object() { close('}'); }
  void begin_array(bool one_line = false) { open('[', one_line); }
  void end_array() { close(']'); }
  void key(std::string_view k) {
    item();
    string(k);
    out_ << ": ";
    after_key_ = true;
  }
  void value(double v) {
    item();
    out_ << (std::isfinite(v) ? shortest(v) : std::string("null"));
  }
  void value(std::size_t v) {
    item();
    out_ << v;
  }
  void value(int v) {
    item();
    out_ << v;
  }
  void value(bool v) {
    item();
    out_ << (v ? "true" : "false");
  }
  void value(std::string_view s) {
    item();
    string(s);
  }
  void value(const char* s) { value(std::string_view(s)); }
  void null() {
    item();
    out_ << "null";
  }
  template <typename T>
  void field(std::string_view k, const T& v) {
    key(k);
    value(v);
  }
  // A name, or null when there is none.
  void name_field(std::string_view k, const std::string& name) {
    key(k);
    if (name.empty()) null();
    else value(name);
  }

 private:
  struct Level {
    bool has_items = false;
    bool one_line = false;
  };
  void open(char c, bool one_line) {
    item();
    out_ << c;
    stack_.push_back({false, one_line || (!stack_.empty() && stack_.back().one_line)});
  }
  void close(char c) {
    const Level l = stack_.back();
    stack_.pop_back();
    if (l.has_items && !l.one_line) newline();
    out_ << c;
    if (stack_.empty()) out_ << '\n';
  }
  void item() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (stack_.empty()) return;
    Level& l = stack_.back();
    if (l.has_items) out_ << (l.one_line ? ", " : ",");
    l.has_items = true;
    if (!l.one_line) newline();
  }
  void newline() { out_ << '\n' << std::string(2 * stack_.size(), ' '); }
  void string(std::string_view s) {
    out_ << '"';
    for (char ch : s) {
      const auto u = static_cast<unsigned char>(ch);
      if (ch == '"' || ch == '\\') out_ << '\\' << ch;
      else if (ch == '\n') out_ << "\\n";
      else if (ch == '\t') out_ << "\\t";
      else if (u < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", u);
        out_ << buf;
      } else out_ << ch;
    }
    out_ << '"';
  }

  std::ostream& out_;
  std::vector<Level> stack_;
  bool after_key_ = false;
};

void write_group_json(JsonWriter& j, const GroupQuality& g) {
  j.begin_object();
  if (!g.whole_mesh) j.field("id", g.id);
  j.name_field("name", g.name);
  j.field("tetrahedra", g.tetrahedra);
  j.field("negative_volumes", g.negative_volumes);
  j.field("zero_volumes", g.zero_volumes);
  j.field("volume", g.volume);
  j.key("metrics");
  j.begin_object();
  for (const MetricInfo& m : kMetrics) {
    const MetricSummary& s = g[m.metric];
    j.key(m.name);
    j.begin_object();
    for (int k = 0; k < kStatCount; ++k) j.field(kStatNames[k], s.stats[k]);
    for (const auto& [p, value] : s.percentiles) j.field("p" + shortest(p), value);
    if (m.paper_bands) {
      j.key("bands");
      j.begin_object();
      for (int k = 0; k < 3; ++k) j.field(kPaperBandNames[k], s.paper_bands[k]);
      j.end_object();
    }
    if (m.ansys_bands) {
      j.key("ansys_bands");
      j.begin_object();
      for (int k = 0; k < 5; ++k) j.field(kAnsysBandNames[k], s.ansys_bands[k]);
      j.end_object();
    }
    j.key("histogram");
    j.begin_object();
    j.field("lo", s.histogram.lo);
    j.field("hi", s.histogram.hi);
    j.field("below", s.histogram.below);
    j.field("above", s.histogram.above);
    j.key("counts");
    j.begin_array(true);
    for (std::size_t c : s.histogram.counts) j.value(c);
    j.end_array();
    j.end_object();
    j.end_object();
  }
  j.end_object();
  j.end_object();
}

}  // namespace

namespace {
// "passed" and the "failures" that decide it.
void write_verdict(JsonWriter& j, const std::vector<std::string>& failures) {
  j.field("passed", failures.empty());
  j.key("failures");
  j.begin_array();
  for (const std::string& x : failures) j.value(x);
  j.end_array();
}
}  // namespace

void write_quality_json(std::ostream& out, const QualityReport& r) {
  JsonWriter j(out);
  j.begin_object();
  j.field("tool", "geo-quality");
  j.field("version", GEOTET_VERSION);
  j.field("mesh", r.mesh);
  j.field("vertices", r.vertices);
  j.field("triangles", r.triangles);
  j.field("tetrahedra", r.whole.tetrahedra);
  j.field("passed", r.failures.empty());
  j.key("failures");
  j.begin_array();
  for (const std::string& f : r.failures) j.value(f);
  j.end_array();
  j.key("structure");
  j.begin_object();
  j.field("isolated_vertices", r.structure.isolated_vertices);
  j.field("stray_triangles", r.structure.stray_triangles);
  j.field("crowded_faces", r.structure.crowded_faces);
  j.key("uncovered_faces");
  if (r.structure.covered_checked)
    j.value(r.structure.uncovered_faces);
  else
    j.null();
  j.end_object();
  j.key("metric_definitions");
  j.begin_array();
  for (const MetricInfo& m : kMetrics) {
    j.begin_object();
    j.field("name", m.name);
    j.field("title", m.title);
    j.field("higher_is_better", m.higher_is_better);
    j.field("ideal", m.ideal);
    j.field("default_stat", m.higher_is_better ? "min" : "max");
    j.end_object();
  }
  j.end_array();
  j.key("whole_mesh");
  write_group_json(j, r.whole);
  j.key("subdomains");
  j.begin_array();
  for (const GroupQuality& g : r.subdomains) write_group_json(j, g);
  j.end_array();
  j.key("bad_tetrahedra");
  j.begin_array();
  for (const BadTetrahedron& b : r.bad) {
    j.begin_object();
    j.field("number", b.index + 1);
    j.field("subdomain", b.subdomain);
    j.field("kind", b.negative ? "negative" : "zero");
    j.field("volume", b.volume);
    j.end_object();
  }
  j.end_array();
  if (r.fidelity) {
    const FidelityReport& f = *r.fidelity;
    j.key("fidelity");
    j.begin_object();
    j.field("passed", f.ok());
    j.field("diagonal", f.diagonal);
    j.field("max_volume_error", f.options.max_volume_error);
    j.field("max_distance_limit", f.options.max_distance);
    j.key("max_surface_distance_limit");
    if (f.options.max_surface_distance >= 0) j.value(f.options.max_surface_distance);
    else j.null();
    j.field("surface_vertices", f.surface_vertices);
    j.field("max_distance", f.max_distance);
    j.field("mean_distance", f.mean_distance);
    j.key("notes");
    j.begin_array();
    for (const std::string& note : f.notes) j.value(note);
    j.end_array();
    j.key("strata");
    j.begin_array();
    for (const StratumFidelity& s : f.strata) {
      j.begin_object();
      j.field("id", s.id);
      j.name_field("name", s.name);
      j.field("mesh_volume", s.mesh_volume);
      j.field("model_volume", s.model_volume);
      j.field("relative_error", s.relative_error);
      j.field("surface_vertices", s.surface_vertices);
      j.field("max_distance", s.max_distance);
      j.field("mean_distance", s.mean_distance);
      write_verdict(j, s.failures);
      j.end_object();
    }
    j.end_array();
    j.key("surfaces");
    j.begin_array();
    for (const SurfaceFidelity& s : f.surfaces) {
      j.begin_object();
      j.field("id", s.id);
      j.name_field("name", s.name);
      j.field("triangles", s.triangles);
      j.field("max_distance", s.max_distance);
      j.field("mean_distance", s.mean_distance);
      j.key("worst");
      j.begin_array();
      for (double x : s.worst) j.value(x);
      j.end_array();
      write_verdict(j, s.failures);
      j.end_object();
    }
    j.end_array();
    j.end_object();
  }
  j.key("requirements");
  j.begin_array();
  for (const RequirementResult& q : r.requirements) {
    j.begin_object();
    j.field("expression", q.requirement.text);
    j.field("subject", q.requirement.subject());
    j.field("value", q.value);
    j.field("passed", q.passed);
    j.field("message", q.message);
    j.end_object();
  }
  j.end_array();
  j.end_object();
}

// ---------------------------------------------------------------- SVG

namespace {

std::string fixed(double v, int decimals = 1) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::string quality_svg(const QualityReport& report, Metric metric) {
  const MetricInfo& m = metric_info(metric);
  const MetricSummary& s = report.whole[metric];
  const Histogram& h = s.histogram;
  const double W = 760, H = 460, left = 90, right = 30, top = 78, bottom = 78;
  const double pw = W - left - right, ph = H - top - bottom;
  const std::size_t bins = h.counts.size();
  std::size_t peak = 0;
  for (std::size_t c : h.counts) peak = std::max(peak, c);
  // y axis: a nice step giving at most 6 intervals.
  const double step = nice_ceiling(std::max(1.0, static_cast<double>(peak) / 6.0));
  const double ymax = std::max(step, std::ceil(static_cast<double>(peak) / step) * step);
  auto X = [&](double v) { return left + (v - h.lo) / (h.hi - h.lo) * pw; };
  auto Y = [&](double c) { return top + ph - c / ymax * ph; };

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H
    << "\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\">\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"26\" font-size=\"17\" font-weight=\"bold\" text-anchor=\"middle\">"
    << xml_escape(m.title) << "</text>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"47\" font-size=\"12\" text-anchor=\"middle\">" << xml_escape(report.mesh) << ": "
    << report.whole.tetrahedra << " tetrahedra; min " << num(s.stat(Stat::min), 4) << ", median "
    << num(s.stat(Stat::median), 4) << ", mean " << num(s.stat(Stat::mean), 4) << ", max " << num(s.stat(Stat::max), 4)
    << "</text>\n";
  std::string notes = m.higher_is_better ? "higher is better" : "lower is better";
  if (!std::isnan(m.ideal)) notes += "; ideal " + num(m.ideal, 4);
  if (h.below) notes += "; " + std::to_string(h.below) + " below " + num(h.lo, 4) + " not shown";
  if (h.above) notes += "; " + std::to_string(h.above) + " above " + num(h.hi, 4) + " not shown";
  o << "<text x=\"" << W / 2 << "\" y=\"64\" font-size=\"11\" fill=\"#555\" text-anchor=\"middle\">" << xml_escape(notes)
    << "</text>\n";

  // Grid lines and y ticks.
  for (double c = 0; c <= ymax + step / 2; c += step) {
    const double y = Y(c);
    o << "<line x1=\"" << left << "\" y1=\"" << fixed(y) << "\" x2=\"" << left + pw << "\" y2=\"" << fixed(y)
      << "\" stroke=\"#ddd\" stroke-width=\"1\"/>\n";
    o << "<line x1=\"" << left - 5 << "\" y1=\"" << fixed(y) << "\" x2=\"" << left << "\" y2=\"" << fixed(y)
      << "\" stroke=\"black\"/>\n";
    o << "<text x=\"" << left - 8 << "\" y=\"" << fixed(y + 4) << "\" font-size=\"11\" text-anchor=\"end\">"
      << num(c, 8) << "</text>\n";
  }
  // Bars and their counts.
  const double bw = pw / static_cast<double>(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const std::size_t c = h.counts[k];
    const double x = left + bw * static_cast<double>(k);
    const double y = Y(static_cast<double>(c));
    if (c > 0)
      o << "<rect x=\"" << fixed(x + 0.5) << "\" y=\"" << fixed(y) << "\" width=\"" << fixed(std::max(0.5, bw - 1))
        << "\" height=\"" << fixed(top + ph - y) << "\" fill=\"#4a78b0\" stroke=\"#2c4f7c\" stroke-width=\"0.5\"/>\n";
    if (c > 0) {
      const std::string label = std::to_string(c);
      const double cx = x + bw / 2;
      if (6.0 * static_cast<double>(label.size()) <= bw - 2)
        o << "<text x=\"" << fixed(cx) << "\" y=\"" << fixed(y - 3) << "\" font-size=\"10\" text-anchor=\"middle\">"
          << label << "</text>\n";
      else
        o << "<text x=\"" << fixed(cx + 3.5) << "\" y=\"" << fixed(y - 3) << "\" font-size=\"10\" transform=\"rotate(-90 "
          << fixed(cx + 3.5) << ' ' << fixed(y - 3) << ")\">" << label << "</text>\n";
    }
  }
  // The ideal value, when it is inside the range.
  if (!std::isnan(m.ideal) && m.ideal >= h.lo && m.ideal <= h.hi)
    o << "<line x1=\"" << fixed(X(m.ideal)) << "\" y1=\"" << top << "\" x2=\"" << fixed(X(m.ideal)) << "\" y2=\"" << top + ph
      << "\" stroke=\"#c03030\" stroke-width=\"1.5\" stroke-dasharray=\"5,4\"/>\n"
      << "<text x=\"" << fixed(X(m.ideal) + 4) << "\" y=\"" << top + 12 << "\" font-size=\"10\" fill=\"#c03030\">ideal</text>\n";
  // Axes, x ticks at bin edges (at most about 10 labels).
  o << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left + pw << "\" y2=\"" << top + ph
    << "\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
  o << "<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\"" << top + ph
    << "\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
  std::size_t every = 1;
  while (bins / every > 10) every = every == 1 ? 2 : every == 2 ? 4 : every == 4 ? 5 : every * 2;
  for (std::size_t k = 0; k <= bins; ++k) {
    const double x = left + bw * static_cast<double>(k);
    const bool labelled = k % every == 0 || k == bins;
    o << "<line x1=\"" << fixed(x) << "\" y1=\"" << top + ph << "\" x2=\"" << fixed(x) << "\" y2=\"" << top + ph + (labelled ? 6 : 3)
      << "\" stroke=\"black\"/>\n";
    if (labelled)
      o << "<text x=\"" << fixed(x) << "\" y=\"" << top + ph + 20 << "\" font-size=\"11\" text-anchor=\"middle\">"
        << num(h.lo + (h.hi - h.lo) * static_cast<double>(k) / static_cast<double>(bins), 4) << "</text>\n";
  }
  o << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 22 << "\" font-size=\"13\" text-anchor=\"middle\">" << m.name
    << "</text>\n";
  o << "<text x=\"22\" y=\"" << top + ph / 2 << "\" font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 22 "
    << top + ph / 2 << ")\">number of tetrahedra</text>\n";
  o << "</svg>\n";
  return o.str();
}

void write_quality_svgs(const std::string& dir, const QualityReport& report) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) throw Error(dir, "--plot needs a folder, and this is a file");
  } else if (::mkdir(dir.c_str(), 0777) != 0) {
    throw Error(dir, std::string("cannot create the folder for --plot: ") + std::strerror(errno));
  }
  for (const MetricInfo& m : kMetrics) {
    AtomicOutput out(dir + "/" + m.name + ".svg");
    out.stream() << quality_svg(report, m.metric);
    out.commit();
  }
}

}  // namespace geotet
