// The project's own test models (testdata/, written by geotet-make-testdata):
// the committed files are up to date, the valid models are conforming, sealed,
// labelled, have the analytic volumes and seeds inside, and each broken variant
// has its defect (and no other conformity defect).
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "geotet/model.hpp"
#include "geotet/model_io.hpp"

namespace {

namespace fs = std::filesystem;
using geotet::Point;
using geotet::SurfaceComplex;
using geotet::Triangle;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = K::Point_3;

const std::vector<std::string> kValid{"layercake", "faulted", "lens", "hardcorner", "faulted_utm"};
const std::vector<std::string> kBroken{"broken_crossing", "broken_tjunction", "broken_hole", "broken_selfintersect",
                                       "broken_gap"};
// Surfaces as modellers export them (geo-conform's input): .gtc and .seeds only.
const std::vector<std::string> kRaw{"raw_faulted", "raw_faults", "raw_pinchout"};
constexpr double kBoxVolume = 100.0 * 80.0 * 60.0;
// faulted_utm is faulted with every point moved by this offset.
const Point kUtmOffset{1612345.5, 7812345.25, 350};
bool is_faulted(const std::string& name) { return name == "faulted" || name == "faulted_utm"; }
double z_offset(const std::string& name) { return name == "faulted_utm" ? kUtmOffset[2] : 0.0; }

fs::path testdata_dir() { return fs::path(GEOTET_SOURCE_DIR) / "testdata"; }

const SurfaceComplex& model(const std::string& name) {
  static std::map<std::string, SurfaceComplex> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    SurfaceComplex c;
    geotet::read_model((testdata_dir() / (name + ".gtc")).string(), c);
    it = cache.emplace(name, std::move(c)).first;
  }
  return it->second;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Lines "name values..." of a .seeds or .volumes file, comments skipped.
std::vector<std::pair<std::string, std::vector<double>>> read_table(const std::string& file) {
  std::vector<std::pair<std::string, std::vector<double>>> rows;
  std::istringstream in(slurp(testdata_dir() / file));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string name;
    words >> name;
    std::vector<double> values;
    for (double v; words >> v;) values.push_back(v);
    rows.emplace_back(name, values);
  }
  return rows;
}

int subdomain_id(const SurfaceComplex& c, const std::string& name) {
  for (const auto& s : c.subdomains)
    if (s.name == name) return s.id;
  return -1;
}

const geotet::Surface& surface(const SurfaceComplex& c, const std::string& name) {
  const int i = c.find_surface(name);
  if (i < 0) throw std::runtime_error("no surface " + name);
  return c.surfaces[static_cast<std::size_t>(i)];
}

std::vector<Triangle> triangles_of(const geotet::Surface& s) {
  std::vector<Triangle> out;
  for (const auto& p : s.parts) out.insert(out.end(), p.triangles.begin(), p.triangles.end());
  return out;
}

using Edge = std::pair<std::uint32_t, std::uint32_t>;
Edge edge(std::uint32_t a, std::uint32_t b) { return a < b ? Edge{a, b} : Edge{b, a}; }

// How many triangles of the whole complex use each edge.
std::map<Edge, int> edge_use(const SurfaceComplex& c) {
  std::map<Edge, int> use;
  for (const auto& s : c.surfaces)
    for (const auto& p : s.parts)
      for (const Triangle& t : p.triangles)
        for (int i = 0; i < 3; ++i)
          ++use[edge(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>((i + 1) % 3)])];
  return use;
}

// The triangles that bound stratum `id`, oriented out of it (parts with the
// stratum on both sides are inside it and left out).
std::vector<Triangle> stratum_boundary(const SurfaceComplex& c, int id) {
  std::vector<Triangle> out;
  for (const auto& s : c.surfaces)
    for (const auto& p : s.parts) {
      if ((p.sides.back == id) == (p.sides.front == id)) continue;
      for (Triangle t : p.triangles) {
        if (p.sides.front == id) std::swap(t[1], t[2]);  // the normal points to the front
        out.push_back(t);
      }
    }
  return out;
}

