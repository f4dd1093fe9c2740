// The protecting balls of CGAL's feature curves, laid out without CGAL's
// triangulation (mesh_cgal.cpp inserts them; docs/DEVELOPING.md). A template
// over the domain, so that the layout is unit-tested on a domain of straight
// curves without Mesh_3 (test_ball_placement.cpp). The domain needs, as in
// CGAL's MeshDomainWithFeatures_3: Point_3 (x(), y(), z()), Index,
// Corner_index, Curve_index, get_corners, get_curves, index_from_corner_index,
// index_from_curve_index, is_loop, curve_length, construct_point_on_curve.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "geotet/progress.hpp"

namespace geotet::detail {

// CGAL 5.5's rules for protecting balls, as constants of its
// Protect_edges_sizing_field.h (namespace CGAL::Mesh_3::internal; copied,
// so that this header needs no Mesh_3; CgalAdapter.ConstantsMatchCgal55
// compares them with CGAL's).
namespace cgal_ball_rules {
constexpr double kWeightModifier = 0.81;        // weight_modifier: inserted weight = weight * this
constexpr double kMinIntersectionFactor = 0.4;  // min_intersection_factor: neighbours overlap this much
constexpr double kDistanceDivisor = 2.1;        // distance_divisor: refine_balls' shrink of meeting balls
}  // namespace cgal_ball_rules

// Where the placement cannot follow CGAL (the caller then runs CGAL's).
struct PlacementFailed {};
// The run's stop flag was set (a time limit), or the balls passed the vertex
// limit: the layout of curves that run close at a tiny floor can take long.
struct PlacementStopped {
  bool max_vertices = false;
};
// Layouts at most; measured, the testdata and RING models settle in 2 to 11.
constexpr int kPlacementRounds = 12;

template <class Point, class Index>
struct PlacedBall {
  Point center;
  double weight;  // squared radius, before CGAL's weight_modifier
  int dimension;  // 0 corner, 1 curve
  Index index;
  int corner = -1;  // the domain's corner index, for corners
  bool special = false;
};

template <class Point>
double squared_distance_between(const Point& a, const Point& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;  // CGAL's order of operations: the same doubles
}

// The protecting balls of the feature curves, placed without CGAL's
// triangulation. CGAL's Protect_edges_sizing_field inserts them one by one,
// each with a locate, a nearest-power-vertex search and a conflict zone in
// the regular triangulation, and where curves run closer than their size it
// repairs them by removing and reinserting vertices: about 90 us a ball, on
// one core while the others wait (0.39 s of the 2.2 s the faulted bench
// model took on two threads, 4,229 balls). Here the balls are laid out
// along each curve from a size field (the curve's edge size, CGAL's corner
// sizes, caps where balls broke CGAL's rules, growing away from them), the
// rules are checked on the whole layout with a grid, the breaking balls
// cap the field where they stand, and the curves are laid out again until
// nothing breaks. The rules are CGAL's: no inserted ball holds another
// centre, balls that are not neighbours on a curve do not meet (a special
// ball at the floor may), neighbours overlap enough. CGAL's refine_balls
// runs on the result only if a rule still breaks after kPlacementRounds
// (test_ball_placement_cgal.cpp runs it always and requires that it change
// nothing). `Size` is CGAL's edge-size functor: (point, dimension, index).
template <class Domain, class Size>
class BallPlacement {
 public:
  using Point = typename Domain::Point_3;
  using Index = typename Domain::Index;
  using Ball = PlacedBall<Point, Index>;

  BallPlacement(const Domain& domain, const Size& size, double minimal_size, const std::atomic<bool>* stop,
                std::size_t max_balls, LiveCounts* live = nullptr)
      : domain_(domain), size_(size), minimal_size_(minimal_size), stop_(stop), max_balls_(max_balls), live_(live) {}

  // Lays the balls out until CGAL's rules hold or max_rounds; the number
  // of rounds, and whether CGAL's refine_balls would change nothing.
  std::pair<int, bool> place(int max_rounds) {
    find_corners();
    find_curves();
    int round = 1;
    for (;; ++round) {
      layout();
      if (round == max_rounds || !constrain()) break;
    }
    return {round, settled()};
  }

