// geotet-make-testdata OUTDIR: writes the project's own test models.
//
// Every model is built from its analytic description: each line where two
// surfaces meet (a "junction") is computed once as a polyline of exact 3D
// points and reused by every surface that has it, so the surfaces share the
// vertices along it bit for bit (the complex writer welds equal coordinates).
// Each planar surface is triangulated in a 2D parameterisation by a
// constrained Delaunay triangulation of its border and junction polylines
// (no Steiner points) plus a lattice of interior points, and split into parts
// by the regions between the junction lines.
//
// For each model NAME it writes NAME.gtc (the labelled complex), NAME.seeds
// (a point inside every piece of every stratum) and, for the valid models,
// NAME.volumes (each stratum's volume in closed form). The output is
// deterministic: the same files, byte for byte, on every run.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "geotet/model.hpp"
#include "geotet/model_io.hpp"

namespace {

using geotet::Point;
using geotet::SidePair;
using geotet::SurfaceKind;

// ---------------------------------------------------------------------------
// Small vector helpers.

Point add(const Point& a, const Point& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Point sub(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Point scale(const Point& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Point& a) { return std::sqrt(dot(a, a)); }

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

// ---------------------------------------------------------------------------
// The model being built: surfaces as triangles of 3D points (vertex identity is
// exact coordinate equality, as in the complex), strata, seeds, volumes.

using Tri = std::array<Point, 3>;
using Polyline = std::vector<Point>;

struct PartOut {
  SidePair sides;
  std::vector<Tri> tris;
};

struct SurfaceOut {
  std::string name;
  SurfaceKind kind = SurfaceKind::unknown;
  std::vector<PartOut> parts;
};

struct Stratum {
  int id = 0;
  std::string name;
  std::vector<Point> seeds;  // one per connected piece; the first is the subdomain's seed
  double volume = 0;         // analytic
};

struct Model {
  std::string name;
  bool broken = false;
  bool raw = false;  // surfaces as a modeller exports them: no subdomains, no volumes (geo-conform's input)
  std::vector<Stratum> strata;
  std::vector<SurfaceOut> surfaces;

  int id(const std::string& stratum) const {
    for (const Stratum& s : strata)
      if (s.name == stratum) return s.id;
    fail("no stratum " + stratum);
  }
  SurfaceOut& surface(const std::string& n) {
    for (SurfaceOut& s : surfaces)
      if (s.name == n) return s;
    fail("no surface " + n);
  }
};

// A straight polyline from a to b with n segments; the end points are exactly a and b.
Polyline line_n(const Point& a, const Point& b, int n) {
  Polyline p;
  p.reserve(static_cast<std::size_t>(n) + 1);
  p.push_back(a);
  for (int i = 1; i < n; ++i) p.push_back(add(a, scale(sub(b, a), static_cast<double>(i) / n)));
  p.push_back(b);
  return p;
}

// The same with segments of at most about h.
Polyline line(const Point& a, const Point& b, double h) {
  const double len = norm(sub(b, a));
  return line_n(a, b, std::max(1, static_cast<int>(std::ceil(len / h - 1e-9))));
}

// Straight pieces through the given points, joined into one polyline.
Polyline chain(const std::vector<Point>& corners, double h) {
  Polyline out;
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
    Polyline piece = line(corners[i], corners[i + 1], h);
    out.insert(out.end(), piece.begin() + (i == 0 ? 0 : 1), piece.end());
  }
  return out;
}

// ---------------------------------------------------------------------------
// Triangulating one planar patch.

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
  int region = -1;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Constraints may meet only at their end points: anything else is a bug here.
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;
using P2 = K::Point_2;

struct Patch {
  int iu = 0, iv = 1;                         // the 3D coordinates that parameterise it
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;      // its extent in (u, v), for the interior lattice
  std::function<Point(double, double)> lift;  // (u, v) -> the 3D point of an interior lattice point
  std::vector<Polyline> constraints;          // border and junction polylines (exact 3D points)
  std::function<int(double, double)> part;    // (u, v) in a region -> index of its part in the surface
  Point normal{0, 0, 1};                      // the wanted orientation of the triangles
};

double segment_distance(const P2& p, const P2& a, const P2& b) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p.x() - a.x()) * dx + (p.y() - a.y()) * dy) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a.x() + t * dx - p.x(), ey = a.y() + t * dy - p.y();
  return std::sqrt(ex * ex + ey * ey);
}

void mesh_patch(const Patch& patch, double h, SurfaceOut& out) {
  CDT cdt;
  std::vector<Point> points;  // 3D point of each vertex (its info)
  auto insert = [&](const Point& p) {
    const std::size_t before = cdt.number_of_vertices();
    CDT::Vertex_handle v = cdt.insert(P2(p[patch.iu], p[patch.iv]));
    if (cdt.number_of_vertices() != before) {
      v->info() = static_cast<int>(points.size());
      points.push_back(p);
    } else if (points[static_cast<std::size_t>(v->info())] != p) {
      fail(out.name + ": two different 3D points project to one point of the parameterisation");
    }
    return v;
  };

  std::vector<std::vector<CDT::Vertex_handle>> handles;
  std::vector<std::array<P2, 2>> segments;
  for (const Polyline& pl : patch.constraints) {
    handles.emplace_back();
    for (const Point& p : pl) handles.back().push_back(insert(p));
    for (std::size_t i = 0; i + 1 < pl.size(); ++i)
      segments.push_back({P2(pl[i][patch.iu], pl[i][patch.iv]), P2(pl[i + 1][patch.iu], pl[i + 1][patch.iv])});
  }

  // A triangular lattice of interior points, none nearer than h/2 to a constraint.
  const double row = h * std::sqrt(3.0) / 2.0;
  const int rows = std::max(1, static_cast<int>(std::lround((patch.v1 - patch.v0) / row)));
  const int cols = std::max(1, static_cast<int>(std::lround((patch.u1 - patch.u0) / h)));
  const double dv = (patch.v1 - patch.v0) / rows, du = (patch.u1 - patch.u0) / cols;
  for (int j = 1; j < rows; ++j) {
    const double v = patch.v0 + j * dv;
    for (int i = 0; i <= cols; ++i) {
      const double u = patch.u0 + (i + (j % 2 ? 0.5 : 0.0)) * du;
      if (u <= patch.u0 || u >= patch.u1) continue;
      const P2 q(u, v);
      bool near = false;
      for (const auto& s : segments)
        if (segment_distance(q, s[0], s[1]) < 0.5 * h) {
          near = true;
          break;
        }
      if (near) continue;
      insert(patch.lift(u, v));
    }
  }

  for (const auto& hs : handles)
    for (std::size_t i = 0; i + 1 < hs.size(); ++i) cdt.insert_constraint(hs[i], hs[i + 1]);

  // Regions: faces connected across unconstrained edges. The region of the
  // infinite face is outside the patch.
  int regions = 0;
  auto flood = [&](CDT::Face_handle start, int region) {
    std::deque<CDT::Face_handle> queue{start};
    start->info().region = region;
    while (!queue.empty()) {
      CDT::Face_handle f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        CDT::Face_handle n = f->neighbor(i);
        if (n->info().region == -1 && !cdt.is_constrained(CDT::Edge(f, i))) {
          n->info().region = region;
          queue.push_back(n);
        }
      }
    }
  };
  flood(cdt.infinite_face(), regions++);
  for (CDT::Face_handle f : cdt.all_face_handles())
    if (f->info().region == -1) flood(f, regions++);

  // The part of each region, from its largest face; every face must agree.
  std::vector<int> region_part(static_cast<std::size_t>(regions), -2);
  std::vector<double> region_area(static_cast<std::size_t>(regions), -1.0);
  auto centroid = [](CDT::Face_handle f) {
    return CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
  };
  for (CDT::Face_handle f : cdt.finite_face_handles()) {
    const int r = f->info().region;
    if (r == 0) continue;
    const double area = std::abs(CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
    if (area > region_area[static_cast<std::size_t>(r)]) {
      region_area[static_cast<std::size_t>(r)] = area;
      const P2 c = centroid(f);
      region_part[static_cast<std::size_t>(r)] = patch.part(c.x(), c.y());
    }
  }
  for (CDT::Face_handle f : cdt.finite_face_handles()) {
    const int r = f->info().region;
    if (r == 0) continue;
    const P2 c = centroid(f);
    if (patch.part(c.x(), c.y()) != region_part[static_cast<std::size_t>(r)])
      fail(out.name + ": a region of the triangulation straddles two parts (" + std::to_string(c.x()) + ", " +
           std::to_string(c.y()) + ")");
  }

  // Which way counter-clockwise (u, v) triangles face in 3D.
  const double uc = 0.5 * (patch.u0 + patch.u1), vc = 0.5 * (patch.v0 + patch.v1);
  const Point o = patch.lift(uc, vc);
  const Point n = cross(sub(patch.lift(uc + 1, vc), o), sub(patch.lift(uc, vc + 1), o));
  const bool flip = dot(n, patch.normal) < 0;

  for (CDT::Face_handle f : cdt.finite_face_handles()) {
    const int r = f->info().region;
    if (r == 0) continue;
    const int p = region_part[static_cast<std::size_t>(r)];
    if (p < 0 || static_cast<std::size_t>(p) >= out.parts.size()) fail(out.name + ": a region has no part");
    Tri t{points[static_cast<std::size_t>(f->vertex(0)->info())],
          points[static_cast<std::size_t>(f->vertex(1)->info())],
          points[static_cast<std::size_t>(f->vertex(2)->info())]};
    if (flip) std::swap(t[1], t[2]);
    out.parts[static_cast<std::size_t>(p)].tris.push_back(t);
  }
}