Point minus(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Divergence theorem: the volume enclosed by outward triangles (about the
// middle of the model's bounding box, for precision far from the origin).
double enclosed_volume(const SurfaceComplex& c, const std::vector<Triangle>& tris) {
  Point lo = c.vertices.at(0), hi = lo;
  for (const Point& p : c.vertices)
    for (std::size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const Point o{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  double v = 0;
  for (const Triangle& t : tris) {
    const Point a = minus(c.vertices[t[0]], o), b = minus(c.vertices[t[1]], o), d = minus(c.vertices[t[2]], o);
    v += dot(a, cross(b, d));
  }
  return v / 6;
}

// Generalised winding number of outward triangles around p: 1 inside, 0 outside.
double winding_number(const SurfaceComplex& c, const std::vector<Triangle>& tris, const Point& p) {
  double sum = 0;
  for (const Triangle& t : tris) {
    const Point a = minus(c.vertices[t[0]], p), b = minus(c.vertices[t[1]], p), d = minus(c.vertices[t[2]], p);
    const double la = std::sqrt(dot(a, a)), lb = std::sqrt(dot(b, b)), ld = std::sqrt(dot(d, d));
    const double num = dot(a, cross(b, d));
    const double den = la * lb * ld + dot(a, b) * ld + dot(a, d) * lb + dot(b, d) * la;
    sum += 2 * std::atan2(num, den);
  }
  return sum / (4 * M_PI);
}

P3 p3(const SurfaceComplex& c, std::uint32_t v) {
  const Point& p = c.vertices[v];
  return P3(p[0], p[1], p[2]);
}
K::Triangle_3 tri3(const SurfaceComplex& c, const Triangle& t) {
  return K::Triangle_3(p3(c, t[0]), p3(c, t[1]), p3(c, t[2]));
}

// Pairs of triangles that meet other than in their shared vertices or edge (a
// surface that crosses itself or another, a T-junction, an overlap), counted
// by the pair of surface names.
std::map<std::pair<std::string, std::string>, int> improper_contacts(const SurfaceComplex& c) {
  struct Ref {
    std::size_t surface;
    Triangle t;
  };
  std::vector<Ref> refs;
  for (std::size_t s = 0; s < c.surfaces.size(); ++s)
    for (const auto& p : c.surfaces[s].parts)
      for (const Triangle& t : p.triangles) refs.push_back({s, t});
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT>;
  std::vector<Box> boxes;
  for (std::size_t i = 0; i < refs.size(); ++i) boxes.emplace_back(tri3(c, refs[i].t).bbox(), i);

  std::map<std::pair<std::string, std::string>, int> found;
  auto improper = [&](const Ref& r1, const Ref& r2) {
    std::vector<std::uint32_t> shared;
    for (std::uint32_t a : r1.t)
      if (std::find(r2.t.begin(), r2.t.end(), a) != r2.t.end()) shared.push_back(a);
    const K::Triangle_3 t1 = tri3(c, r1.t), t2 = tri3(c, r2.t);
    auto others = [&](const Triangle& t) {
      std::vector<std::uint32_t> o;
      for (std::uint32_t a : t)
        if (std::find(shared.begin(), shared.end(), a) == shared.end()) o.push_back(a);
      return o;
    };
    switch (shared.size()) {
      case 0: return CGAL::do_intersect(t1, t2);
      case 1: {
        const auto o1 = others(r1.t), o2 = others(r2.t);
        return CGAL::do_intersect(K::Segment_3(p3(c, o1[0]), p3(c, o1[1])), t2) ||
               CGAL::do_intersect(K::Segment_3(p3(c, o2[0]), p3(c, o2[1])), t1);
      }
      case 2: {
        const P3 a = p3(c, shared[0]), b = p3(c, shared[1]), d1 = p3(c, others(r1.t)[0]), d2 = p3(c, others(r2.t)[0]);
        return CGAL::coplanar(a, b, d1, d2) && CGAL::coplanar_orientation(a, b, d1, d2) == CGAL::POSITIVE;
      }
      default: return true;  // the same triangle twice
    }
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
    const Ref& r1 = refs[x.info()];
    const Ref& r2 = refs[y.info()];
    if (!improper(r1, r2)) return;
    std::string n1 = c.surfaces[r1.surface].name, n2 = c.surfaces[r2.surface].name;
    if (n2 < n1) std::swap(n1, n2);
    ++found[{n1, n2}];
  });
  return found;
}

CGAL::Surface_mesh<P3> surface_mesh(const SurfaceComplex& c, const geotet::Surface& s) {
  std::map<std::uint32_t, std::size_t> local;
  std::vector<P3> points;
  std::vector<std::vector<std::size_t>> polygons;
  for (const Triangle& t : triangles_of(s)) {
    std::vector<std::size_t> poly;
    for (std::uint32_t v : t) {
      auto [it, inserted] = local.emplace(v, points.size());
      if (inserted) points.push_back(p3(c, v));
      poly.push_back(it->second);
    }
    polygons.push_back(poly);
  }
  CGAL::Surface_mesh<P3> mesh;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  return mesh;
}

// Edges of surface `name` used by a single triangle of the whole complex.
std::vector<Edge> free_edges_of(const SurfaceComplex& c, const std::string& name) {
  const auto use = edge_use(c);
  std::set<Edge> out;
  for (const Triangle& t : triangles_of(surface(c, name)))
    for (int i = 0; i < 3; ++i) {
      const Edge e = edge(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>((i + 1) % 3)]);
      if (use.at(e) == 1) out.insert(e);
    }
  return {out.begin(), out.end()};
}

std::vector<Edge> all_free_edges(const SurfaceComplex& c) {
  std::vector<Edge> out;
  for (const auto& [e, n] : edge_use(c))
    if (n == 1) out.push_back(e);
  return out;
}

std::set<std::uint32_t> vertices_of(const geotet::Surface& s) {
  std::set<std::uint32_t> out;
  for (const Triangle& t : triangles_of(s)) out.insert(t.begin(), t.end());
  return out;
}

// Vertices of surface `a` strictly inside an edge of surface `b`.
int t_junction_vertices(const SurfaceComplex& c, const std::string& a, const std::string& b) {
  std::set<Edge> edges;
  for (const Triangle& t : triangles_of(surface(c, b)))
    for (int i = 0; i < 3; ++i)
      edges.insert(edge(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>((i + 1) % 3)]));
  int n = 0;
  for (std::uint32_t v : vertices_of(surface(c, a)))
    for (const Edge& e : edges) {
      if (v == e.first || v == e.second) continue;
      const P3 p = p3(c, e.first), q = p3(c, e.second), x = p3(c, v);
      if (CGAL::collinear(p, x, q) && CGAL::collinear_are_strictly_ordered_along_line(p, x, q)) ++n;
    }
  return n;
}

bool strictly_inside_box_sides(const Point& p) { return p[0] > 0 && p[0] < 100 && p[1] > 0 && p[1] < 80; }

// ---------------------------------------------------------------------------

TEST(TestdataGenerator, CommittedFilesAreUpToDateAndDeterministic) {
  const fs::path base = fs::temp_directory_path() / ("geotet-testdata-" + std::to_string(::getpid()));
  fs::remove_all(base);
  const fs::path run1 = base / "1", run2 = base / "2";
  for (const fs::path& dir : {run1, run2}) {
    const std::string cmd = std::string("'") + GEOTET_MAKE_TESTDATA + "' '" + dir.string() + "' > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  std::set<std::string> generated;
  for (const auto& entry : fs::directory_iterator(run1)) generated.insert(entry.path().filename().string());
  EXPECT_EQ(generated.size(), 3 * kValid.size() + 2 * kBroken.size() + 2 * kRaw.size());
  for (const std::string& name : generated) {
    const std::string fresh = slurp(run1 / name);
    EXPECT_EQ(fresh, slurp(run2 / name)) << name << " differs between two runs of the generator";
    ASSERT_TRUE(fs::exists(testdata_dir() / name)) << "testdata/" << name << " is missing; run geotet-make-testdata";
    EXPECT_TRUE(fresh == slurp(testdata_dir() / name))
        << "testdata/" << name << " is out of date; regenerate with geotet-make-testdata " << testdata_dir();
  }
  // No stale generated files either.
  for (const auto& entry : fs::directory_iterator(testdata_dir())) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".gtc" || ext == ".seeds" || ext == ".volumes") {
      EXPECT_TRUE(generated.count(entry.path().filename().string())) << entry.path() << " is not generated any more";
    }
  }
  fs::remove_all(base);
}

