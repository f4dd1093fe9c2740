#include "size_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geotet/geometry.hpp"

namespace geotet::detail {

namespace {

// The spacing that puts at most max_nodes nodes on the box (a flat box still
// gets two nodes across), at least min_spacing, and the node counts.
double grid_for(const Point& lo, const Point& hi, std::size_t max_nodes, double min_spacing,
                std::array<std::size_t, 3>& n) {
  const Point extent = hi - lo;
  double volume = 1;
  int dims = 0;
  for (int a = 0; a < 3; ++a)
    if (extent[a] > 0) volume *= extent[a], ++dims;
  double spacing = dims == 0 ? 1 : std::pow(volume / static_cast<double>(max_nodes), 1.0 / dims);
  if (min_spacing > spacing) spacing = min_spacing;
  for (;;) {
    std::size_t total = 1;
    for (int a = 0; a < 3; ++a) {
      n[a] = static_cast<std::size_t>(std::ceil(extent[a] / spacing)) + 1;
      total *= n[a];
    }
    if (total <= max_nodes || !(spacing > 0)) return spacing;
    spacing *= 1.05;
  }
}

}  // namespace

double SizeField::spacing_for(const Point& lo, const Point& hi, std::size_t max_nodes, double min_spacing) {
  std::array<std::size_t, 3> n{};
  return grid_for(lo, hi, max_nodes, min_spacing, n);
}

SizeField::SizeField(const std::vector<Seed>& seeds, const Point& lo, const Point& hi, double rate,
                     std::size_t max_nodes, double min_spacing)
    : lo_(lo) {
  spacing_ = grid_for(lo, hi, max_nodes, min_spacing, n_);
  constexpr float kNone = std::numeric_limits<float>::max();
  value_.assign(n_[0] * n_[1] * n_[2], kNone);

  // Each seed sets the eight nodes around it, as the field would there.
  for (const Seed& s : seeds) {
    std::array<std::size_t, 3> base{};
    for (int a = 0; a < 3; ++a) {
      const double x = std::clamp((s.point[a] - lo_[a]) / spacing_, 0.0, static_cast<double>(n_[a] - 1));
      base[a] = std::min(static_cast<std::size_t>(x), n_[a] > 1 ? n_[a] - 2 : 0);
    }
    for (int c = 0; c < 8; ++c) {
      std::array<std::size_t, 3> node{base[0] + (c & 1), base[1] + ((c >> 1) & 1), base[2] + ((c >> 2) & 1)};
      bool inside = true;
      Point at{};
      for (int a = 0; a < 3; ++a) {
        inside = inside && node[a] < n_[a];
        at[a] = lo_[a] + spacing_ * static_cast<double>(node[a]);
      }
      if (!inside) continue;
      float& v = value_[index(node[0], node[1], node[2])];
      v = std::min(v, static_cast<float>(s.size + rate * distance(at, s.point)));
    }
  }

  // Chamfer propagation: the 13 neighbours before a node in raster order,
  // then the 13 after it in reverse order; twice, for paths that turn.
  std::array<std::array<int, 3>, 13> before{};
  std::array<float, 13> step{};
  int m = 0;
  for (int dk = -1; dk <= 0; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (dk == 0 && (dj > 0 || (dj == 0 && di >= 0))) continue;
        before[m] = {di, dj, dk};
        step[m] = static_cast<float>(rate * spacing_ * std::sqrt(double(di * di + dj * dj + dk * dk)));
        ++m;
      }
  auto relax = [&](std::size_t i, std::size_t j, std::size_t k, int sign) {
    float& v = value_[index(i, j, k)];
    for (int q = 0; q < 13; ++q) {
      const long ii = static_cast<long>(i) + sign * before[q][0];
      const long jj = static_cast<long>(j) + sign * before[q][1];
      const long kk = static_cast<long>(k) + sign * before[q][2];
      if (ii < 0 || jj < 0 || kk < 0 || ii >= static_cast<long>(n_[0]) || jj >= static_cast<long>(n_[1]) ||
          kk >= static_cast<long>(n_[2]))
        continue;
      const float w =
          value_[index(static_cast<std::size_t>(ii), static_cast<std::size_t>(jj), static_cast<std::size_t>(kk))];
      if (w != kNone) v = std::min(v, w + step[q]);
    }
  };
  for (int round = 0; round < 2; ++round) {
    for (std::size_t k = 0; k < n_[2]; ++k)
      for (std::size_t j = 0; j < n_[1]; ++j)
        for (std::size_t i = 0; i < n_[0]; ++i) relax(i, j, k, 1);
    for (std::size_t k = n_[2]; k-- > 0;)
      for (std::size_t j = n_[1]; j-- > 0;)
        for (std::size_t i = n_[0]; i-- > 0;) relax(i, j, k, -1);
  }
}

double SizeField::at(const Point& p) const {
  std::array<std::size_t, 3> base{};
  std::array<double, 3> f{};
  for (int a = 0; a < 3; ++a) {
    const double x = std::clamp((p[a] - lo_[a]) / spacing_, 0.0, static_cast<double>(n_[a] - 1));
    base[a] = std::min(static_cast<std::size_t>(x), n_[a] > 1 ? n_[a] - 2 : 0);
    f[a] = n_[a] > 1 ? x - static_cast<double>(base[a]) : 0;
  }
  double sum = 0;
  for (int c = 0; c < 8; ++c) {
    const std::size_t i = std::min(base[0] + (c & 1), n_[0] - 1);
    const std::size_t j = std::min(base[1] + ((c >> 1) & 1), n_[1] - 1);
    const std::size_t k = std::min(base[2] + ((c >> 2) & 1), n_[2] - 1);
    const double w =
        ((c & 1) ? f[0] : 1 - f[0]) * (((c >> 1) & 1) ? f[1] : 1 - f[1]) * (((c >> 2) & 1) ? f[2] : 1 - f[2]);
    sum += w * value_[index(i, j, k)];
  }
  return sum;
}

}  // namespace geotet::detail