SurfaceOut make_surface(std::string name, SurfaceKind kind, const std::vector<SidePair>& parts) {
  SurfaceOut s;
  s.name = std::move(name);
  s.kind = kind;
  for (const SidePair& sp : parts) s.parts.push_back(PartOut{sp, {}});
  return s;
}

// Lifts for the parameterisations used here.
std::function<Point(double, double)> lift_xy(std::function<double(double, double)> z) {
  return [z](double u, double v) { return Point{u, v, z(u, v)}; };
}
std::function<Point(double, double)> lift_yz(double x) {
  return [x](double u, double v) { return Point{x, u, v}; };
}
std::function<Point(double, double)> lift_xz(double y) {
  return [y](double u, double v) { return Point{u, y, v}; };
}

// ---------------------------------------------------------------------------
// The box [0,100] x [0,80] x [0,60].

constexpr double kX = 100, kY = 80, kZ = 60;

// ---------------------------------------------------------------------------
// layercake (and the base of lens and the broken variants).

struct LayercakeVariant {
  bool with_h2 = true;    // false: lens's two strata
  bool crossing = false;  // broken_crossing
  bool tjunction = false;
  bool hole = false;
  bool selfintersect = false;
  bool gap = false;
};

double h1z(double x, double /*y*/) { return 20 + 0.05 * x; }
double h2z(double /*x*/, double y) { return 40 - 0.03 * y; }

// The volumes of lower (below h1), middle and upper (above h2) in the box.
std::array<double, 3> layercake_volumes() {
  return {80.0 * (20.0 * kX + 0.05 * kX * kX / 2), 20.0 * kX * kY - 0.05 * kY * kX * kX / 2 - 0.03 * kX * kY * kY / 2,
          kX * (20.0 * kY + 0.03 * kY * kY / 2)};
}

// The vertex of a surface nearest (x, y) in plan, among those strictly inside the box's sides.
Point interior_vertex_near(const SurfaceOut& s, double x, double y) {
  Point best{};
  double best_d = std::numeric_limits<double>::infinity();
  for (const PartOut& p : s.parts)
    for (const Tri& t : p.tris)
      for (const Point& q : t) {
        if (q[0] <= 0 || q[0] >= kX || q[1] <= 0 || q[1] >= kY) continue;
        const double d = std::hypot(q[0] - x, q[1] - y);
        if (d < best_d) best_d = d, best = q;
      }
  return best;
}

