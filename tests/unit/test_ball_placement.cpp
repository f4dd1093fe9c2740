// The layout of protecting balls (mesher/ball_placement.hpp) on a domain of
// straight and polygonal curves, without Mesh_3: CGAL's rules, checked here
// by brute force over every pair of balls, hold on the settled layout.
// test_ball_placement_cgal.cpp judges the same layout with CGAL's own check.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "mesher/ball_placement.hpp"

namespace {

using geotet::detail::BallPlacement;
using geotet::detail::kPlacementRounds;
using geotet::detail::PlacementStopped;
namespace rules = geotet::detail::cgal_ball_rules;

struct P {
  double px, py, pz;
  double x() const { return px; }
  double y() const { return py; }
  double z() const { return pz; }
};
double dist(const P& a, const P& b) { return std::sqrt(geotet::detail::squared_distance_between(a, b)); }

// Curves as polylines between corners (or closed loops), indices as CGAL's
// for a polyhedral complex: ints, curve i has index i, corner j index j.
class PolylineDomain {
 public:
  using Point_3 = P;
  using Index = int;
  using Corner_index = int;
  using Curve_index = int;

  int add_corner(const P& p) {
    corners_.push_back(p);
    return static_cast<int>(corners_.size()) - 1;
  }
  // A polyline from corner a to corner b through `inner`, or a loop through `inner` when a < 0.
  void add_curve(int a, int b, std::vector<P> inner) {
    Curve c;
    if (a >= 0) c.points.push_back(corners_[a]);
    c.points.insert(c.points.end(), inner.begin(), inner.end());
    if (a >= 0)
      c.points.push_back(corners_[b]);
    else
      c.points.push_back(inner.front());
    c.loop = a < 0;
    curves_.push_back(c);
  }

  template <class Out>
  Out get_corners(Out out) const {
    for (std::size_t i = 0; i < corners_.size(); ++i) *out++ = std::make_pair(static_cast<int>(i), corners_[i]);
    return out;
  }
  template <class Out>
  Out get_curves(Out out) const {
    for (std::size_t i = 0; i < curves_.size(); ++i) {
      const auto& pts = curves_[i].points;
      *out++ = std::make_tuple(static_cast<int>(i), std::make_pair(pts.front(), 0), std::make_pair(pts.back(), 0));
    }
    return out;
  }
  Index index_from_corner_index(Corner_index c) const { return c; }
  Index index_from_curve_index(Curve_index c) const { return c; }
  bool is_loop(Curve_index c) const { return curves_[c].loop; }
  double curve_length(Curve_index c) const {
    double length = 0;
    const auto& pts = curves_[c].points;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) length += dist(pts[i], pts[i + 1]);
    return length;
  }
  // The point `arc` along the curve from its start (the tests start at the front).
  P construct_point_on_curve(const P&, Curve_index c, double arc) const {
    const auto& pts = curves_[c].points;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const double l = dist(pts[i], pts[i + 1]);
      if (arc <= l || i + 2 == pts.size()) {
        const double t = l > 0 ? std::min(1.0, arc / l) : 0;
        return P{pts[i].px + t * (pts[i + 1].px - pts[i].px), pts[i].py + t * (pts[i + 1].py - pts[i].py),
                 pts[i].pz + t * (pts[i + 1].pz - pts[i].pz)};
      }
      arc -= l;
    }
    return pts.back();
  }

 private:
  struct Curve {
    std::vector<P> points;
    bool loop = false;
  };
  std::vector<P> corners_;
  std::vector<Curve> curves_;
};

// CGAL's edge-size functor: (point, dimension, index).
using Size = std::function<double(const P&, int, int)>;
Size uniform(double size) {
  return [size](const P&, int, int) { return size; };
}

double inserted_radius(double weight) { return std::sqrt(weight * rules::kWeightModifier); }

// Every rule of CGAL's protection, over every pair of balls.
template <class Placement>
void expect_cgals_rules(const Placement& placement, const char* label) {
  const auto& balls = placement.balls;
  std::set<std::pair<std::size_t, std::size_t>> neighbours;
  for (const auto& [a, b, curve] : placement.edges) neighbours.emplace(std::min(a, b), std::max(a, b));
  for (std::size_t a = 0; a < balls.size(); ++a)
    for (std::size_t b = a + 1; b < balls.size(); ++b) {
      const double d = dist(balls[a].center, balls[b].center);
      const double ra = inserted_radius(balls[a].weight), rb = inserted_radius(balls[b].weight);
      // No inserted ball holds another centre.
      EXPECT_GE(d, std::max(ra, rb) * (1 - 1e-12)) << label << ": balls " << a << " and " << b;
      const bool along = neighbours.count({a, b}) > 0;
      // Balls that are not neighbours on a curve do not meet, unless both are at the floor.
      if (!along && !(balls[a].special && balls[b].special)) {
        EXPECT_GE(d, ra + rb) << label << ": balls " << a << " and " << b << " meet";
      }
      // Neighbours overlap enough.
      if (along) {
        EXPECT_LT(d, std::max(ra, rb) + rules::kMinIntersectionFactor * std::min(ra, rb))
            << label << ": neighbours " << a << " and " << b << " too far apart";
      }
    }
}

}  // namespace