TEST(TestdataValid, LabelledAndNamed) {
  for (const std::string& name : kValid) {
    SCOPED_TRACE(name);
    const SurfaceComplex& c = model(name);
    ASSERT_FALSE(c.subdomains.empty());
    std::set<int> ids{0};
    for (std::size_t i = 0; i < c.subdomains.size(); ++i) {
      EXPECT_EQ(c.subdomains[i].id, static_cast<int>(i) + 1);
      EXPECT_TRUE(c.subdomains[i].seed.has_value());
      ids.insert(c.subdomains[i].id);
    }
    for (const auto& s : c.surfaces) {
      EXPECT_NE(s.kind, geotet::SurfaceKind::unknown) << s.name;
      for (const auto& p : s.parts) {
        EXPECT_TRUE(p.sides.known()) << s.name;
        EXPECT_TRUE(ids.count(p.sides.front) && ids.count(p.sides.back)) << s.name;
        EXPECT_FALSE(p.triangles.empty()) << s.name;
        for (const Triangle& t : p.triangles)
          EXPECT_FALSE(CGAL::collinear(p3(c, t[0]), p3(c, t[1]), p3(c, t[2]))) << s.name << ": a degenerate triangle";
      }
    }
    // Every stratum has a volume and at least one seed, and only strata do.
    std::set<std::string> names;
    for (const auto& s : c.subdomains) names.insert(s.name);
    std::set<std::string> with_volume, with_seed;
    for (const auto& [n, v] : read_table(name + ".volumes")) {
      with_volume.insert(n);
      EXPECT_EQ(v.size(), 1u) << n;
    }
    for (const auto& [n, v] : read_table(name + ".seeds")) {
      with_seed.insert(n);
      EXPECT_EQ(v.size(), 3u) << n;
    }
    EXPECT_EQ(with_volume, names);
    EXPECT_EQ(with_seed, names);
  }
}