  std::vector<Ball> balls;
  std::vector<std::tuple<std::size_t, std::size_t, typename Domain::Curve_index>> edges;  // neighbours along a curve

 private:
  using Corner_index = typename Domain::Corner_index;
  using Curve_index = typename Domain::Curve_index;
  using Key = std::array<double, 3>;  // a point's coordinates, ordered as CGAL orders points
  static Key key_of(const Point& p) { return Key{p.x(), p.y(), p.z()}; }
  static double square(double x) { return x * x; }

  struct Corner {
    Corner_index id;
    Point point;
    double size;  // the ball's radius before weight_modifier
  };
  struct Curve {
    Curve_index id;
    Index index;
    Point start;
    int start_corner = -1, end_corner = -1;  // into corners_; -1: a loop's own first ball
    bool loop = false;
    double length = 0;
    double size = 0;                              // the edge size asked for
    double first_size = 0;                        // a loop's own first ball
    std::vector<std::pair<double, double>> caps;  // (arc length from start, size at most there)
  };

  // Throws PlacementStopped when the run is to stop or `more` balls would pass the limit.
  void check_stop(std::size_t more) const {
    if (stop_ && stop_->load(std::memory_order_relaxed)) throw PlacementStopped{false};
    if (live_) live_->vertices.store(balls.size(), std::memory_order_relaxed);
    if (max_balls_ != 0 && balls.size() + more >= max_balls_) throw PlacementStopped{true};
  }
  static double inserted_radius(double weight) { return std::sqrt(weight * cgal_ball_rules::kWeightModifier); }
  double query_size(const Point& p, int dimension, Index index) const {
    const double s = size_(p, dimension, index);
    if (!(s > 0)) throw PlacementFailed();  // CGAL's own placement reports it
    return s;
  }
  // A ball on a curve (slot: into curves_) or at a corner (slot: into corners_).
  std::size_t add(const Point& p, double weight, int dimension, Index index, int slot, double arc) {
    balls.push_back(Ball{p, weight, dimension, index, dimension == 0 ? corners_[slot].id : -1});
    ball_curve_.push_back(dimension == 0 ? -1 : slot);
    ball_arc_.push_back(arc);
    ball_corner_.push_back(dimension == 0 ? slot : -1);
    return balls.size() - 1;
  }

  void find_corners() {
    std::vector<std::pair<Corner_index, Point>> corners;
    domain_.get_corners(std::back_inserter(corners));
    // The nearest other corner bounds a corner's ball to a third of its
    // distance (CGAL's insert_corners, which finds it among the corner's
    // Delaunay neighbours): a sweep along x, in corners sorted by x.
    std::vector<std::size_t> by_x(corners.size());
    for (std::size_t i = 0; i < by_x.size(); ++i) by_x[i] = i;
    std::sort(by_x.begin(), by_x.end(),
              [&](std::size_t a, std::size_t b) { return key_of(corners[a].second) < key_of(corners[b].second); });
    std::vector<double> nearest(corners.size(), std::numeric_limits<double>::infinity());  // squared
    for (std::size_t r = 0; r < by_x.size(); ++r) {
      const Point& p = corners[by_x[r]].second;
      double& best = nearest[by_x[r]];
      const auto visit = [&](std::size_t s) {  // false once x alone is too far
        const Point& q = corners[by_x[s]].second;
        if (square(q.x() - p.x()) >= best) return false;
        const double d2 = squared_distance_between(p, q);
        if (d2 > 0) best = std::min(best, d2);  // the same point twice is one vertex for Delaunay
        return true;
      };
      for (std::size_t s = r + 1; s < by_x.size() && visit(s); ++s) {
      }
      for (std::size_t s = r; s-- > 0 && visit(s);) {
      }
    }
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const auto& [corner, p] = corners[i];
      double w = square(query_size(p, 0, domain_.index_from_corner_index(corner)));
      w = std::min(w, nearest[i] / 9);
      corner_at_.emplace(key_of(p), static_cast<int>(corners_.size()));
      corners_.push_back(Corner{corner, p, std::sqrt(w)});
    }
  }

