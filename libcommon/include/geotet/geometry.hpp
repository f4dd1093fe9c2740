// Small vector helpers in double precision. Decisions that must be exact use
// CGAL's predicates instead (orient.cpp, validate.cpp, label.cpp).
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "geotet/model.hpp"

namespace geotet {

inline Point operator-(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Point operator+(const Point& a, const Point& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Point operator*(double s, const Point& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Point& a) { return std::sqrt(dot(a, a)); }
inline double distance(const Point& a, const Point& b) { return norm(a - b); }

// (b-a)x(c-a): twice the area, pointing to the triangle's front side.
inline Point area_normal(const Point& a, const Point& b, const Point& c) { return cross(b - a, c - a); }

// Signed volume of a tetrahedron: det[p1-p0, p2-p0, p3-p0] / 6.
double signed_volume(const Point& p0, const Point& p1, const Point& p2, const Point& p3);

// "(x, y, z)" with 10 significant digits, for messages.
std::string format_point(const Point& p);

// Where on a triangle the closest point to a query lies.
enum class ClosestFeature { face, edge01, edge12, edge20, vertex0, vertex1, vertex2 };

struct ClosestPoint {
  Point point;
  double squared_distance;
  ClosestFeature feature;
};

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection,
// 5.1.5). Inline: the closest-point trees call it for every triangle they reach.
inline ClosestPoint closest_point_on_triangle(const Point& p, const Point& a, const Point& b, const Point& c) {
  auto result = [&p](const Point& q, ClosestFeature f) {
    const Point d = p - q;
    return ClosestPoint{q, dot(d, d), f};
  };
  const Point ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return result(a, ClosestFeature::vertex0);
  const Point bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return result(b, ClosestFeature::vertex1);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return result(a + (d1 / (d1 - d3)) * ab, ClosestFeature::edge01);
  const Point cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return result(c, ClosestFeature::vertex2);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return result(a + (d2 / (d2 - d6)) * ac, ClosestFeature::edge20);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return result(b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), ClosestFeature::edge12);
  const double denom = 1.0 / (va + vb + vc);
  if (!(denom == denom) || denom == 0) return result(a, ClosestFeature::vertex0);  // degenerate triangle
  return result(a + (vb * denom) * ab + (vc * denom) * ac, ClosestFeature::face);
}

// Where segment st crosses the plane of triangle abc (for a segment known to
// meet the triangle), measured from the end nearer to the plane: the far end
// may be 1e20 away (the dual of a flat cell in the mesher), and from there
// the rounding error exceeds the model. Nothing when st is nearly parallel
// to the plane (the sine of their angle under min_sine) or the point falls
// off the triangle's bounding box (with a slack of 1e-9 of its size and
// coordinates): ask an exact construction then.
std::optional<Point> segment_plane_point(const Point& s, const Point& t, const Point& a, const Point& b, const Point& c,
                                         double min_sine = 1e-6);

}  // namespace geotet
