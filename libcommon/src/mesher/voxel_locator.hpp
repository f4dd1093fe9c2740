// Internal to the mesher: which subdomain a point is in, from a voxel grid,
// for the points away from every surface. CGAL's polyhedral-complex domain
// answers that question (for the circumcentre of every new cell of the
// refinement) by shooting a ray through an AABB tree of all the surfaces'
// triangles; a voxel whose closed box meets no triangle lies inside one
// connected piece of space between the surfaces, so all of it, and every voxel
// joined to it through faces of such voxels, has the subdomain of any one point
// of it. One ray per connected piece then answers all the points in it.
// Near the surfaces each voxel keeps the triangles whose planes meet it, so
// that a short segment there is tested against a few triangles instead of a
// walk down an AABB tree.
#pragma once

#include <array>
#include <climits>
#include <cstdint>
#include <functional>
#include <vector>

#include "geotet/model.hpp"

namespace geotet::detail {

class VoxelLocator {
 public:
  static constexpr int kUnknown = INT_MIN;  // near a surface or outside the grid: ask the domain

  // `classify` is the domain's own answer at a point (0: outside every
  // subdomain); it is called once per connected piece of voxels that meet no
  // triangle. About `max_voxels` voxels cover [lo, hi].
  VoxelLocator(const std::vector<std::array<Point, 3>>& triangles, const Point& lo, const Point& hi,
               std::size_t max_voxels, const std::function<int(const Point&)>& classify);

  // The subdomain at p, or kUnknown.
  int subdomain(double x, double y, double z) const {
    const double fx = (x - lo_[0]) * inverse_step_, fy = (y - lo_[1]) * inverse_step_,
                 fz = (z - lo_[2]) * inverse_step_;
    // Negated comparisons also reject NaN.
    if (!(fx >= 0 && fy >= 0 && fz >= 0 && fx < n_[0] && fy < n_[1] && fz < n_[2])) return kUnknown;
    const std::int16_t label = labels_[index(static_cast<int>(fx), static_cast<int>(fy), static_cast<int>(fz))];
    return label == kNear ? kUnknown : label;
  }

  // Whether the box [a, b] lies in voxels that meet no triangle, so that
  // nothing in it (a segment from a to b) meets a surface; false when unsure
  // (near a surface, outside the grid, or over more than kMaxBoxVoxels).
  bool box_is_clear(const Point& a, const Point& b) const;
  static constexpr std::size_t kMaxBoxVoxels = 512;

  // The triangles (their indices in the constructor's list, ascending, each
  // once) that may meet the segment from a to b: every triangle that meets it
  // is among them. False, with `out` unspecified, when the segment is longer
  // than about kMaxCandidateVoxels / 8 voxels: ask the domain.
  bool candidates(const Point& a, const Point& b, std::vector<std::uint32_t>& out) const;
  static constexpr std::size_t kMaxCandidateVoxels = 2048;

  std::size_t voxels() const { return labels_.size(); }
  std::size_t clear_voxels() const { return clear_; }  // voxels that meet no triangle
  std::size_t pieces() const { return pieces_; }       // connected pieces of them (rays shot)

 private:
  std::size_t index(int i, int j, int k) const { return (static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i; }

  Point lo_{0, 0, 0};
  double step_ = 1, inverse_step_ = 1;
  std::array<int, 3> n_{0, 0, 0};
  static constexpr std::int16_t kNear = INT16_MIN;  // a voxel that meets a triangle
  std::vector<std::int16_t> labels_;                // subdomain, or kNear
  // The voxels that triangles mark (a bit each) and, per 64 voxels, how many
  // are marked before them: a marked voxel's rank among the marked.
  std::vector<std::uint64_t> near_bits_;
  std::vector<std::uint32_t> near_rank_;
  std::size_t near_rank(std::size_t v) const {
    const std::uint64_t below = near_bits_[v / 64] & ((std::uint64_t{1} << (v % 64)) - 1);
    return near_rank_[v / 64] + static_cast<std::size_t>(__builtin_popcountll(below));
  }
  // The triangles of the marked voxel of rank r: near_triangles_[near_first_[r] .. near_first_[r + 1]).
  std::vector<std::uint32_t> near_first_, near_triangles_;
  std::size_t clear_ = 0, pieces_ = 0;
};

}  // namespace geotet::detail