  void find_curves() {
    using Feature = std::tuple<Curve_index, std::pair<Point, Index>, std::pair<Point, Index>>;
    std::vector<Feature> features;
    domain_.get_curves(std::back_inserter(features));
    std::set<Curve_index> seen;
    for (const auto& [id, start, end] : features) {
      if (!seen.insert(id).second) continue;
      Curve c;
      c.id = id;
      c.index = domain_.index_from_curve_index(id);
      c.start = start.first;
      c.loop = domain_.is_loop(id);
      c.length = domain_.curve_length(id);
      c.size = query_size(start.first, 1, c.index);
      const auto corner = [&](const Point& p) {
        const auto it = corner_at_.find(key_of(p));
        return it == corner_at_.end() ? -1 : it->second;
      };
      c.start_corner = corner(start.first);
      c.end_corner = c.loop ? c.start_corner : corner(end.first);
      if (!c.loop && (c.start_corner < 0 || c.end_corner < 0)) throw PlacementFailed();
      if (c.loop && c.start_corner < 0) {
        // As CGAL: a cycle's first ball at most a third of the distance to its middle.
        const Point middle = domain_.construct_point_on_curve(c.start, id, c.length / 2);
        c.first_size =
            std::min(query_size(c.start, 1, start.second), std::sqrt(squared_distance_between(c.start, middle)) / 3);
      }
      if (!(c.length > 0)) throw PlacementFailed();
      curves_.push_back(std::move(c));
    }
  }

  // The size asked for at an arc length: the curve's, or less near a cap
  // or a smaller end ball, growing away from them at kGrowth per unit of
  // length (so that neighbouring balls differ little in size).
  static constexpr double kGrowth = 0.5;
  double size_at(const Curve& c, double arc, double start_size, double end_size) const {
    double s = std::min({c.size, start_size + kGrowth * arc, end_size + kGrowth * (c.length - arc)});
    for (const auto& [at, size] : c.caps) {
      double gap = std::abs(arc - at);
      if (c.loop) gap = std::min(gap, c.length - gap);
      s = std::min(s, size + kGrowth * gap);
    }
    return s;  // may be under the floor: such balls become special, at the floor
  }

  void layout() {
    balls.clear();
    edges.clear();
    edge_arc_.clear();
    ball_curve_.clear();
    ball_arc_.clear();
    ball_corner_.clear();
    corner_ball_.assign(corners_.size(), 0);
    for (std::size_t k = 0; k < corners_.size(); ++k)
      corner_ball_[k] = add(corners_[k].point, square(corners_[k].size), 0,
                            domain_.index_from_corner_index(corners_[k].id), static_cast<int>(k), 0);
    for (std::size_t ci = 0; ci < curves_.size(); ++ci) {
      const Curve& c = curves_[ci];
      const int curve = static_cast<int>(ci);
      const std::size_t vp =
          c.start_corner >= 0 ? corner_ball_[c.start_corner] : add(c.start, square(c.first_size), 1, c.index, curve, 0);
      const std::size_t vq = c.loop ? vp : corner_ball_[c.end_corner];
      check_stop(0);
      sample(vp, vq, curve);
    }
    mark_special();
  }