TEST(TestdataValid, SurfacesConformAndDoNotSelfIntersect) {
  for (const std::string& name : kValid) {
    SCOPED_TRACE(name);
    const SurfaceComplex& c = model(name);
    for (const auto& [pair, n] : improper_contacts(c))
      ADD_FAILURE() << n << " improper contacts between " << pair.first << " and " << pair.second;
    for (const auto& s : c.surfaces)
      EXPECT_FALSE(CGAL::Polygon_mesh_processing::does_self_intersect(surface_mesh(c, s))) << s.name;
  }
}

TEST(TestdataValid, Sealed) {
  for (const std::string& name : kValid) {
    SCOPED_TRACE(name);
    const SurfaceComplex& c = model(name);
    // No free border anywhere, except the fault's tip line in `faulted` (and faulted_utm).
    const std::vector<Edge> free_edges = all_free_edges(c);
    if (is_faulted(name)) {
      const auto fault = vertices_of(surface(c, "fault"));
      EXPECT_GE(free_edges.size(), 2u);
      for (const Edge& e : free_edges) {
        EXPECT_TRUE(fault.count(e.first) && fault.count(e.second));
        EXPECT_EQ(c.vertices[e.first][2], 50.0 + z_offset(name));
        EXPECT_EQ(c.vertices[e.second][2], 50.0 + z_offset(name));
      }
      // They make one line from the south wall (y = 0) to the north wall (y = 80).
      double length = 0;
      for (const Edge& e : free_edges) length += std::abs(c.vertices[e.first][1] - c.vertices[e.second][1]);
      EXPECT_NEAR(length, 80.0, 1e-9);
    } else {
      EXPECT_TRUE(free_edges.empty()) << free_edges.size() << " free border edges";
    }
    // Each stratum's bounding triangles, oriented out of it, close up: every
    // edge used exactly twice, once in each direction.
    for (const auto& sd : c.subdomains) {
      std::map<Edge, std::pair<int, int>> use;  // (uses, direction sum)
      for (const Triangle& t : stratum_boundary(c, sd.id))
        for (int i = 0; i < 3; ++i) {
          const std::uint32_t a = t[static_cast<std::size_t>(i)], b = t[static_cast<std::size_t>((i + 1) % 3)];
          auto& u = use[edge(a, b)];
          ++u.first;
          u.second += a < b ? 1 : -1;
        }
      int bad = 0;
      for (const auto& [e, u] : use)
        if (u.first != 2 || u.second != 0) ++bad;
      EXPECT_EQ(bad, 0) << "stratum " << sd.name << ": " << bad << " edges not used twice in opposite directions";
    }
  }
}