Model layercake(const std::string& name, const LayercakeVariant& var, double h) {
  Model m;
  m.name = name;
  m.broken = var.crossing || var.tjunction || var.hole || var.selfintersect || var.gap;
  if (var.with_h2) {
    const std::array<double, 3> v = layercake_volumes();
    m.strata = {
        {1, "lower", {{50, 40, 10}}, v[0]}, {2, "middle", {{50, 40, 30}}, v[1]}, {3, "upper", {{50, 40, 50}}, v[2]}};
  } else {
    // The lens: a hexagonal bipyramid, radius 15, apexes 4 above and below.
    const double hexagon = 1.5 * std::sqrt(3.0) * 15.0 * 15.0;
    const double lens = hexagon * 8.0 / 3.0;
    m.strata = {{1, "lower", {{50, 40, 10}}, 80.0 * (20.0 * kX + 0.05 * kX * kX / 2)},
                {2, "upper", {{50, 40, 52}}, kX * kY * kZ - 80.0 * (20.0 * kX + 0.05 * kX * kX / 2) - lens},
                {3, "lens", {{50, 40, 40}}, lens}};
  }
  const int lower = 1, middle = 2, upper = var.with_h2 ? 3 : 2;

  // Corners of the box and of the horizons on its vertical edges.
  auto B = [](double x, double y, double z) { return Point{x, y, z}; };
  auto H1 = [](double x, double y) { return Point{x, y, h1z(x, y)}; };
  auto H2 = [](double x, double y) { return Point{x, y, h2z(x, y)}; };
  auto vertical = [&](double x, double y) {
    std::vector<Point> c{B(x, y, 0), H1(x, y)};
    if (var.with_h2) c.push_back(H2(x, y));
    c.push_back(B(x, y, kZ));
    return chain(c, h);
  };
  const Polyline v00 = vertical(0, 0), v10 = vertical(kX, 0), v01 = vertical(0, kY), v11 = vertical(kX, kY);
  const Polyline bS = line(B(0, 0, 0), B(kX, 0, 0), h), bN = line(B(0, kY, 0), B(kX, kY, 0), h);
  const Polyline bW = line(B(0, 0, 0), B(0, kY, 0), h), bE = line(B(kX, 0, 0), B(kX, kY, 0), h);
  const Polyline tS = line(B(0, 0, kZ), B(kX, 0, kZ), h), tN = line(B(0, kY, kZ), B(kX, kY, kZ), h);
  const Polyline tW = line(B(0, 0, kZ), B(0, kY, kZ), h), tE = line(B(kX, 0, kZ), B(kX, kY, kZ), h);
  const Polyline h1S = line(H1(0, 0), H1(kX, 0), h), h1N = line(H1(0, kY), H1(kX, kY), h);
  const Polyline h1W = line(H1(0, 0), H1(0, kY), h), h1E = line(H1(kX, 0), H1(kX, kY), h);
  const Polyline h2S = line(H2(0, 0), H2(kX, 0), h), h2N = line(H2(0, kY), H2(kX, kY), h);
  const Polyline h2W = line(H2(0, 0), H2(0, kY), h), h2E = line(H2(kX, 0), H2(kX, kY), h);

  // broken_tjunction: the west wall's copy of the h1 line misses its middle vertex.
  Polyline h1W_west = h1W;
  if (var.tjunction) h1W_west.erase(h1W_west.begin() + static_cast<std::ptrdiff_t>(h1W_west.size() / 2));
  // broken_gap: h1's own copy of its east border moved 1e-4 into the box (the corners stay).
  Polyline h1E_h1 = h1E;
  if (var.gap)
    for (std::size_t i = 1; i + 1 < h1E_h1.size(); ++i) h1E_h1[i] = H1(kX - 1e-4, h1E_h1[i][1]);

  auto rect_xy = [&](std::function<double(double, double)> z, std::vector<Polyline> c) {
    Patch p;
    p.iu = 0, p.iv = 1, p.u0 = 0, p.u1 = kX, p.v0 = 0, p.v1 = kY;
    p.lift = lift_xy(std::move(z));
    p.constraints = std::move(c);
    p.part = [](double, double) { return 0; };
    return p;
  };

  // Horizons, normals up.
  {
    SurfaceOut s = make_surface("h1", SurfaceKind::horizon, {{middle, lower}});
    if (!var.with_h2) s.parts[0].sides = {upper, lower};
    mesh_patch(rect_xy(h1z, {h1S, h1N, h1W, h1E_h1}), h, s);
    m.surfaces.push_back(std::move(s));
  }
  if (var.with_h2) {
    SurfaceOut s = make_surface("h2", SurfaceKind::horizon, {{upper, middle}});
    mesh_patch(rect_xy(h2z, {h2S, h2N, h2W, h2E}), h, s);
    m.surfaces.push_back(std::move(s));
  }
  // Bottom and top, normals out of the box.
  {
    SurfaceOut s = make_surface("bottom", SurfaceKind::boundary, {{0, lower}});
    Patch p = rect_xy([](double, double) { return 0.0; }, {bS, bN, bW, bE});
    p.normal = {0, 0, -1};
    mesh_patch(p, h, s);
    m.surfaces.push_back(std::move(s));
  }
  {
    SurfaceOut s = make_surface("top", SurfaceKind::boundary, {{0, upper}});
    mesh_patch(rect_xy([](double, double) { return kZ; }, {tS, tN, tW, tE}), h, s);
    m.surfaces.push_back(std::move(s));
  }
  // Walls: one part per stratum, normals out of the box.
  std::vector<SidePair> wall_parts{{0, lower}, {0, middle}};
  if (var.with_h2) wall_parts.push_back({0, upper});
  auto stratum_part = [&](double x, double y, double z) {
    if (z < h1z(x, y)) return 0;
    if (!var.with_h2 || z < h2z(x, y)) return 1;
    return 2;
  };
  auto wall = [&](const std::string& wname, bool along_x, double at, Point normal, std::vector<Polyline> c) {
    SurfaceOut s = make_surface(wname, SurfaceKind::boundary, wall_parts);
    Patch p;
    if (along_x) {  // y = at, parameterised by (x, z)
      p.iu = 0, p.iv = 2, p.u0 = 0, p.u1 = kX, p.lift = lift_xz(at);
      p.part = [=](double u, double v) { return stratum_part(u, at, v); };
    } else {  // x = at, parameterised by (y, z)
      p.iu = 1, p.iv = 2, p.u0 = 0, p.u1 = kY, p.lift = lift_yz(at);
      p.part = [=](double u, double v) { return stratum_part(at, u, v); };
    }
    p.v0 = 0, p.v1 = kZ, p.normal = normal;
    p.constraints = std::move(c);
    mesh_patch(p, h, s);
    m.surfaces.push_back(std::move(s));
  };
  auto with_h2 = [&](std::vector<Polyline> c, const Polyline& l2) {
    if (var.with_h2) c.push_back(l2);
    return c;
  };
  wall("west", false, 0, {-1, 0, 0}, with_h2({bW, tW, v00, v01, h1W_west}, h2W));
  wall("east", false, kX, {1, 0, 0}, with_h2({bE, tE, v10, v11, h1E}, h2E));
  wall("south", true, 0, {0, -1, 0}, with_h2({bS, tS, v00, v10, h1S}, h2S));
  wall("north", true, kY, {0, 1, 0}, with_h2({bN, tN, v01, v11, h1N}, h2N));

  if (var.crossing) {
    // A tilted patch over [30,70] x [20,60] that passes through h1 along x = 54 - 0.1 y.
    auto cz = [](double x, double y) { return 22.5 + 0.25 * (x - 50) + 0.02 * (y - 40); };
    auto C = [&](double x, double y) { return Point{x, y, cz(x, y)}; };
    SurfaceOut s = make_surface("crossing", SurfaceKind::unknown, {{-1, -1}});
    Patch p;
    p.iu = 0, p.iv = 1, p.u0 = 30, p.u1 = 70, p.v0 = 20, p.v1 = 60;
    p.lift = lift_xy(cz);
    p.constraints = {line(C(30, 20), C(70, 20), h), line(C(70, 20), C(70, 60), h), line(C(70, 60), C(30, 60), h),
                     line(C(30, 60), C(30, 20), h)};
    p.part = [](double, double) { return 0; };
    mesh_patch(p, h, s);
    m.surfaces.push_back(std::move(s));
  }

  if (var.hole) {
    // Remove the triangles around h1's vertex nearest the middle of the box.
    SurfaceOut& s = m.surface("h1");
    const Point c = interior_vertex_near(s, 50, 40);
    auto& tris = s.parts[0].tris;
    tris.erase(
        std::remove_if(tris.begin(), tris.end(), [&](const Tri& t) { return t[0] == c || t[1] == c || t[2] == c; }),
        tris.end());
  }

  if (var.selfintersect) {
    // Fold h2: a vertex v and its neighbour u with the largest x both move 4h
    // towards +x, v 3 m up and u 3 m down. The two triangles on the edge uv then
    // pass through the untouched sheet near the moved edge's midpoint.
    SurfaceOut& s = m.surface("h2");
    const Point v = interior_vertex_near(s, 35, 40);
    Point u{};
    bool found = false;
    for (const Tri& t : s.parts[0].tris)
      for (int i = 0; i < 3; ++i)
        if (t[static_cast<std::size_t>(i)] == v)
          for (int k = 1; k < 3; ++k) {
            const Point& w = t[static_cast<std::size_t>((i + k) % 3)];
            if (w[0] <= 0 || w[0] >= kX || w[1] <= 0 || w[1] >= kY) continue;  // keep the border
            if (!found || w[0] > u[0] || (w[0] == u[0] && w[1] > u[1])) u = w, found = true;
          }
    if (!found) fail("broken_selfintersect: no interior neighbour");
    const Point v2{v[0] + 4 * h, v[1], h2z(v[0] + 4 * h, v[1]) + 3};
    const Point u2{u[0] + 4 * h, u[1], h2z(u[0] + 4 * h, u[1]) - 3};
    for (Tri& t : s.parts[0].tris)
      for (Point& q : t) {
        if (q == v)
          q = v2;
        else if (q == u)
          q = u2;
      }
  }
  return m;
}

// ---------------------------------------------------------------------------
// lens: layercake without h2, and a closed hexagonal bipyramid inside `upper`.