  // The balls along a curve between its end balls. CGAL's rules, along it:
  // neighbours overlap (the distance under the larger inserted radius plus
  // 0.4 times the smaller: is_sampling_dense_enough), no inserted ball holds
  // a neighbour's centre, and balls two apart do not meet. Centres kSpacing
  // inserted radii apart satisfy all three where the size varies slowly:
  // they are spread by the integral of 1 / spacing, the first and last just
  // outside the end balls. The radii then shrink to fit the gaps they got.
  static constexpr double kSpacing = 1.2;
  static constexpr int kSingleSteps = 16;
  static constexpr double kClear = 1.02;  // a centre this far outside a neighbour's inserted ball
  void sample(std::size_t vp, std::size_t vq, int curve) {
    const Curve& c = curves_[curve];
    const double modifier = std::sqrt(cgal_ball_rules::kWeightModifier);
    const double start_size = std::sqrt(balls[vp].weight), end_size = std::sqrt(balls[vq].weight);
    const double rp = modifier * start_size, rq = modifier * end_size;
    const double length = c.length;
    const auto size_here = [&](double arc) { return size_at(c, arc, start_size, end_size); };
    std::vector<double> at{0.0, length};
    if (length >= rp + rq) {
      const double first = kClear * rp, last = length - kClear * rq;
      // The integral of 1 / spacing from first to last, in steps of a tenth of the spacing.
      const auto spacing = [&](double arc) { return kSpacing * modifier * std::max(size_here(arc), minimal_size_); };
      std::vector<std::pair<double, double>> table{{first, 0.0}};
      double arc = first, integral = 0, g = spacing(first);
      while (arc < last) {
        if (table.size() % 4096 == 0) check_stop(static_cast<std::size_t>(integral));
        const double next = std::min(last, arc + 0.1 * g);
        const double gn = spacing(next);
        integral += (next - arc) * (1 / g + 1 / gn) / 2;
        arc = next;
        g = gn;
        table.emplace_back(arc, integral);
      }
      // As many gaps as the integral says, more while a gap is too wide for
      // the radii at its ends: one more at a time for a while, then an
      // eighth more, so that a curve whose sizes shrink to a tiny floor
      // (thousands of gaps short) takes a few dozen tries, not thousands.
      const int planned = std::max(0, static_cast<int>(std::lround(integral)));
      for (int gaps = planned;; gaps += gaps < planned + kSingleSteps ? 1 : std::max(1, gaps / 8)) {
        check_stop(static_cast<std::size_t>(gaps));
        at.assign({0.0});
        if (gaps == 0) {
          at.push_back((first + last) / 2);
        } else {
          at.push_back(first);
          std::size_t t = 1;
          for (int k = 1; k < gaps; ++k) {
            const double target = integral * k / gaps;
            while (t + 1 < table.size() && table[t].second < target) ++t;
            const auto& [a0, f0] = table[t - 1];
            const auto& [a1, f1] = table[t];
            at.push_back(f1 > f0 ? a0 + (a1 - a0) * (target - f0) / (f1 - f0) : a1);
          }
          at.push_back(last);
        }
        at.push_back(length);
        if (dense(at, rp, rq, modifier, size_here) || gaps >= static_cast<int>(table.size())) break;
      }
    }
    // A cycle needs two balls of its own at least (as in CGAL).
    if (vp == vq && at.size() < 4) at = {0.0, length / 3, 2 * length / 3, length};
    std::size_t prev = vp;
    for (std::size_t i = 1; i + 1 < at.size(); ++i) {
      const double size = fitted_size(at, i, modifier, size_here);
      const std::size_t v = add(point_at(c, at[i]), size * size, 1, c.index, curve, at[i]);
      edges.emplace_back(prev, v, c.id);
      edge_arc_.push_back(at[i] - at[i - 1]);
      prev = v;
    }
    if (prev != vq) {
      edges.emplace_back(prev, vq, c.id);
      edge_arc_.push_back(at[at.size() - 1] - at[at.size() - 2]);
    }
  }

  // The size of the ball at at[i]: the one asked for, or less so that its
  // inserted ball clears its neighbours' centres.
  template <class SizeHere>
  static double fitted_size(const std::vector<double>& at, std::size_t i, double modifier, const SizeHere& size_here) {
    const double fit = std::min(at[i] - at[i - 1], at[i + 1] - at[i]) / (kClear * modifier);
    return std::min(size_here(at[i]), fit);
  }
  // Whether neighbours along the arcs overlap as is_sampling_dense_enough asks (end radii rp, rq).
  template <class SizeHere>
  bool dense(const std::vector<double>& at, double rp, double rq, double modifier, const SizeHere& size_here) const {
    std::vector<double> radius(at.size());
    radius.front() = rp;
    radius.back() = rq;
    for (std::size_t i = 1; i + 1 < at.size(); ++i)
      radius[i] = modifier * std::max(fitted_size(at, i, modifier, size_here), minimal_size_);
    for (std::size_t i = 0; i + 1 < at.size(); ++i) {
      const double big = std::max(radius[i], radius[i + 1]), small = std::min(radius[i], radius[i + 1]);
      if (!(at[i + 1] - at[i] < big + cgal_ball_rules::kMinIntersectionFactor * small)) return false;
    }
    return true;
  }

  Point point_at(const Curve& c, double arc) const {
    return domain_.construct_point_on_curve(c.start, c.id, std::clamp(arc, 0.0, c.length));
  }

