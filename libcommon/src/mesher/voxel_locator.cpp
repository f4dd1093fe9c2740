#include "voxel_locator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "geotet/geometry.hpp"

namespace geotet::detail {

namespace {

constexpr int kUnvisited = INT_MIN + 1;  // clear, not yet reached by the flood fill

}  // namespace

VoxelLocator::VoxelLocator(const std::vector<std::array<Point, 3>>& triangles, const Point& lo, const Point& hi,
                           std::size_t max_voxels, const std::function<int(const Point&)>& classify)
    : lo_(lo) {
  double extent = 0, volume = 1;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, hi[k] - lo[k]);
  if (!(extent > 0) || max_voxels == 0) return;
  for (int k = 0; k < 3; ++k) volume *= std::max(hi[k] - lo[k], extent * 1e-3);
  step_ = std::cbrt(volume / static_cast<double>(max_voxels));
  inverse_step_ = 1 / step_;
  for (int k = 0; k < 3; ++k) n_[k] = std::max(1, static_cast<int>(std::ceil((hi[k] - lo[k]) / step_)));
  // Marks, then provisional piece ids, in ints; the grid keeps 16-bit labels.
  std::vector<int> work(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], kUnvisited);

  // Grown by far more than the rounding of a point's voxel index, so that a
  // point assigned to a clear voxel is inside a box that meets no triangle.
  const double grow = 1e-6 * step_;
  // Triangle ti marks the voxels that its plane meets over its footprint (a
  // few more than the triangle meets: marking too many is safe; on RING A2
  // the exact triangle-box test cleared 0.04 percent more voxels and took
  // three times as long): per column along the axis nearest the normal whose
  // rectangle meets the triangle's projection, the voxels between the plane's
  // lowest and highest points over the column. Without the footprint test
  // (the whole bounding box's columns) a voxel near A2's surfaces listed 19
  // triangles. visit(v) once for each voxel v it marks.
  const auto mark = [&](std::uint32_t ti, auto&& visit) {
    const auto& t = triangles[ti];
    std::array<int, 3> first{}, last{};
    for (int k = 0; k < 3; ++k) {
      const double a = std::min({t[0][k], t[1][k], t[2][k]}), b = std::max({t[0][k], t[1][k], t[2][k]});
      first[k] = std::clamp(static_cast<int>(std::floor((a - grow - lo[k]) * inverse_step_)), 0, n_[k] - 1);
      last[k] = std::clamp(static_cast<int>(std::floor((b + grow - lo[k]) * inverse_step_)), 0, n_[k] - 1);
    }
    const Point normal = cross(t[1] - t[0], t[2] - t[0]);
    int d = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(normal[k]) > std::abs(normal[d])) d = k;
    const int u = (d + 1) % 3, w = (d + 2) % 3;
    if (!(std::abs(normal[d]) > 0)) {
      // Degenerate (geo-validate reports it): all of its box, to be safe.
      for (int k = first[2]; k <= last[2]; ++k)
        for (int j = first[1]; j <= last[1]; ++j)
          for (int i = first[0]; i <= last[0]; ++i) visit(index(i, j, k));
      return;
    }
    // On the plane, x_d = (offset - n_u x_u - n_w x_w) / n_d.
    const double offset = dot(normal, t[0]);
    const double su = -normal[u] / normal[d], sw = -normal[w] / normal[d], s0 = offset / normal[d];
    // Rounding of the plane's heights: relative to the coordinates, far below `grow`.
    const double slack = grow + 1e-12 * (std::abs(s0) + step_);
    // The projection's edges as lines e.x = c, the triangle on the side of
    // e.x >= c (e points inwards).
    std::array<std::array<double, 3>, 3> edges{};  // e_u, e_w, c
    const double turn = normal[d] > 0 ? 1 : -1;    // the projection's orientation
    for (int e = 0; e < 3; ++e) {
      const Point &p = t[e], &q = t[(e + 1) % 3];
      const double eu = -(q[w] - p[w]) * turn, ew = (q[u] - p[u]) * turn;
      edges[e] = {eu, ew, eu * p[u] + ew * p[w]};
    }
    const auto column_meets_triangle = [&](double u0, double u1, double w0, double w1) {
      for (const auto& [eu, ew, c] : edges) {
        const double reach = eu * (eu > 0 ? u1 : u0) + ew * (ew > 0 ? w1 : w0);
        if (reach < c - 1e-12 * (std::abs(c) + (std::abs(eu) + std::abs(ew)) * step_)) return false;
      }
      return true;
    };
    std::array<int, 3> cell{};
    for (int iu = first[u]; iu <= last[u]; ++iu)
      for (int iw = first[w]; iw <= last[w]; ++iw) {
        const double u0 = lo[u] + iu * step_ - grow, u1 = lo[u] + (iu + 1) * step_ + grow;
        const double w0 = lo[w] + iw * step_ - grow, w1 = lo[w] + (iw + 1) * step_ + grow;
        if (!column_meets_triangle(u0, u1, w0, w1)) continue;
        const double hu0 = su * u0, hu1 = su * u1, hw0 = sw * w0, hw1 = sw * w1;
        const double bottom = s0 + std::min(hu0, hu1) + std::min(hw0, hw1) - slack;
        const double top = s0 + std::max(hu0, hu1) + std::max(hw0, hw1) + slack;
        const int k0 = std::max(first[d], static_cast<int>(std::floor((bottom - lo[d]) * inverse_step_)));
        const int k1 = std::min(last[d], static_cast<int>(std::floor((top - lo[d]) * inverse_step_)));
        cell[u] = iu, cell[w] = iw;
        for (int k = k0; k <= k1; ++k) {
          cell[d] = k;
          visit(index(cell[0], cell[1], cell[2]));
        }
      }
  };
  // Two passes: the marks and their count per voxel, then each voxel's
  // triangles, ascending (placed from the last triangle down, at the end of
  // the voxel's range; a triangle marks a voxel once). The ranges are kept
  // for the marked voxels only, found by rank in a bitmap of them: on RING
  // A2's 8 million voxels, 1 MB of bitmap and ranks instead of 32 MB of
  // offsets.
  const auto triangle_count = static_cast<std::uint32_t>(triangles.size());
  {
    std::vector<std::uint32_t> count(work.size(), 0);
    for (std::uint32_t ti = 0; ti < triangle_count; ++ti)
      mark(ti, [&](std::size_t v) {
        work[v] = kUnknown;
        ++count[v];
      });
    near_bits_.assign((work.size() + 63) / 64, 0);
    near_rank_.assign(near_bits_.size(), 0);
    near_first_.assign(1, 0);
    for (std::size_t v = 0; v < work.size(); ++v) {
      if (v % 64 == 0) near_rank_[v / 64] = static_cast<std::uint32_t>(near_first_.size() - 1);
      if (count[v] == 0) continue;
      near_bits_[v / 64] |= std::uint64_t{1} << (v % 64);
      near_first_.push_back(near_first_.back() + count[v]);
    }
  }
  near_triangles_.resize(near_first_.back());
  for (std::uint32_t ti = triangle_count; ti-- > 0;)
    mark(ti, [&](std::size_t v) { near_triangles_[--near_first_[near_rank(v) + 1]] = ti; });
  // near_first_[r + 1] is now where the r-th marked voxel starts.
  near_first_.erase(near_first_.begin());
  near_first_.push_back(static_cast<std::uint32_t>(near_triangles_.size()));

  // The connected pieces of the clear voxels (through faces), in two passes
  // over the grid: provisional ids joined with union-find (a flood fill with
  // a queue took four times as long), then one answer per piece, asked at the
  // centre of its first voxel.
  std::vector<int> parent;
  const auto root = [&parent](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  const std::size_t row = static_cast<std::size_t>(n_[0]), layer = row * static_cast<std::size_t>(n_[1]);
  std::size_t v = 0;
  for (int k = 0; k < n_[2]; ++k)
    for (int j = 0; j < n_[1]; ++j)
      for (int i = 0; i < n_[0]; ++i, ++v) {
        if (work[v] == kUnknown) continue;
        int id = -1;
        const auto join = [&](int other) {
          if (other == kUnknown) return;
          if (id < 0) {
            id = root(other);
            return;
          }
          const int a = root(other);
          if (a != id) {
            // The smaller id stays the root: the same pieces in the same order run after run.
            if (a < id) {
              parent[id] = a;
              id = a;
            } else {
              parent[a] = id;
            }
          }
        };
        if (i > 0) join(work[v - 1]);
        if (j > 0) join(work[v - row]);
        if (k > 0) join(work[v - layer]);
        if (id < 0) {
          id = static_cast<int>(parent.size());
          parent.push_back(id);
        }
        work[v] = id;
      }
  labels_.assign(work.size(), kNear);
  std::vector<int> piece_label(parent.size(), kUnvisited);
  v = 0;
  for (int k = 0; k < n_[2]; ++k)
    for (int j = 0; j < n_[1]; ++j)
      for (int i = 0; i < n_[0]; ++i, ++v) {
        if (work[v] == kUnknown) continue;
        int& label = piece_label[root(work[v])];
        if (label == kUnvisited) {
          label = classify(Point{lo_[0] + (i + 0.5) * step_, lo_[1] + (j + 0.5) * step_, lo_[2] + (k + 0.5) * step_});
          if (label < 0 || label > INT16_MAX) label = kNear;  // not representable: such a piece asks the domain
          ++pieces_;
        }
        if (label == kNear) continue;
        labels_[v] = static_cast<std::int16_t>(label);
        ++clear_;
      }
}

