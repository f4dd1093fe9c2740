// The graded size field of --grade: min over seeds of (size + rate * distance),
// held on a grid; checked against that formula computed directly.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include "geotet/geometry.hpp"
#include "mesher/size_field.hpp"

namespace geotet {
namespace {

using detail::SizeField;

double exact(const std::vector<SizeField::Seed>& seeds, double rate, const Point& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const SizeField::Seed& s : seeds) best = std::min(best, s.size + rate * distance(p, s.point));
  return best;
}

TEST(SizeField, FollowsTheLipschitzFormulaWithinTheGridsError) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<SizeField::Seed> seeds;
  for (int i = 0; i < 40; ++i)
    seeds.push_back({Point{100 * unit(random), 50 * unit(random), 20 * unit(random)}, 0.5 + 4 * unit(random)});
  const double rate = 0.3;
  const SizeField field(seeds, {0, 0, 0}, {100, 50, 20}, rate, 200000);
  // Chamfer distances overestimate by at most about 12 percent of the distance
  // (26 neighbours), interpolation errs by the rate times a node spacing.
  const double slack = rate * field.spacing() * 2;
  double worst_over = 0;
  for (int i = 0; i < 2000; ++i) {
    const Point p{100 * unit(random), 50 * unit(random), 20 * unit(random)};
    const double want = exact(seeds, rate, p);
    const double got = field.at(p);
    EXPECT_GE(got, want - slack) << p[0] << " " << p[1] << " " << p[2];
    EXPECT_LE(got, want + 0.12 * (want - 0.5) + slack) << p[0] << " " << p[1] << " " << p[2];
    worst_over = std::max(worst_over, got - want);
  }
  std::cout << "[ field    ] spacing " << field.spacing() << ", worst excess " << worst_over << "\n";
  // At a seed: its own size, within the grid's error.
  EXPECT_NEAR(field.at(seeds[0].point), std::min(seeds[0].size, exact(seeds, rate, seeds[0].point)), slack);
}

TEST(SizeField, KeepsToItsNodeBudgetOnFlatAndEmptyBoxes) {
  const SizeField flat({{Point{0, 0, 0}, 1}}, {0, 0, 0}, {1000, 10, 0}, 0.5, 10000);
  const auto n = flat.nodes();
  EXPECT_LE(n[0] * n[1] * n[2], 10000u);
  EXPECT_EQ(n[2], 1u);
  EXPECT_NEAR(flat.at({500, 5, 0}), 1 + 0.5 * distance(Point{500, 5, 0}, Point{0, 0, 0}), 0.5 * 3 * flat.spacing());
  // No seed: no bound from the field (the stratum's size applies).
  const SizeField none({}, {0, 0, 0}, {1, 1, 1}, 0.5, 1000);
  EXPECT_GT(none.at({0.5, 0.5, 0.5}), 1e30);
}

}  // namespace
}  // namespace geotet