  // Pairs of balls closer than twice the larger radius (every pair the
  // rules below can concern), each once. Balls are binned by size (classes
  // a factor 2 apart), each class in a grid of cells twice its largest
  // radius; a ball looks for the larger ones in the 27 cells around it in
  // each class not below its own (one grid for all took seconds on RING A2,
  // where balls at the floor sit among balls 16 times larger).
  template <class Visit>
  void for_near_pairs(Visit&& visit) const {
    if (balls.empty()) return;
    double smallest = std::numeric_limits<double>::infinity();
    for (const Ball& b : balls) smallest = std::min(smallest, std::sqrt(b.weight));
    if (!(smallest > 0)) throw PlacementFailed();
    std::vector<int> size_class(balls.size());
    int classes = 0;
    for (std::size_t b = 0; b < balls.size(); ++b) {
      size_class[b] = static_cast<int>(std::floor(std::log2(std::sqrt(balls[b].weight) / smallest)));
      classes = std::max(classes, size_class[b] + 1);
    }
    using Key = std::array<std::int64_t, 3>;
    std::vector<double> cell(classes, 0);
    for (std::size_t b = 0; b < balls.size(); ++b)
      cell[size_class[b]] = std::max(cell[size_class[b]], 2 * std::sqrt(balls[b].weight));
    const auto key = [&cell](const Point& p, int c) {
      return Key{static_cast<std::int64_t>(std::floor(p.x() / cell[c])),
                 static_cast<std::int64_t>(std::floor(p.y() / cell[c])),
                 static_cast<std::int64_t>(std::floor(p.z() / cell[c]))};
    };
    std::vector<std::map<Key, std::vector<std::size_t>>> grid(classes);
    for (std::size_t b = 0; b < balls.size(); ++b)
      grid[size_class[b]][key(balls[b].center, size_class[b])].push_back(b);
    for (std::size_t a = 0; a < balls.size(); ++a)
      for (int c = size_class[a]; c < classes; ++c) {
        if (grid[c].empty()) continue;
        const Key k = key(balls[a].center, c);
        for (std::int64_t dx = -1; dx <= 1; ++dx)
          for (std::int64_t dy = -1; dy <= 1; ++dy)
            for (std::int64_t dz = -1; dz <= 1; ++dz) {
              const auto it = grid[c].find(Key{k[0] + dx, k[1] + dy, k[2] + dz});
              if (it == grid[c].end()) continue;
              for (std::size_t b : it->second)
                if (c > size_class[a] || b > a)
                  visit(std::min(a, b), std::max(a, b), squared_distance_between(balls[a].center, balls[b].center));
            }
      }
  }

  // CGAL's rules for protecting balls, on this layout: no inserted ball
  // contains another centre (smart_insert_point shrinks the balls to their
  // nearest centre), and two balls that are not neighbours on a curve do not
  // intersect (refine_balls shrinks both to their distance / 2.1; it tests
  // the pairs joined by an edge of the regular triangulation, a subset of
  // these). A ball that breaks one gets that size as a cap where it stands,
  // for the next layout. Balls at the floor are CGAL's "special" balls,
  // which may intersect. False when no cap was added.
  bool constrain() {
    const auto along = neighbour_pairs();
    std::vector<double> cap(balls.size(), std::numeric_limits<double>::infinity());
    for_near_pairs([&](std::size_t a, std::size_t b, double d2) {
      // The inserted balls (radius times 0.9, CGAL's weight_modifier) hold no other centre.
      const double d = std::sqrt(d2);
      cap[a] = std::min(cap[a], d / std::sqrt(cgal_ball_rules::kWeightModifier));
      cap[b] = std::min(cap[b], d / std::sqrt(cgal_ball_rules::kWeightModifier));
      if (!meet_apart(along, a, b, d2)) return;
      const double repair = d / cgal_ball_rules::kDistanceDivisor;
      cap[a] = std::min(cap[a], std::min(repair, inserted_radius(balls[a].weight)));
      cap[b] = std::min(cap[b], std::min(repair, inserted_radius(balls[b].weight)));
    });
    bool added = false;
    for (std::size_t x = 0; x < balls.size(); ++x) {
      const double size = cap[x];
      if (balls[x].special || !(size * size < balls[x].weight * 0.998)) continue;
      if (ball_corner_[x] >= 0) {
        corners_[ball_corner_[x]].size = size;
      } else {
        Curve& c = curves_[ball_curve_[x]];
        if (ball_arc_[x] == 0 && c.start_corner < 0)  // a loop's own first ball
          c.first_size = size;
        else
          c.caps.emplace_back(ball_arc_[x], size);
      }
      added = true;
    }
    for (Curve& c : curves_) prune_caps(c);
    return added;
  }