Model lens(double h) {
  LayercakeVariant var;
  var.with_h2 = false;
  Model m = layercake("lens", var, h);
  const int upper = m.id("upper"), inside = m.id("lens");

  const Point centre{50, 40, 40};
  const double r = 15, half = 15 * std::sqrt(3.0) / 2;
  // Corners 0..5: the hexagon, counter-clockwise seen from above; 6 the top apex; 7 the bottom one.
  const std::array<Point, 8> c{Point{50 + r, 40, 40},
                               Point{50 + r / 2, 40 + half, 40},
                               Point{50 - r / 2, 40 + half, 40},
                               Point{50 - r, 40, 40},
                               Point{50 - r / 2, 40 - half, 40},
                               Point{50 + r / 2, 40 - half, 40},
                               Point{50, 40, 44},
                               Point{50, 40, 36}};
  const int n = 4;  // each face is cut into n*n triangles
  // A point on the edge between corners a and b, k/n of the way from the lower-numbered
  // corner: computed the same way by both faces that share the edge.
  auto edge_point = [&](int a, int b, int k_from_a) {
    if (a > b) std::swap(a, b), k_from_a = n - k_from_a;
    if (k_from_a == 0) return c[static_cast<std::size_t>(a)];
    if (k_from_a == n) return c[static_cast<std::size_t>(b)];
    const Point& pa = c[static_cast<std::size_t>(a)];
    return add(pa, scale(sub(c[static_cast<std::size_t>(b)], pa), static_cast<double>(k_from_a) / n));
  };
  SurfaceOut s = make_surface("lens", SurfaceKind::horizon, {{upper, inside}});
  for (int f = 0; f < 12; ++f) {
    const int a = f % 6, b = (f % 6 + 1) % 6, apex = f < 6 ? 6 : 7;
    const std::array<int, 3> ids{a, b, apex};
    // Barycentric lattice point with i steps towards b and j towards the apex.
    auto q = [&](int i, int j) {
      const int k = n - i - j;  // steps left at a
      if (j == 0) return edge_point(ids[0], ids[1], i);
      if (i == 0) return edge_point(ids[0], ids[2], j);
      if (k == 0) return edge_point(ids[1], ids[2], j);
      const Point& A = c[static_cast<std::size_t>(ids[0])];
      return add(add(A, scale(sub(c[static_cast<std::size_t>(ids[1])], A), static_cast<double>(i) / n)),
                 scale(sub(c[static_cast<std::size_t>(ids[2])], A), static_cast<double>(j) / n));
    };
    std::vector<Tri> tris;
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        tris.push_back({q(i, j), q(i + 1, j), q(i, j + 1)});
        if (i + j < n - 1) tris.push_back({q(i + 1, j), q(i + 1, j + 1), q(i, j + 1)});
      }
    // Outward: away from the centre.
    for (Tri& t : tris) {
      const Point g = scale(add(add(t[0], t[1]), t[2]), 1.0 / 3);
      if (dot(cross(sub(t[1], t[0]), sub(t[2], t[0])), sub(g, centre)) < 0) std::swap(t[1], t[2]);
      s.parts[0].tris.push_back(t);
    }
  }
  m.surfaces.push_back(std::move(s));
  return m;
}

// ---------------------------------------------------------------------------
// faulted: five flat strata offset by 5 m across a dipping fault that ends in L3.

double fault_x(double z) { return 45 + 0.2 * z; }

double shoelace(const std::vector<std::array<double, 2>>& poly) {
  double a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return std::abs(a) / 2;
}

Model faulted(double h) {
  Model m;
  m.name = "faulted";
  const std::array<double, 4> west{20, 22, 40, 42};  // h1..h4 on the side x < fault
  const std::array<double, 4> east{25, 27, 45, 47};  // and on the side x > fault (5 m higher)
  const double tip = 50;
  const std::array<std::string, 5> names{"L1", "thin1", "L2", "thin2", "L3"};
  auto stratum_at = [](const std::array<double, 4>& levels, double z) {
    int s = 0;
    while (s < 4 && z >= levels[static_cast<std::size_t>(s)]) ++s;
    return s;  // 0..4: L1, thin1, L2, thin2, L3
  };

  // Cross-sections in (x, z), extruded along y over kY: the analytic volumes.
  auto f = fault_x;
  auto slab_west = [&](double za, double zb) { return shoelace({{0, za}, {f(za), za}, {f(zb), zb}, {0, zb}}); };
  auto slab_east = [&](double za, double zb) { return shoelace({{f(za), za}, {kX, za}, {kX, zb}, {f(zb), zb}}); };
  const double bottoms_w[5] = {0, west[0], west[1], west[2], west[3]};
  const double bottoms_e[5] = {0, east[0], east[1], east[2], east[3]};
  for (int s = 0; s < 4; ++s) {
    Stratum st;
    st.id = s + 1;
    st.name = names[static_cast<std::size_t>(s)];
    const double zw0 = bottoms_w[s], zw1 = west[static_cast<std::size_t>(s)];
    const double ze0 = bottoms_e[s], ze1 = east[static_cast<std::size_t>(s)];
    st.volume = kY * (slab_west(zw0, zw1) + slab_east(ze0, ze1));
    st.seeds = {{20, 40, 0.5 * (zw0 + zw1)}, {80, 40, 0.5 * (ze0 + ze1)}};
    m.strata.push_back(st);
  }
  {
    Stratum st;
    st.id = 5;
    st.name = "L3";
    st.volume =
        kY * shoelace({{0, west[3]}, {f(west[3]), west[3]}, {f(east[3]), east[3]}, {kX, east[3]}, {kX, kZ}, {0, kZ}});
    st.seeds = {{50, 40, 55}};
    m.strata.push_back(st);
  }

  auto F = [&](double y, double z) { return Point{fault_x(z), y, z}; };
  auto B = [](double x, double y, double z) { return Point{x, y, z}; };

  // The fault's trace on the south and north walls, through every level.
  std::vector<double> fault_levels{0};
  for (int i = 0; i < 4; ++i) {
    fault_levels.push_back(west[static_cast<std::size_t>(i)]);
    fault_levels.push_back(east[static_cast<std::size_t>(i)]);
  }
  std::sort(fault_levels.begin(), fault_levels.end());
  fault_levels.push_back(tip);
  auto fault_trace = [&](double y) {
    std::vector<Point> c;
    for (double z : fault_levels) c.push_back(F(y, z));
    return chain(c, h);
  };
  const Polyline fS = fault_trace(0), fN = fault_trace(kY);
  const Polyline fB = line(F(0, 0), F(kY, 0), h), fT = line(F(0, tip), F(kY, tip), h);
  std::map<double, Polyline> fH;  // the horizons' lines on the fault, by level
  for (double z : fault_levels)
    if (z != 0 && z != tip) fH[z] = line(F(0, z), F(kY, z), h);

  auto vertical = [&](double x, double y, const std::array<double, 4>& levels) {
    std::vector<Point> c{B(x, y, 0)};
    for (double z : levels) c.push_back(B(x, y, z));
    c.push_back(B(x, y, kZ));
    return chain(c, h);
  };
  const Polyline v00 = vertical(0, 0, west), v01 = vertical(0, kY, west);
  const Polyline v10 = vertical(kX, 0, east), v11 = vertical(kX, kY, east);
  const Polyline bS = chain({B(0, 0, 0), F(0, 0), B(kX, 0, 0)}, h),
                 bN = chain({B(0, kY, 0), F(kY, 0), B(kX, kY, 0)}, h);
  const Polyline bW = line(B(0, 0, 0), B(0, kY, 0), h), bE = line(B(kX, 0, 0), B(kX, kY, 0), h);
  const Polyline tS = line(B(0, 0, kZ), B(kX, 0, kZ), h), tN = line(B(0, kY, kZ), B(kX, kY, kZ), h);
  const Polyline tW = line(B(0, 0, kZ), B(0, kY, kZ), h), tE = line(B(kX, 0, kZ), B(kX, kY, kZ), h);
  // Horizon lines on the walls: west block (x = 0, and y = 0 / kY up to the fault),
  // east block (x = kX, and y = 0 / kY from the fault).
  std::array<Polyline, 4> hW, hE, hSw, hNw, hSe, hNe;
  for (std::size_t i = 0; i < 4; ++i) {
    const double zw = west[i], ze = east[i];
    hW[i] = line(B(0, 0, zw), B(0, kY, zw), h);
    hSw[i] = line(B(0, 0, zw), F(0, zw), h);
    hNw[i] = line(B(0, kY, zw), F(kY, zw), h);
    hE[i] = line(B(kX, 0, ze), B(kX, kY, ze), h);
    hSe[i] = line(F(0, ze), B(kX, 0, ze), h);
    hNe[i] = line(F(kY, ze), B(kX, kY, ze), h);
  }

  // Horizons h1..h4: a part on each side of the fault, normals up.
  for (std::size_t i = 0; i < 4; ++i) {
    const SidePair sides{static_cast<int>(i) + 2, static_cast<int>(i) + 1};  // (above, below)
    SurfaceOut s = make_surface("h" + std::to_string(i + 1), SurfaceKind::horizon, {sides, sides});
    for (int side = 0; side < 2; ++side) {
      const double z = side == 0 ? west[i] : east[i];
      Patch p;
      p.iu = 0, p.iv = 1, p.v0 = 0, p.v1 = kY;
      p.u0 = side == 0 ? 0 : fault_x(z);
      p.u1 = side == 0 ? fault_x(z) : kX;
      p.lift = [z](double u, double v) { return Point{u, v, z}; };
      p.constraints = side == 0 ? std::vector<Polyline>{hW[i], hSw[i], hNw[i], fH.at(z)}
                                : std::vector<Polyline>{hE[i], hSe[i], hNe[i], fH.at(z)};
      p.part = [side](double, double) { return side; };
      mesh_patch(p, h, s);
    }
    m.surfaces.push_back(std::move(s));
  }

  // The fault, parameterised by (y, z), normals towards +x: front = east block, back = west block.
  {
    std::vector<SidePair> parts;
    for (std::size_t k = 0; k + 1 < fault_levels.size(); ++k) {
      const double zm = 0.5 * (fault_levels[k] + fault_levels[k + 1]);
      parts.push_back({stratum_at(east, zm) + 1, stratum_at(west, zm) + 1});
    }
    SurfaceOut s = make_surface("fault", SurfaceKind::fault, parts);
    Patch p;
    p.iu = 1, p.iv = 2, p.u0 = 0, p.u1 = kY, p.v0 = 0, p.v1 = tip;
    p.lift = [](double u, double v) { return Point{fault_x(v), u, v}; };
    p.constraints = {fB, fT, fS, fN};
    for (const auto& [z, pl] : fH) p.constraints.push_back(pl);
    p.part = [levels = fault_levels](double, double v) {
      std::size_t k = 0;
      while (k + 2 < levels.size() && v >= levels[k + 1]) ++k;
      return static_cast<int>(k);
    };
    p.normal = {1, 0, 0};
    mesh_patch(p, h, s);
    m.surfaces.push_back(std::move(s));
  }

  // Bottom: split by the fault's foot; top: one part.
  {
    SurfaceOut s = make_surface("bottom", SurfaceKind::boundary, {{0, 1}, {0, 1}});
    Patch p;
    p.iu = 0, p.iv = 1, p.u0 = 0, p.u1 = kX, p.v0 = 0, p.v1 = kY;
    p.lift = [](double u, double v) { return Point{u, v, 0}; };
    p.constraints = {bS, bN, bW, bE, fB};
    p.part = [](double u, double) { return u < fault_x(0) ? 0 : 1; };
    p.normal = {0, 0, -1};
    mesh_patch(p, h, s);
    m.surfaces.push_back(std::move(s));
  }
  {
    SurfaceOut s = make_surface("top", SurfaceKind::boundary, {{0, 5}});
    Patch p;
    p.iu = 0, p.iv = 1, p.u0 = 0, p.u1 = kX, p.v0 = 0, p.v1 = kY;
    p.lift = [](double u, double v) { return Point{u, v, kZ}; };
    p.constraints = {tS, tN, tW, tE};
    p.part = [](double, double) { return 0; };
    mesh_patch(p, h, s);
    m.surfaces.push_back(std::move(s));
  }

  // West and east walls: one part per stratum.
  auto end_wall = [&](const std::string& wname, double x, const std::array<double, 4>& levels, Point normal,
                      std::vector<Polyline> c) {
    std::vector<SidePair> parts;
    for (int k = 1; k <= 5; ++k) parts.push_back({0, k});
    SurfaceOut s = make_surface(wname, SurfaceKind::boundary, parts);
    Patch p;
    p.iu = 1, p.iv = 2, p.u0 = 0, p.u1 = kY, p.v0 = 0, p.v1 = kZ;
    p.lift = lift_yz(x);
    p.constraints = std::move(c);
    p.part = [=](double, double v) { return stratum_at(levels, v); };
    p.normal = normal;
    mesh_patch(p, h, s);
    m.surfaces.push_back(std::move(s));
  };
  end_wall("west", 0, west, {-1, 0, 0}, {bW, tW, v00, v01, hW[0], hW[1], hW[2], hW[3]});
  end_wall("east", kX, east, {1, 0, 0}, {bE, tE, v10, v11, hE[0], hE[1], hE[2], hE[3]});

  // South and north walls carry every line: parts 0..3 the west block's L1..thin2,
  // 4..7 the east block's, 8 L3 (one region: it wraps around the fault's tip).
  auto side_wall = [&](const std::string& wname, double y, Point normal, std::vector<Polyline> c) {
    std::vector<SidePair> parts;
    for (int block = 0; block < 2; ++block)
      for (int k = 1; k <= 4; ++k) parts.push_back({0, k});
    parts.push_back({0, 5});
    SurfaceOut s = make_surface(wname, SurfaceKind::boundary, parts);
    Patch p;
    p.iu = 0, p.iv = 2, p.u0 = 0, p.u1 = kX, p.v0 = 0, p.v1 = kZ;
    p.lift = lift_xz(y);
    p.constraints = std::move(c);
    p.part = [=](double u, double v) {
      const bool is_west = u < fault_x(v);
      const int k = stratum_at(is_west ? west : east, v);
      if (k == 4) return 8;
      return (is_west ? 0 : 4) + k;
    };
    p.normal = normal;
    mesh_patch(p, h, s);
    m.surfaces.push_back(std::move(s));
  };
  std::vector<Polyline> south{bS, tS, v00, v10, fS}, north{bN, tN, v01, v11, fN};
  for (std::size_t i = 0; i < 4; ++i) {
    south.push_back(hSw[i]), south.push_back(hSe[i]);
    north.push_back(hNw[i]), north.push_back(hNe[i]);
  }
  side_wall("south", 0, {0, -1, 0}, south);
  side_wall("north", kY, {0, 1, 0}, north);
  return m;
}