TEST(TestdataValid, VolumesMatchTheAnalyticOnes) {
  for (const std::string& name : kValid) {
    SCOPED_TRACE(name);
    const SurfaceComplex& c = model(name);
    double total = 0, total_analytic = 0;
    for (const auto& [stratum, values] : read_table(name + ".volumes")) {
      const int id = subdomain_id(c, stratum);
      ASSERT_GT(id, 0) << stratum;
      const double analytic = values.at(0);
      const double measured = enclosed_volume(c, stratum_boundary(c, id));
      EXPECT_NEAR(measured, analytic, 1e-9 * analytic) << stratum;
      total += measured;
      total_analytic += analytic;
    }
    EXPECT_NEAR(total, kBoxVolume, 1e-9 * kBoxVolume);
    EXPECT_NEAR(total_analytic, kBoxVolume, 1e-9 * kBoxVolume);
  }
}

TEST(TestdataValid, SeedsLieInsideTheirStratum) {
  for (const std::string& name : kValid) {
    SCOPED_TRACE(name);
    const SurfaceComplex& c = model(name);
    std::map<int, std::vector<Triangle>> boundary;
    for (const auto& sd : c.subdomains) boundary[sd.id] = stratum_boundary(c, sd.id);
    auto check = [&](const std::string& stratum, const Point& p) {
      const int id = subdomain_id(c, stratum);
      ASSERT_GT(id, 0) << stratum;
      for (const auto& [other, tris] : boundary)
        EXPECT_NEAR(winding_number(c, tris, p), other == id ? 1.0 : 0.0, 1e-6)
            << "seed of " << stratum << " at (" << p[0] << ", " << p[1] << ", " << p[2] << ") against stratum "
            << other;
    };
    std::map<std::string, int> pieces;
    for (const auto& [stratum, v] : read_table(name + ".seeds")) {
      ASSERT_EQ(v.size(), 3u);
      check(stratum, {v[0], v[1], v[2]});
      ++pieces[stratum];
    }
    for (const auto& sd : c.subdomains) check(sd.name, *sd.seed);
    if (is_faulted(name)) {
      // The fault cuts every stratum below its tip in two.
      EXPECT_EQ(pieces, (std::map<std::string, int>{{"L1", 2}, {"thin1", 2}, {"L2", 2}, {"thin2", 2}, {"L3", 1}}));
    } else if (name == "hardcorner") {
      // West of fault_a, east of it, and the wedge between the faults.
      EXPECT_EQ(pieces, (std::map<std::string, int>{{"lower", 3}, {"middle", 3}, {"upper", 3}}));
    } else {
      for (const auto& [stratum, n] : pieces) EXPECT_EQ(n, 1) << stratum;
    }
  }
}