bool VoxelLocator::box_is_clear(const Point& a, const Point& b) const {
  std::array<int, 3> first{}, last{};
  std::size_t count = 1;
  for (int k = 0; k < 3; ++k) {
    const double fa = (std::min(a[k], b[k]) - lo_[k]) * inverse_step_;
    const double fb = (std::max(a[k], b[k]) - lo_[k]) * inverse_step_;
    if (!(fa >= 0 && fb < n_[k])) return false;  // also NaN
    first[k] = static_cast<int>(fa), last[k] = static_cast<int>(fb);
    count *= static_cast<std::size_t>(last[k] - first[k] + 1);
  }
  if (count > kMaxBoxVoxels) return false;
  for (int k = first[2]; k <= last[2]; ++k)
    for (int j = first[1]; j <= last[1]; ++j)
      for (int i = first[0]; i <= last[0]; ++i)
        if (labels_[index(i, j, k)] == kNear) return false;
  return true;
}

// The segment, clipped to the grid, in pieces at most one voxel long along
// each axis; each piece's box of voxels, grown by far more than the rounding
// of the pieces' ends, so that the boxes cover every point of the segment in
// the grid. The triangles are all in the grid, so the part outside it meets
// none.
bool VoxelLocator::candidates(const Point& a, const Point& b, std::vector<std::uint32_t>& out) const {
  if (near_bits_.empty()) return false;
  // In voxel units, clipped to [0, n] on each axis.
  Point p{}, d{};
  for (int k = 0; k < 3; ++k) p[k] = (a[k] - lo_[k]) * inverse_step_, d[k] = (b[k] - lo_[k]) * inverse_step_ - p[k];
  double t0 = 0, t1 = 1;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(p[k]) || !std::isfinite(d[k])) return false;
    constexpr double margin = 1e-6;  // voxels
    const double lo = -margin, hi = n_[k] + margin;
    if (d[k] == 0) {
      if (p[k] < lo || p[k] > hi) {
        out.clear();
        return true;
      }
      continue;
    }
    double ta = (lo - p[k]) / d[k], tb = (hi - p[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  out.clear();
  if (t0 > t1) return true;
  const double span = (t1 - t0) * std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])});
  const auto pieces = static_cast<std::size_t>(std::ceil(span)) + 1;
  if (pieces * 8 > kMaxCandidateVoxels) return false;
  constexpr double grow = 1e-6;  // voxels; the pieces' ends are exact to ~1e-13 of n
  std::size_t last_voxel = SIZE_MAX;
  for (std::size_t i = 0; i < pieces; ++i) {
    const double ta = t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(pieces);
    const double tb = t0 + (t1 - t0) * static_cast<double>(i + 1) / static_cast<double>(pieces);
    std::array<int, 3> first{}, last{};
    for (int k = 0; k < 3; ++k) {
      const double u = p[k] + ta * d[k], w = p[k] + tb * d[k];
      first[k] = std::clamp(static_cast<int>(std::floor(std::min(u, w) - grow)), 0, n_[k] - 1);
      last[k] = std::clamp(static_cast<int>(std::floor(std::max(u, w) + grow)), 0, n_[k] - 1);
    }
    for (int k = first[2]; k <= last[2]; ++k)
      for (int j = first[1]; j <= last[1]; ++j)
        for (int i2 = first[0]; i2 <= last[0]; ++i2) {
          const std::size_t v = index(i2, j, k);
          if (v == last_voxel) continue;
          last_voxel = v;
          if (!(near_bits_[v / 64] >> (v % 64) & 1)) continue;
          const std::size_t r = near_rank(v);
          out.insert(out.end(), near_triangles_.begin() + near_first_[r], near_triangles_.begin() + near_first_[r + 1]);
        }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return true;
}

}  // namespace geotet::detail