// ---------------------------------------------------------------------------
// hardcorner: layercake's strata cut by two vertical faults that meet at 1 degree.
// fault_a is the plane x = 50 across the box; fault_b branches off it along the
// vertical line x = 50, y = 40 and runs to the north wall at 1 degree to it.

constexpr double kFaultA = 50, kBranchY = 40;
const double kTan1 = std::tan(M_PI / 180);

double fault_b_x(double y) { return kFaultA + (y - kBranchY) * kTan1; }

Model hardcorner(double h) {
  Model m;
  m.name = "hardcorner";
  // The levels from the bottom up: bottom, h1, h2, top.
  const std::array<std::function<double(double, double)>, 4> level{[](double, double) { return 0.0; }, h1z, h2z,
                                                                   [](double, double) { return kZ; }};
  auto P = [&](std::size_t k, double x, double y) { return Point{x, y, level[k](x, y)}; };
  auto stratum = [](double x, double y, double z) { return z < h1z(x, y) ? 0 : z < h2z(x, y) ? 1 : 2; };
  // Pieces in plan: 0 west of fault_a, 1 east of it outside the wedge, 2 the wedge.
  auto piece = [](double x, double y) { return x < kFaultA ? 0 : y > kBranchY && x < fault_b_x(y) ? 2 : 1; };

  // Strata: no throw, so each one's three pieces fill layercake's stratum.
  const std::array<double, 3> volumes = layercake_volumes();
  const std::array<std::string, 3> names{"lower", "middle", "upper"};
  const double xw = fault_b_x(76) / 2 + kFaultA / 2;  // the middle of the wedge at y = 76
  for (std::size_t s = 0; s < 3; ++s) {
    auto mid = [&](double x, double y) { return 0.5 * (level[s](x, y) + level[s + 1](x, y)); };
    m.strata.push_back({static_cast<int>(s) + 1,
                        names[s],
                        {{25, 40, mid(25, 40)}, {75, 40, mid(75, 40)}, {xw, 76, mid(xw, 76)}},
                        volumes[s]});
  }

  // Lines at each level: on the walls, split where the faults meet them, and the faults' traces.
  const double xb = fault_b_x(kY);  // fault_b on the north wall
  std::array<Polyline, 4> W, E, Sw, Se, Nw, Nm, Ne, As, An, Bt;
  for (std::size_t k = 0; k < 4; ++k) {
    W[k] = line(P(k, 0, 0), P(k, 0, kY), h), E[k] = line(P(k, kX, 0), P(k, kX, kY), h);
    Sw[k] = line(P(k, 0, 0), P(k, kFaultA, 0), h), Se[k] = line(P(k, kFaultA, 0), P(k, kX, 0), h);
    Nw[k] = line(P(k, 0, kY), P(k, kFaultA, kY), h), Nm[k] = line(P(k, kFaultA, kY), P(k, xb, kY), h);
    Ne[k] = line(P(k, xb, kY), P(k, kX, kY), h);
    As[k] = line(P(k, kFaultA, 0), P(k, kFaultA, kBranchY), h);
    An[k] = line(P(k, kFaultA, kBranchY), P(k, kFaultA, kY), h);
    // fault_b's trace with the vertices at the same y as fault_a's.
    Bt[k] = line_n(P(k, kFaultA, kBranchY), P(k, xb, kY), static_cast<int>(An[k].size()) - 1);
  }
  auto vertical = [&](double x, double y) { return chain({P(0, x, y), P(1, x, y), P(2, x, y), P(3, x, y)}, h); };
  auto with_levels = [](std::vector<Polyline> c, std::initializer_list<const std::array<Polyline, 4>*> lines) {
    for (const auto* l : lines) c.insert(c.end(), l->begin(), l->end());
    return c;
  };
  const int lower = 1, middle = 2, upper = 3;

  // bottom, h1, h2, top: three parts each (west, east, wedge).
  const std::array<const char*, 4> level_name{"bottom", "h1", "h2", "top"};
  const std::array<SidePair, 4> level_sides{SidePair{0, lower}, {middle, lower}, {upper, middle}, {0, upper}};
  for (std::size_t k = 0; k < 4; ++k) {
    SurfaceOut s = make_surface(level_name[k], k == 1 || k == 2 ? SurfaceKind::horizon : SurfaceKind::boundary,
                                {level_sides[k], level_sides[k], level_sides[k]});
    Patch p;
    p.iu = 0, p.iv = 1, p.u0 = 0, p.u1 = kX, p.v0 = 0, p.v1 = kY;
    p.lift = lift_xy(level[k]);
    p.constraints = {W[k], E[k], Sw[k], Se[k], Nw[k], Nm[k], Ne[k], As[k], An[k], Bt[k]};
    p.part = piece;
    p.normal = {0, 0, k == 0 ? -1.0 : 1.0};
    mesh_patch(p, h, s);
    m.surfaces.push_back(std::move(s));
  }

  // A vertical plane parameterised by (u, v) = (x or y, z): part 3 * which(point) + stratum
  // for `pieces` values of which(), front `outside` (-1: the stratum on both sides).
  auto vertical_surface = [&](const std::string& sname, SurfaceKind kind, Patch p, int pieces, int outside,
                              std::function<int(const Point&)> which) {
    std::vector<SidePair> parts;
    for (int pc = 0; pc < pieces; ++pc)
      for (int st = 1; st <= 3; ++st) parts.push_back({outside < 0 ? st : outside, st});
    SurfaceOut s = make_surface(sname, kind, parts);
    p.v0 = 0, p.v1 = kZ;
    p.part = [lift = p.lift, which, stratum](double u, double v) {
      const Point q = lift(u, v);
      return 3 * which(q) + stratum(q[0], q[1], q[2]);
    };
    mesh_patch(p, h, s);
    m.surfaces.push_back(std::move(s));
  };
  auto wall = [&](const std::string& wname, bool along_x, double at, Point normal, int pieces,
                  std::vector<Polyline> c) {
    Patch p;
    if (along_x)  // y = at, parameterised by (x, z)
      p.iu = 0, p.iv = 2, p.u0 = 0, p.u1 = kX, p.lift = lift_xz(at);
    else  // x = at, parameterised by (y, z)
      p.iu = 1, p.iv = 2, p.u0 = 0, p.u1 = kY, p.lift = lift_yz(at);
    p.normal = normal;
    p.constraints = std::move(c);
    vertical_surface(wname, SurfaceKind::boundary, p, pieces, 0,
                     [piece, pieces](const Point& q) { return pieces == 1 ? 0 : piece(q[0], q[1]); });
  };
  wall("west", false, 0, {-1, 0, 0}, 1, with_levels({vertical(0, 0), vertical(0, kY)}, {&W}));
  wall("east", false, kX, {1, 0, 0}, 1, with_levels({vertical(kX, 0), vertical(kX, kY)}, {&E}));
  // The south wall: west and east of fault_a (parts 0-2, 3-5); the north wall also the wedge (6-8).
  wall("south", true, 0, {0, -1, 0}, 2,
       with_levels({vertical(0, 0), vertical(kFaultA, 0), vertical(kX, 0)}, {&Sw, &Se}));
  wall("north", true, kY, {0, 1, 0}, 3,
       with_levels({vertical(0, kY), vertical(kFaultA, kY), vertical(xb, kY), vertical(kX, kY)}, {&Nw, &Nm, &Ne}));

  // The faults, parameterised by (y, z), normals towards +x; the same stratum on both sides.
  // fault_a: parts 0-2 south of the branch line (east piece in front), 3-5 north of it (the wedge in front).
  const Polyline branch = vertical(kFaultA, kBranchY);
  {
    Patch p;
    p.iu = 1, p.iv = 2, p.u0 = 0, p.u1 = kY, p.lift = lift_yz(kFaultA), p.normal = {1, 0, 0};
    p.constraints = with_levels({vertical(kFaultA, 0), branch, vertical(kFaultA, kY)}, {&As, &An});
    vertical_surface("fault_a", SurfaceKind::fault, p, 2, -1, [](const Point& q) { return q[1] < kBranchY ? 0 : 1; });
  }
  {
    Patch p;
    p.iu = 1, p.iv = 2, p.u0 = kBranchY, p.u1 = kY, p.normal = {1, 0, 0};
    p.lift = [](double u, double v) { return Point{fault_b_x(u), u, v}; };
    p.constraints = with_levels({branch, vertical(xb, kY)}, {&Bt});
    vertical_surface("fault_b", SurfaceKind::fault, p, 1, -1, [](const Point&) { return 0; });
  }
  return m;
}