TEST(TestdataValid, ModelsHaveTheDescribedSurfaces) {
  auto parts = [](const SurfaceComplex& c) {
    std::map<std::string, std::size_t> out;
    for (const auto& s : c.surfaces) out[s.name] = s.parts.size();
    return out;
  };
  using Parts = std::map<std::string, std::size_t>;
  EXPECT_EQ(
      parts(model("layercake")),
      (Parts{{"h1", 1}, {"h2", 1}, {"bottom", 1}, {"top", 1}, {"west", 3}, {"east", 3}, {"south", 3}, {"north", 3}}));
  EXPECT_EQ(parts(model("faulted")), (Parts{{"h1", 2},
                                            {"h2", 2},
                                            {"h3", 2},
                                            {"h4", 2},
                                            {"fault", 9},
                                            {"bottom", 2},
                                            {"top", 1},
                                            {"west", 5},
                                            {"east", 5},
                                            {"south", 9},
                                            {"north", 9}}));
  EXPECT_EQ(
      parts(model("lens")),
      (Parts{{"h1", 1}, {"lens", 1}, {"bottom", 1}, {"top", 1}, {"west", 2}, {"east", 2}, {"south", 2}, {"north", 2}}));
  EXPECT_EQ(parts(model("hardcorner")), (Parts{{"h1", 3},
                                               {"h2", 3},
                                               {"bottom", 3},
                                               {"top", 3},
                                               {"west", 3},
                                               {"east", 3},
                                               {"south", 6},
                                               {"north", 9},
                                               {"fault_a", 6},
                                               {"fault_b", 3}}));
  EXPECT_EQ(parts(model("faulted_utm")), parts(model("faulted")));
  // The lens is a closed surface apart from every other one.
  const SurfaceComplex& c = model("lens");
  const auto lens = vertices_of(surface(c, "lens"));
  for (const auto& s : c.surfaces) {
    if (s.name == "lens") continue;
    for (std::uint32_t v : vertices_of(s)) EXPECT_FALSE(lens.count(v)) << s.name;
  }
  EXPECT_TRUE(CGAL::is_closed(surface_mesh(c, surface(c, "lens"))));
}

TEST(TestdataValid, HardcornerFaultsMeetAtOneDegree) {
  const SurfaceComplex& c = model("hardcorner");
  const geotet::Surface &a = surface(c, "fault_a"), &b = surface(c, "fault_b");
  // They share the branch line x = 50, y = 40 and nothing else.
  std::set<std::uint32_t> shared;
  const auto va = vertices_of(a);
  for (std::uint32_t v : vertices_of(b))
    if (va.count(v)) shared.insert(v);
  EXPECT_GE(shared.size(), 4u);
  for (std::uint32_t v : shared) {
    EXPECT_EQ(c.vertices[v][0], 50.0);
    EXPECT_EQ(c.vertices[v][1], 40.0);
  }
  // Both planar and vertical, 1 degree apart; the wedge is 40 tan(1 degree) wide at the north wall.
  auto unit_normal = [&](const Triangle& t) {
    const Point n = cross(minus(c.vertices[t[1]], c.vertices[t[0]]), minus(c.vertices[t[2]], c.vertices[t[0]]));
    const double l = std::sqrt(dot(n, n));
    return Point{n[0] / l, n[1] / l, n[2] / l};
  };
  const double cosine = dot(unit_normal(triangles_of(a).at(0)), unit_normal(triangles_of(b).at(0)));
  const double angle = std::acos(std::clamp(cosine, -1.0, 1.0));
  EXPECT_NEAR(angle * 180 / M_PI, 1.0, 1e-6);
  for (const geotet::Surface* s : {&a, &b})
    for (const Triangle& t : triangles_of(*s)) EXPECT_NEAR(std::abs(unit_normal(t)[2]), 0.0, 1e-9) << s->name;
  for (std::uint32_t v : vertices_of(b)) {
    const Point& p = c.vertices[v];
    EXPECT_GE(p[1], 40.0);
    EXPECT_NEAR(p[0], 50 + (p[1] - 40) * std::tan(M_PI / 180), 1e-12);
  }
}