  // Drops the caps that another one already implies (its size plus the
  // growth over their distance is no larger): size_at's minimum then runs
  // over the few that shape the field.
  static void prune_caps(Curve& c) {
    auto& caps = c.caps;
    std::sort(caps.begin(), caps.end());
    const std::size_t n = caps.size();
    std::vector<double> from_left(n), from_right(n);
    double env = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {  // the field of the caps before i, at i
      if (i > 0) env = std::min(env, caps[i - 1].second) + kGrowth * (caps[i].first - caps[i - 1].first);
      from_left[i] = env;
    }
    env = std::numeric_limits<double>::infinity();
    for (std::size_t i = n; i-- > 0;) {
      if (i + 1 < n) env = std::min(env, caps[i + 1].second) + kGrowth * (caps[i + 1].first - caps[i].first);
      from_right[i] = env;
    }
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (caps[i].second < from_left[i] && caps[i].second <= from_right[i]) caps[kept++] = caps[i];  // one of equals
    caps.resize(kept);
  }

  // Whether CGAL's refine_balls would leave this layout as it is: no two
  // intersecting balls that are not neighbours on a curve (unless both are
  // special), and neighbours on a curve close enough (is_sampling_dense_enough,
  // without its test of the curve's own path).
  bool settled() const {
    const auto along = neighbour_pairs();
    bool ok = true;
    for_near_pairs([&](std::size_t a, std::size_t b, double d2) {
      if (meet_apart(along, a, b, d2)) ok = false;
    });
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const auto& [a, b, curve] = edges[e];
      double ra = inserted_radius(balls[a].weight), rb = inserted_radius(balls[b].weight);
      if (edge_arc_[e] > ra + rb) ok = false;  // CGAL would then test the curve's path
      if (ra < rb) std::swap(ra, rb);
      const double d = std::sqrt(squared_distance_between(balls[a].center, balls[b].center));
      if (!(d < cgal_ball_rules::kMinIntersectionFactor * rb + ra)) ok = false;
    }
    return ok;
  }

  // The neighbours along the curves, as sorted (smaller, larger) pairs.
  std::vector<std::pair<std::size_t, std::size_t>> neighbour_pairs() const {
    std::vector<std::pair<std::size_t, std::size_t>> along;
    along.reserve(edges.size());
    for (const auto& [a, b, curve] : edges) along.emplace_back(std::min(a, b), std::max(a, b));
    std::sort(along.begin(), along.end());
    return along;
  }
  // CGAL's rule that balls a < b, d2 apart squared, break: they meet without
  // being neighbours on a curve, and are not both special.
  bool meet_apart(const std::vector<std::pair<std::size_t, std::size_t>>& along, std::size_t a, std::size_t b,
                  double d2) const {
    if (balls[a].special && balls[b].special) return false;
    if (!(d2 < square(inserted_radius(balls[a].weight) + inserted_radius(balls[b].weight)))) return false;
    return !std::binary_search(along.begin(), along.end(), std::make_pair(a, b));
  }

  // Balls under the floor become CGAL's special balls at the floor.
  void mark_special() {
    const double minimal_weight = minimal_size_ * minimal_size_;
    for (Ball& ball : balls)
      if (ball.weight < minimal_weight) {
        ball.weight = minimal_weight;
        ball.special = true;
      }
  }

  const Domain& domain_;
  Size size_;
  double minimal_size_;
  const std::atomic<bool>* stop_;
  std::size_t max_balls_;  // 0: none
  LiveCounts* live_;       // balls so far, for the progress line; may be null
  std::vector<Corner> corners_;
  std::map<Key, int> corner_at_;
  std::vector<Curve> curves_;
  std::vector<std::size_t> corner_ball_;
  std::vector<int> ball_curve_, ball_corner_;
  std::vector<double> ball_arc_;
  std::vector<double> edge_arc_;  // arc length of each of edges
};

}  // namespace geotet::detail
