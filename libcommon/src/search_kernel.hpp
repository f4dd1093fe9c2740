// A kernel for AABB trees of triangles queried with rays and for closest
// points (spatial.cpp): Epick's answers, faster. Private to the library; tested against Epick by
// test_search_kernel.cpp.
#pragma once

#include <CGAL/Bbox_3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "epick.hpp"
#include "geotet/geometry.hpp"

namespace geotet {

// Epick with faster tests for the tree (a model of AABBGeomTraits).
// - A ray's tests against triangles are not statically filtered in Epick
//   (every one runs in interval arithmetic), nor, where its box test's static
//   filter fails, against boxes; the thickness rays of RING A2 spent 11
//   percent of a one-thread geo-mesh run there. Here the box test only says
//   yes a little more often (a yes costs the box's triangles' tests, never a
//   wrong answer), and the triangle test is made of Epick's exact orientation
//   predicates, with Epick's own test where one of them is zero.
// - A closest-point query on a point of the surfaces (the mesh's surface
//   vertices: the sliver removal's and the fidelity check's queries) tests
//   boxes with a sphere of radius 0, where Epick's static filter gives up and
//   every test runs in intervals. A point and a box need no arithmetic.
// - A closest-point query projects the query on every triangle of the boxes
//   it reaches: Epick does it through the triangle's plane and exact
//   side-of-edge predicates (30 percent of the fidelity check on RING A5,
//   12 percent less with this); here by the triangle's Voronoi regions in
//   doubles (Ericson, Real-Time Collision Detection, 5.1.5), within
//   rounding of Epick's point.
struct SearchKernel : Kernel {
  struct Do_intersect_3 : Kernel::Do_intersect_3 {
    using Kernel::Do_intersect_3::operator();
    // The slab test in doubles, each slab's interval of the ray's parameter
    // widened far beyond its rounding (three roundings, each relative: the
    // difference, the direction, the quotient), so no box that the ray
    // meets is missed.
    bool operator()(const Kernel::Ray_3& ray, const CGAL::Bbox_3& box) const {
      constexpr double widen = 1e-12;
      const Kernel::Point_3 &p = ray.source(), q = ray.second_point();
      double t_enter = 0, t_leave = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        const double d = q[k] - p[k];
        if (d == 0) {  // exactly: the difference of two doubles is 0 only when they are equal
          if (p[k] < box.min(k) || p[k] > box.max(k)) return false;
          continue;
        }
        double t0 = (box.min(k) - p[k]) / d, t1 = (box.max(k) - p[k]) / d;
        if (t0 > t1) std::swap(t0, t1);
        t_enter = std::max(t_enter, t0 - widen * std::abs(t0));
        t_leave = std::min(t_leave, t1 + widen * std::abs(t1));
        if (t_enter > t_leave) return false;
      }
      return true;
    }
    bool operator()(const CGAL::Bbox_3& box, const Kernel::Ray_3& ray) const { return (*this)(ray, box); }
    // The ray from p through q meets triangle abc where the line pq passes
    // through the triangle (orient(p, q, x, y) of the three edges all of one
    // sign s) and p lies on the side of the plane the line leaves (orient(a,
    // b, c, p) = -s).
    bool operator()(const Kernel::Ray_3& ray, const Kernel::Triangle_3& t) const {
      const Kernel::Orientation_3 orient;
      const Kernel::Point_3 &p = ray.source(), q = ray.second_point();
      const CGAL::Orientation ab = orient(p, q, t[0], t[1]), bc = orient(p, q, t[1], t[2]),
                              ca = orient(p, q, t[2], t[0]);
      if (ab != CGAL::ZERO && bc != CGAL::ZERO && ca != CGAL::ZERO) {
        if (ab != bc || bc != ca) return false;
        const CGAL::Orientation side = orient(t[0], t[1], t[2], p);
        if (side != CGAL::ZERO) return side == -ab;
      }
      return Kernel::Do_intersect_3::operator()(ray, t);
    }
    bool operator()(const Kernel::Triangle_3& t, const Kernel::Ray_3& ray) const { return (*this)(ray, t); }
    // The closest-point traversal's test (AABB_traits::Compare_distance).
    bool operator()(const Kernel::Sphere_3& sphere, const CGAL::Bbox_3& box, bool overestimate = false) const {
      if (sphere.squared_radius() == 0) {
        const Kernel::Point_3& c = sphere.center();
        for (int k = 0; k < 3; ++k)
          if (c[k] < box.min(k) || c[k] > box.max(k)) return false;
        return true;
      }
      return Kernel::Do_intersect_3::operator()(sphere, box, overestimate);
    }
    bool operator()(const CGAL::Bbox_3& box, const Kernel::Sphere_3& sphere) const { return (*this)(sphere, box); }
  };
  Do_intersect_3 do_intersect_3_object() const { return {}; }

  struct Construct_projected_point_3 : Kernel::Construct_projected_point_3 {
    using Kernel::Construct_projected_point_3::operator();
    Kernel::Point_3 operator()(const Kernel::Triangle_3& t, const Kernel::Point_3& p) const {
      const auto point = [](const Kernel::Point_3& q) { return Point{q.x(), q.y(), q.z()}; };
      const Point c = closest_point_on_triangle(point(p), point(t[0]), point(t[1]), point(t[2])).point;
      return {c[0], c[1], c[2]};
    }
  };
  Construct_projected_point_3 construct_projected_point_3_object() const { return {}; }
};

}  // namespace geotet
