#include "geotet/geometry.hpp"

#include <algorithm>

#include "text_format.hpp"

namespace geotet {

double signed_volume(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  const double ax = p1[0] - p0[0], ay = p1[1] - p0[1], az = p1[2] - p0[2];
  const double bx = p2[0] - p0[0], by = p2[1] - p0[1], bz = p2[2] - p0[2];
  const double cx = p3[0] - p0[0], cy = p3[1] - p0[1], cz = p3[2] - p0[2];
  return (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6.0;
}

std::string format_point(const Point& p) {
  return "(" + text_format::format_coordinates(p, 10, text_format::NonFinite::c_style, ", ") + ")";
}

std::optional<Point> segment_plane_point(const Point& s, const Point& t, const Point& a, const Point& b, const Point& c,
                                         double min_sine) {
  const Point normal = area_normal(a, b, c);
  const Point along = t - s;
  const double from_s = dot(normal, s - a), from_t = dot(normal, t - a);
  const double den = from_s - from_t;  // = -dot(normal, along)
  if (!(std::abs(den) > min_sine * norm(normal) * norm(along))) return std::nullopt;
  const Point p = std::abs(from_s) <= std::abs(from_t) ? s + std::clamp(from_s / den, 0.0, 1.0) * along
                                                       : t - std::clamp(-from_t / den, 0.0, 1.0) * along;
  // The slack scales with the triangle's size and place, the same on every
  // axis: a triangle in the plane x = 0 has no extent in x to scale with.
  Point lo, hi;
  double scale = 0;
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::min({a[k], b[k], c[k]}), hi[k] = std::max({a[k], b[k], c[k]});
    scale = std::max({scale, hi[k] - lo[k], std::abs(lo[k]), std::abs(hi[k])});
  }
  const double slack = 1e-9 * scale;
  for (int k = 0; k < 3; ++k)
    if (!(p[k] >= lo[k] - slack && p[k] <= hi[k] + slack)) return std::nullopt;
  return p;
}

}  // namespace geotet
