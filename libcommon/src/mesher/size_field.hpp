// A graded size field: at a point, the smallest of (a seed's size + rate *
// the distance to it) over the seeds, so that sizes grow away from where they
// are small at a bounded rate (a Lipschitz field, the kind Delaunay
// refinement grades well with). Held on a regular grid of at most
// `max_nodes` nodes over a box, filled by chamfer propagation (26
// neighbours, forward and backward raster passes) and read by trilinear
// interpolation: a query costs eight reads, whatever the number of seeds,
// and is safe from any number of threads. CGAL-free.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "geotet/model.hpp"

namespace geotet::detail {

class SizeField {
 public:
  struct Seed {
    Point point;
    double size;
  };
  // Seeds outside [lo, hi] count at their clamped position. The grid is no
  // finer than min_spacing (a field that changes by rate per unit length
  // needs no node closer than a fraction of its smallest values).
  SizeField(const std::vector<Seed>& seeds, const Point& lo, const Point& hi, double rate,
            std::size_t max_nodes = 1u << 21, double min_spacing = 0);
  // The grid spacing the constructor would choose for this box.
  static double spacing_for(const Point& lo, const Point& hi, std::size_t max_nodes = 1u << 21, double min_spacing = 0);
  double at(const Point& p) const;
  double spacing() const { return spacing_; }
  std::array<std::size_t, 3> nodes() const { return {n_[0], n_[1], n_[2]}; }

 private:
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const { return (k * n_[1] + j) * n_[0] + i; }
  Point lo_;
  double spacing_ = 1;
  std::array<std::size_t, 3> n_{1, 1, 1};
  std::vector<float> value_;
};

}  // namespace geotet::detail