// ---------------------------------------------------------------------------
// faulted_utm: faulted, every point moved by a UTM-size offset.

Model translated(Model m, std::string name, const Point& offset) {
  m.name = std::move(name);
  for (Stratum& st : m.strata)
    for (Point& p : st.seeds) p = add(p, offset);
  for (SurfaceOut& s : m.surfaces)
    for (PartOut& part : s.parts)
      for (Tri& t : part.tris)
        for (Point& p : t) p = add(p, offset);
  return m;
}

// ---------------------------------------------------------------------------
// Raw models: surfaces as modellers export them, for geo-conform. Each sheet
// is a regular grid of (u, v) lifted into 3D, two triangles a cell; no two
// sheets share a vertex.

// A grid sheet over [u0, u1] x [v0, v1] with nu x nv cells, as one part of `s`.
void grid_sheet(SurfaceOut& s, const std::function<Point(double, double)>& lift, double u0, double u1, double v0,
                double v1, int nu, int nv) {
  s.parts.push_back(PartOut{});
  auto at = [&](int i, int j) { return lift(u0 + (u1 - u0) * i / nu, v0 + (v1 - v0) * j / nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      s.parts.back().tris.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      s.parts.back().tris.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
}

// raw_faulted: two dipping horizons offset 6 and 5 m across a vertical fault
// at x = 50. Defects: the fault stops 3 m below the top and runs 4 m past the
// south and north walls; the horizons stop 3 m short of the north wall (h2's
// east piece 2 m short of the east wall) and overshoot the fault by 0.5 to
// 0.9 m; h1 has a triangle with a repeated vertex, h2 a duplicated triangle.
Model raw_faulted() {
  Model m;
  m.name = "raw_faulted";
  m.raw = true;
  SurfaceOut fault = make_surface("fault", SurfaceKind::fault, {});
  grid_sheet(
      fault,
      [](double y, double z) {
        return Point{50, y, z};
      },
      -4, 84, 0, 57, 11, 6);
  SurfaceOut h1 = make_surface("h1", SurfaceKind::horizon, {});
  grid_sheet(
      h1,
      [](double x, double y) {
        return Point{x, y, 20 + 0.05 * x};
      },
      0, 50.5, 0, 77, 6, 8);
  grid_sheet(
      h1,
      [](double x, double y) {
        return Point{x, y, 26 + 0.05 * x};
      },
      49.1, 100, 0, 77, 6, 8);
  const Tri edge = h1.parts[0].tris[0];
  h1.parts[0].tris.push_back({edge[0], edge[0], edge[1]});  // a repeated vertex
  SurfaceOut h2 = make_surface("h2", SurfaceKind::horizon, {});
  grid_sheet(
      h2,
      [](double x, double y) {
        return Point{x, y, 40 - 0.03 * y};
      },
      0, 50.7, 0, 77, 6, 8);
  grid_sheet(
      h2,
      [](double x, double y) {
        return Point{x, y, 45 - 0.03 * y};
      },
      49.4, 98, 0, 77, 6, 8);
  h2.parts[1].tris.push_back(h2.parts[1].tris[5]);  // a duplicated triangle
  m.surfaces = {fault, h1, h2};
  m.strata = {{1, "lower", {{20, 40, 10}, {80, 40, 10}}, 0},
              {2, "middle", {{20, 40, 30}, {80, 40, 36}}, 0},
              {3, "upper", {{20, 40, 50}, {80, 40, 55}}, 0}};
  return m;
}

// raw_faults: a fault network and nothing else. f1 (x = 40 + 0.1 z) stops
// 3 m below the top and runs past the south and north walls; f2 (y = 30 +
// 0.2 x) crosses it and runs past every wall; f3 (x = 70 + 0.05 y) stops
// about 2 m short of f2 and runs past the north wall. With the box they cut
// it into five fault blocks.
Model raw_faults() {
  Model m;
  m.name = "raw_faults";
  m.raw = true;
  SurfaceOut f1 = make_surface("f1", SurfaceKind::fault, {});
  grid_sheet(
      f1,
      [](double y, double z) {
        return Point{40 + 0.1 * z, y, z};
      },
      -3, 83, 0, 57, 10, 7);
  SurfaceOut f2 = make_surface("f2", SurfaceKind::fault, {});
  grid_sheet(
      f2,
      [](double x, double z) {
        return Point{x, 30 + 0.2 * x, z};
      },
      -2, 102, -2, 62, 12, 7);
  SurfaceOut f3 = make_surface("f3", SurfaceKind::fault, {});
  grid_sheet(
      f3,
      [](double y, double z) {
        return Point{70 + 0.05 * y, y, z};
      },
      46.5, 83, 0, 60, 5, 7);
  m.surfaces = {f1, f2, f3};
  m.strata = {{1, "south_west", {{20, 10, 30}}, 0},
              {2, "north_west", {{20, 60, 30}}, 0},
              {3, "south_east", {{80, 10, 30}}, 0},
              {4, "north_middle", {{55, 70, 30}}, 0},
              {5, "north_east", {{90, 70, 30}}, 0}};
  return m;
}

// raw_pinchout: a lens that thins to nothing, as a modeller exports it. h1
// (z = 20 + 0.05 x) and h2 (z = 40 - 0.03 y) run 1 m past every wall; the
// lens's top is a dome on h1, z = h1 + 0.6 (1 - r^2 / 25^2) around (50, 40),
// on a 28 x 28 grid mapped onto a disc of radius 25.5, so that it crosses h1
// at about 2.7 degrees along a circle of radius 25 and a 0.5 m skirt hangs
// below h1 (geo-conform trims it). The lens is at most 0.6 thick: 80 times
// thinner than it is wide, to zero at its rim.
Model raw_pinchout() {
  Model m;
  m.name = "raw_pinchout";
  m.raw = true;
  SurfaceOut h1 = make_surface("h1", SurfaceKind::horizon, {});
  grid_sheet(
      h1,
      [](double x, double y) {
        return Point{x, y, 20 + 0.05 * x};
      },
      -1, 101, -1, 81, 17, 14);
  SurfaceOut lens_top = make_surface("lens_top", SurfaceKind::horizon, {});
  grid_sheet(
      lens_top,
      [](double u, double v) {
        // The square [-1, 1]^2 onto the disc of radius 25.5 (the elliptical grid mapping).
        const double x = 50 + 25.5 * u * std::sqrt(1 - v * v / 2), y = 40 + 25.5 * v * std::sqrt(1 - u * u / 2);
        const double r2 = (x - 50) * (x - 50) + (y - 40) * (y - 40);
        return Point{x, y, 20 + 0.05 * x + 0.6 * (1 - r2 / (25.0 * 25.0))};
      },
      -1, 1, -1, 1, 28, 28);
  SurfaceOut h2 = make_surface("h2", SurfaceKind::horizon, {});
  grid_sheet(
      h2,
      [](double x, double y) {
        return Point{x, y, 40 - 0.03 * y};
      },
      -1, 101, -1, 81, 17, 14);
  m.surfaces = {h1, lens_top, h2};
  m.strata = {{1, "lower", {{50, 40, 10}}, 0},
              {2, "lens", {{50, 40, 22.8}}, 0},
              {3, "middle", {{50, 40, 30}}, 0},
              {4, "upper", {{50, 40, 50}}, 0}};
  return m;
}

// ---------------------------------------------------------------------------
// Random raw models for the soak (tests/soak/soak.py). `--random SEED` writes
// random_SEED.gtc: sheets a modeller could export for the box [0,100] x
// [0,80] x [0,60] (given to geo-conform as --box 0,0,0,100,80,60): one to
// four horizons, wavy and dipping, some thin (0.3 to 2 apart), some dipping
// into the one below at a small angle (a pinch-out), cut by up to two faults
// that may stop inside the box, with throws up to 20; sheets stop short of or
// run past the walls and the faults, and some carry a degenerate or a
// duplicated triangle. Only the seed decides the model (our own generator,
// not std::uniform_real_distribution, whose results differ between libraries).

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }
  int integer(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool chance(double p) { return uniform(0, 1) < p; }

 private:
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

Model random_model(std::uint64_t seed) {
  Random r(seed);
  Model m;
  m.name = "random_" + std::to_string(seed);
  m.raw = true;
  auto cells = [&r] { return r.integer(5, 16); };
  auto past = [&r] { return r.uniform(-2.5, 3); };  // how far a sheet runs past (or, negative, stops short of) a border

  struct Fault {
    double x0, dip, strike, throw_z, zlo, zhi;
    double x(double y, double z) const { return x0 + dip * z + strike * y; }
  };
  std::vector<Fault> faults;
  const int fault_count = r.integer(0, 2);
  for (int f = 0; f < fault_count; ++f) {
    Fault fault{};
    fault.x0 = fault_count == 1 ? r.uniform(30, 70) : f == 0 ? r.uniform(22, 42) : r.uniform(58, 78);
    fault.dip = r.uniform(-0.25, 0.25);
    fault.strike = r.uniform(-0.1, 0.1);
    fault.throw_z = r.uniform(-20, 20);
    fault.zlo = r.chance(0.3) ? r.uniform(3, 20) : -past() - 0.5;  // may end inside the box
    fault.zhi = r.chance(0.3) ? r.uniform(40, 57) : 60 + past() + 0.5;
    const double ylo = r.chance(0.2) ? r.uniform(4, 20) : -std::abs(past()) - 0.5;
    const double yhi = r.chance(0.2) ? r.uniform(60, 76) : 80 + std::abs(past()) + 0.5;
    SurfaceOut sheet = make_surface("fault" + std::to_string(f + 1), SurfaceKind::fault, {});
    grid_sheet(
        sheet,
        [fault](double y, double z) {
          return Point{fault.x(y, z), y, z};
        },
        ylo, yhi, fault.zlo, fault.zhi, cells(), cells());
    m.surfaces.push_back(sheet);
    faults.push_back(fault);
  }

  const int horizon_count = r.integer(1, 4);
  double base = r.uniform(8, 20), slope_x = r.uniform(-0.08, 0.08), slope_y = r.uniform(-0.08, 0.08);
  for (int h = 0; h < horizon_count; ++h) {
    if (h > 0) {
      if (r.chance(0.3)) {
        base += r.uniform(0.3, 2);  // a thin layer
      } else if (r.chance(0.3)) {
        // Dips into the one below at a small angle, meeting it at x_meet: a pinch-out.
        const double x_meet = r.uniform(20, 80), gap = r.uniform(1, 5);
        base += gap;
        slope_x -= gap / x_meet;
      } else {
        base += r.uniform(5, 15);
        slope_x = r.uniform(-0.08, 0.08);
        slope_y = r.uniform(-0.08, 0.08);
      }
    }
    const double amplitude = r.chance(0.5) ? r.uniform(0, 3) : 0, wavelength = r.uniform(25, 120),
                 phase = r.uniform(0, 6.3);
    const double b = base, sx = slope_x, sy = slope_y;
    SurfaceOut sheet = make_surface("horizon" + std::to_string(h + 1), SurfaceKind::horizon, {});
    // One piece per fault block the horizon crosses, lifted by the throws on
    // its west; a fault that ends above or below it does not cut it.
    std::vector<double> cuts{0};
    std::vector<double> lifts{0};
    double lift = 0;
    for (const Fault& fault : faults) {
      const double z_here = b + sx * fault.x0 + sy * 40;
      if (z_here < fault.zlo + 2 || z_here > fault.zhi - 2) continue;
      cuts.push_back(fault.x(40, z_here));
      lift += fault.throw_z;
      lifts.push_back(lift);
    }
    cuts.push_back(100);
    for (std::size_t piece = 0; piece + 1 < cuts.size(); ++piece) {
      const double x0 = piece == 0 ? -past() : cuts[piece] - past() * 0.4;
      const double x1 = piece + 2 == cuts.size() ? 100 + past() : cuts[piece + 1] + past() * 0.4;
      const double dz = lifts[piece];
      grid_sheet(
          sheet,
          [=](double x, double y) {
            return Point{x, y, b + dz + sx * x + sy * y + amplitude * std::sin(2 * M_PI * x / wavelength + phase)};
          },
          x0, x1, -past(), 80 + past(), cells(), cells());
    }
    if (r.chance(0.2)) {
      const Tri t = sheet.parts[0].tris[0];
      sheet.parts[0].tris.push_back({t[0], t[0], t[1]});  // a repeated vertex
    }
    if (r.chance(0.2)) sheet.parts.back().tris.push_back(sheet.parts.back().tris.back());  // a duplicate
    m.surfaces.push_back(sheet);
  }
  return m;
}

// ---------------------------------------------------------------------------
// Output.

std::string format_number(double v) {
  std::ostringstream o;
  o.imbue(std::locale::classic());
  o << std::setprecision(17) << v;
  return o.str();
}

void write_file(const std::filesystem::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << content;
  out.close();
  if (!out) fail("cannot write " + path.string());
}

void check_parts(const Model& m) {
  for (const SurfaceOut& s : m.surfaces)
    for (std::size_t p = 0; p < s.parts.size(); ++p)
      if (s.parts[p].tris.empty()) fail(m.name + ": surface " + s.name + " part " + std::to_string(p) + " is empty");
}

void write_model(const Model& m, const std::filesystem::path& dir) {
  check_parts(m);
  geotet::SurfaceComplex complex;
  geotet::ComplexBuilder builder(complex);
  for (const Stratum& st : m.raw ? std::vector<Stratum>{} : m.strata) {
    geotet::Subdomain sd;
    sd.id = st.id;
    sd.name = st.name;
    sd.seed = st.seeds.front();
    complex.subdomains.push_back(sd);
  }
  for (const SurfaceOut& s : m.surfaces) {
    builder.begin_surface(s.name, s.kind, "");
    for (const PartOut& p : s.parts) {
      builder.begin_part().sides = p.sides;
      for (const Tri& t : p.tris)
        builder.add_triangle({builder.add_vertex(t[0]), builder.add_vertex(t[1]), builder.add_vertex(t[2])});
    }
  }
  std::ostringstream gtc;
  gtc.imbue(std::locale::classic());
  geotet::write_complex(gtc, complex);
  write_file(dir / (m.name + ".gtc"), gtc.str());

  std::string seeds = "# " + m.name + ": a point inside each piece of each stratum (stratum_name x y z)\n";
  for (const Stratum& st : m.strata)
    for (const Point& p : st.seeds)
      seeds += st.name + ' ' + format_number(p[0]) + ' ' + format_number(p[1]) + ' ' + format_number(p[2]) + '\n';
  write_file(dir / (m.name + ".seeds"), seeds);

  if (!m.broken && !m.raw) {
    std::string volumes;
    for (const Stratum& st : m.strata) volumes += st.name + ' ' + format_number(st.volume) + '\n';
    write_file(dir / (m.name + ".volumes"), volumes);
  }
  std::cout << m.name << ": " << complex.surfaces.size() << " surfaces, " << complex.part_count() << " parts, "
            << complex.triangle_count() << " triangles, " << complex.vertices.size() << " vertices\n";
}

}  // namespace

int main(int argc, char** argv) {
  const bool help = argc >= 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help");
  const bool random = argc == 4 && std::string(argv[1]) == "--random";
  if (help || !(argc == 2 || random)) {
    std::cerr << "usage: geotet-make-testdata OUTDIR\n"
                 "       geotet-make-testdata --random SEED OUTDIR\n"
                 "Writes GeoTet's test models (NAME.gtc, NAME.seeds, NAME.volumes) into OUTDIR, or one random\n"
                 "raw model, random_SEED.gtc, for the soak (geo-conform --box 0,0,0,100,80,60).\n";
    return help ? 0 : 2;
  }
  try {
    if (random) {
      char* end = nullptr;
      const unsigned long long seed = std::strtoull(argv[2], &end, 10);
      if (*argv[2] == '\0' || *end != '\0')
        fail(std::string("--random: the seed must be a whole number, got ") + argv[2]);
      const std::filesystem::path dir(argv[3]);
      std::filesystem::create_directories(dir);
      write_model(random_model(seed), dir);
      return 0;
    }
    const std::filesystem::path dir(argv[1]);
    std::filesystem::create_directories(dir);
    const double h = 8;  // target edge length (m)
    write_model(layercake("layercake", {}, h), dir);
    write_model(faulted(h), dir);
    write_model(lens(h), dir);
    write_model(hardcorner(h), dir);
    write_model(translated(faulted(h), "faulted_utm", {1612345.5, 7812345.25, 350}), dir);
    LayercakeVariant v;
    v.crossing = true;
    write_model(layercake("broken_crossing", v, h), dir);
    v = {};
    v.tjunction = true;
    write_model(layercake("broken_tjunction", v, h), dir);
    v = {};
    v.hole = true;
    write_model(layercake("broken_hole", v, h), dir);
    v = {};
    v.selfintersect = true;
    write_model(layercake("broken_selfintersect", v, h), dir);
    v = {};
    v.gap = true;
    write_model(layercake("broken_gap", v, h), dir);
    write_model(raw_faulted(), dir);
    write_model(raw_faults(), dir);
    write_model(raw_pinchout(), dir);
  } catch (const std::exception& e) {
    std::cerr << "geotet-make-testdata: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