TEST(TestdataValid, FaultedUtmIsFaultedMoved) {
  const SurfaceComplex &f = model("faulted"), &u = model("faulted_utm");
  ASSERT_EQ(u.vertices.size(), f.vertices.size());
  for (std::size_t i = 0; i < f.vertices.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) ASSERT_EQ(u.vertices[i][k], f.vertices[i][k] + kUtmOffset[k]) << "vertex " << i;
  ASSERT_EQ(u.surfaces.size(), f.surfaces.size());
  for (std::size_t s = 0; s < f.surfaces.size(); ++s) {
    EXPECT_EQ(u.surfaces[s].name, f.surfaces[s].name);
    ASSERT_EQ(u.surfaces[s].parts.size(), f.surfaces[s].parts.size());
    for (std::size_t p = 0; p < f.surfaces[s].parts.size(); ++p) {
      EXPECT_EQ(u.surfaces[s].parts[p].sides.front, f.surfaces[s].parts[p].sides.front);
      EXPECT_EQ(u.surfaces[s].parts[p].sides.back, f.surfaces[s].parts[p].sides.back);
      EXPECT_EQ(u.surfaces[s].parts[p].triangles, f.surfaces[s].parts[p].triangles) << f.surfaces[s].name;
    }
  }
  EXPECT_EQ(read_table("faulted_utm.volumes"), read_table("faulted.volumes"));
  auto seeds = read_table("faulted.seeds");
  for (auto& [name, v] : seeds)
    for (std::size_t k = 0; k < 3; ++k) v.at(k) += kUtmOffset[k];
  EXPECT_EQ(read_table("faulted_utm.seeds"), seeds);
}

// ---------------------------------------------------------------------------
// The broken variants: each has its defect, layercake (the control) has not,
// and no other surfaces meet improperly.

using Contacts = std::map<std::pair<std::string, std::string>, int>;
std::set<std::pair<std::string, std::string>> contact_pairs(const Contacts& c) {
  std::set<std::pair<std::string, std::string>> out;
  for (const auto& [p, n] : c) out.insert(p);
  return out;
}

TEST(TestdataBroken, VariantsKeepLayercakesLabels) {
  const SurfaceComplex& base = model("layercake");
  for (const std::string& name : kBroken) {
    SCOPED_TRACE(name);
    const SurfaceComplex& c = model(name);
    ASSERT_EQ(c.subdomains.size(), base.subdomains.size());
    for (std::size_t i = 0; i < c.subdomains.size(); ++i) EXPECT_EQ(c.subdomains[i].name, base.subdomains[i].name);
    for (const auto& s : base.surfaces) {
      ASSERT_GE(c.find_surface(s.name), 0) << s.name;
      const auto& t = surface(c, s.name);
      ASSERT_EQ(t.parts.size(), s.parts.size());
      for (std::size_t p = 0; p < s.parts.size(); ++p) EXPECT_EQ(t.parts[p].sides, s.parts[p].sides) << s.name;
    }
    EXPECT_TRUE(fs::exists(testdata_dir() / (name + ".seeds")));
  }
}