TEST(BallPlacement, TwoCurvesAtACornerHoldCgalsRules) {
  PolylineDomain domain;
  const int a = domain.add_corner({0, 0, 0}), b = domain.add_corner({10, 0, 0}), c = domain.add_corner({10, 3, 0});
  domain.add_curve(a, b, {});
  domain.add_curve(b, c, {});
  BallPlacement<PolylineDomain, Size> placement(domain, uniform(1.0), 0.01, nullptr, 0);
  const auto [rounds, settled] = placement.place(kPlacementRounds);
  EXPECT_TRUE(settled);
  EXPECT_LE(rounds, kPlacementRounds);
  // 13 units of curve with balls of radius 1 about 1.2 inserted radii apart.
  EXPECT_GT(placement.balls.size(), 10u);
  EXPECT_LT(placement.balls.size(), 40u);
  EXPECT_EQ(placement.edges.size(), placement.balls.size() - 1);  // one chain through three corners
  expect_cgals_rules(placement, "corner");
}

// The nearest other corner bounds a corner's ball to a third of the distance (CGAL's insert_corners).
TEST(BallPlacement, CornerBallsAreAThirdOfTheNearestCorner) {
  PolylineDomain domain;
  const int a = domain.add_corner({0, 0, 0}), b = domain.add_corner({0.6, 0, 0}), c = domain.add_corner({20, 0, 0});
  domain.add_curve(a, b, {});
  domain.add_curve(b, c, {});
  BallPlacement<PolylineDomain, Size> placement(domain, uniform(2.0), 0.001, nullptr, 0);
  EXPECT_TRUE(placement.place(kPlacementRounds).second);
  for (const auto& ball : placement.balls) {
    if (ball.dimension == 0 && ball.corner != c) {
      EXPECT_LE(std::sqrt(ball.weight), 0.6 / 3 + 1e-12);
    }
  }
  expect_cgals_rules(placement, "close corners");
}

// Two curves closer than their size: caps shrink the balls where they run
// close, until no balls of different curves meet.
TEST(BallPlacement, CloseCurvesGetCapsUntilTheRulesHold) {
  PolylineDomain domain;
  const int a = domain.add_corner({0, 0, 0}), b = domain.add_corner({20, 0, 0});
  const int c = domain.add_corner({0, 0.5, 0}), d = domain.add_corner({20, 0.5, 0});
  domain.add_curve(a, b, {});
  domain.add_curve(c, d, {});
  BallPlacement<PolylineDomain, Size> placement(domain, uniform(2.0), 0.01, nullptr, 0);
  const auto [rounds, settled] = placement.place(kPlacementRounds);
  EXPECT_TRUE(settled);
  EXPECT_GT(rounds, 1);  // the first layout breaks the rules
  for (const auto& ball : placement.balls) EXPECT_LT(inserted_radius(ball.weight), 0.5);
  expect_cgals_rules(placement, "close curves");
}

// A closed curve with no corner gets balls of its own (at least three).
TEST(BallPlacement, LoopWithoutCorner) {
  PolylineDomain domain;
  std::vector<P> circle;
  for (int k = 0; k < 64; ++k) circle.push_back({5 * std::cos(k * M_PI / 32), 5 * std::sin(k * M_PI / 32), 0});
  domain.add_curve(-1, -1, circle);
  BallPlacement<PolylineDomain, Size> placement(domain, uniform(1.0), 0.01, nullptr, 0);
  EXPECT_TRUE(placement.place(kPlacementRounds).second);
  EXPECT_GE(placement.balls.size(), 3u);
  EXPECT_EQ(placement.edges.size(), placement.balls.size());  // a closed chain
  expect_cgals_rules(placement, "loop");
}

// Sizes under the floor become CGAL's special balls, at the floor.
TEST(BallPlacement, BallsUnderTheFloorAreSpecial) {
  PolylineDomain domain;
  const int a = domain.add_corner({0, 0, 0}), b = domain.add_corner({1, 0, 0});
  domain.add_curve(a, b, {});
  BallPlacement<PolylineDomain, Size> placement(domain, uniform(0.001), 0.05, nullptr, 0);
  placement.place(kPlacementRounds);
  std::size_t special = 0;
  for (const auto& ball : placement.balls)
    if (ball.special) {
      ++special;
      EXPECT_DOUBLE_EQ(ball.weight, 0.05 * 0.05);
    }
  EXPECT_GT(special, 0u);
}

TEST(BallPlacement, StopsOnTheFlagAndTheBallLimit) {
  PolylineDomain domain;
  const int a = domain.add_corner({0, 0, 0}), b = domain.add_corner({100, 0, 0});
  domain.add_curve(a, b, {});
  std::atomic<bool> stop{true};
  BallPlacement<PolylineDomain, Size> stopped(domain, uniform(0.5), 0.01, &stop, 0);
  try {
    stopped.place(kPlacementRounds);
    ADD_FAILURE() << "the stop flag did not stop the layout";
  } catch (const PlacementStopped& s) {
    EXPECT_FALSE(s.max_vertices);
  }
  BallPlacement<PolylineDomain, Size> limited(domain, uniform(0.5), 0.01, nullptr, 20);
  try {
    limited.place(kPlacementRounds);
    ADD_FAILURE() << "20 balls did not stop a layout of about 190";
  } catch (const PlacementStopped& s) {
    EXPECT_TRUE(s.max_vertices);
  }
}