TEST(TestdataBroken, CrossingCutsThroughH1) {
  const SurfaceComplex& c = model("broken_crossing");
  int crossings = 0;
  for (const Triangle& a : triangles_of(surface(c, "crossing")))
    for (const Triangle& b : triangles_of(surface(c, "h1")))
      if (CGAL::do_intersect(tri3(c, a), tri3(c, b))) ++crossings;
  EXPECT_GT(crossings, 0);
  EXPECT_EQ(contact_pairs(improper_contacts(c)), (std::set<std::pair<std::string, std::string>>{{"crossing", "h1"}}));
  // It shares no vertex with h1.
  const auto h1 = vertices_of(surface(c, "h1"));
  for (std::uint32_t v : vertices_of(surface(c, "crossing"))) EXPECT_FALSE(h1.count(v));
  EXPECT_TRUE(improper_contacts(model("layercake")).empty());
}

TEST(TestdataBroken, TJunctionBetweenH1AndWest) {
  EXPECT_EQ(t_junction_vertices(model("broken_tjunction"), "h1", "west"), 1);
  EXPECT_EQ(t_junction_vertices(model("layercake"), "h1", "west"), 0);
  EXPECT_EQ(contact_pairs(improper_contacts(model("broken_tjunction"))),
            (std::set<std::pair<std::string, std::string>>{{"h1", "west"}}));
}

TEST(TestdataBroken, HoleInH1) {
  const SurfaceComplex& c = model("broken_hole");
  const std::vector<Edge> free_edges = free_edges_of(c, "h1");
  ASSERT_GE(free_edges.size(), 3u);
  EXPECT_EQ(all_free_edges(c).size(), free_edges.size());
  // One closed loop strictly inside the box.
  std::map<std::uint32_t, int> degree;
  for (const Edge& e : free_edges) {
    EXPECT_TRUE(strictly_inside_box_sides(c.vertices[e.first]) && strictly_inside_box_sides(c.vertices[e.second]));
    ++degree[e.first], ++degree[e.second];
  }
  for (const auto& [v, d] : degree) EXPECT_EQ(d, 2);
  EXPECT_EQ(degree.size(), free_edges.size());
  EXPECT_TRUE(free_edges_of(model("layercake"), "h1").empty());
  EXPECT_TRUE(improper_contacts(c).empty());
}

TEST(TestdataBroken, H2SelfIntersects) {
  const SurfaceComplex& c = model("broken_selfintersect");
  EXPECT_TRUE(CGAL::Polygon_mesh_processing::does_self_intersect(surface_mesh(c, surface(c, "h2"))));
  EXPECT_FALSE(CGAL::Polygon_mesh_processing::does_self_intersect(
      surface_mesh(model("layercake"), surface(model("layercake"), "h2"))));
  EXPECT_EQ(contact_pairs(improper_contacts(c)), (std::set<std::pair<std::string, std::string>>{{"h2", "h2"}}));
  EXPECT_TRUE(all_free_edges(c).empty());
}

TEST(TestdataBroken, GapBetweenH1AndEast) {
  const SurfaceComplex& c = model("broken_gap");
  const std::vector<Edge> free_edges = free_edges_of(c, "h1");
  ASSERT_FALSE(free_edges.empty());
  for (const Edge& e : free_edges) {
    EXPECT_GT(c.vertices[e.first][0], 100 - 1e-3);
    EXPECT_GT(c.vertices[e.second][0], 100 - 1e-3);
    EXPECT_TRUE(c.vertices[e.first][0] < 100 || c.vertices[e.second][0] < 100);  // not on the wall
  }
  // h1 and east share only the two corners; the wall itself is sealed as in layercake.
  const auto east = vertices_of(surface(c, "east"));
  int shared = 0;
  for (std::uint32_t v : vertices_of(surface(c, "h1"))) shared += static_cast<int>(east.count(v));
  EXPECT_EQ(shared, 2);
  const SurfaceComplex& base = model("layercake");
  const auto base_east = vertices_of(surface(base, "east"));
  int base_shared = 0;
  for (std::uint32_t v : vertices_of(surface(base, "h1"))) base_shared += static_cast<int>(base_east.count(v));
  EXPECT_GT(base_shared, 2);
  EXPECT_TRUE(improper_contacts(c).empty());
}

}  // namespace
