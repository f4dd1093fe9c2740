// geo-mesh's library: CGAL's pair order, the thickness rule, and the checks a
// mesh must pass against its input (they use only the TetMesh and the input
// complex, so they can run on any model): every tetrahedron's subdomain is the
// stratum its centroid lies in, every stratum keeps its volume within 1
// percent, boundary vertices lie on the input surfaces, tetrahedra are
// positively oriented and no vertex is isolated.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include <tbb/global_control.h>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/medit.hpp"
#include "geotet/mesher.hpp"
#include "geotet/model_io.hpp"
#include "geotet/quality.hpp"
#include "mesher/hard_places.hpp"
#include "mesher/sizing.hpp"
#include "mesher/surface_index.hpp"

using namespace geotet;

namespace {

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

std::string testdata(const std::string& name) { return std::string(GEOTET_SOURCE_DIR) + "/testdata/" + name; }

// A quad as two triangles whose normals point along `normal`.
void add_quad(ComplexBuilder& b, const Point& p0, const Point& p1, const Point& p2, const Point& p3,
              const Point& normal) {
  const std::uint32_t v[4] = {b.add_vertex(p0), b.add_vertex(p1), b.add_vertex(p2), b.add_vertex(p3)};
  const Point* p[4] = {&p0, &p1, &p2, &p3};
  for (const auto& [i, j, k] : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
    if (dot(area_normal(*p[i], *p[j], *p[k]), normal) > 0)
      b.add_triangle({v[i], v[j], v[k]});
    else
      b.add_triangle({v[i], v[k], v[j]});
  }
}

// The unit cube cut by the plane z = 0.5: "below" (1) and "above" (2). The
// middle plane's normal points up, or down when `flip_middle`.
SurfaceComplex split_cube(bool flip_middle) {
  SurfaceComplex c;
  ComplexBuilder b(c);
  const double z[3] = {0, 0.5, 1};
  b.begin_surface("bottom", SurfaceKind::boundary, "");
  b.begin_part().sides = {0, 1};
  add_quad(b, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, -1});
  b.begin_surface("middle", SurfaceKind::horizon, "");
  b.begin_part().sides = flip_middle ? SidePair{1, 2} : SidePair{2, 1};
  add_quad(b, {0, 0, 0.5}, {1, 0, 0.5}, {1, 1, 0.5}, {0, 1, 0.5}, {0, 0, flip_middle ? -1.0 : 1.0});
  b.begin_surface("top", SurfaceKind::boundary, "");
  b.begin_part().sides = {0, 2};
  add_quad(b, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {0, 0, 1});
  // Walls, one part per stratum: (fixed axis, its value, outward normal).
  struct Wall {
    const char* name;
    int axis;
    double at;
  };
  for (const Wall& w : {Wall{"west", 0, 0}, Wall{"east", 0, 1}, Wall{"south", 1, 0}, Wall{"north", 1, 1}}) {
    b.begin_surface(w.name, SurfaceKind::boundary, "");
    Point n{0, 0, 0};
    n[w.axis] = w.at == 0 ? -1 : 1;
    for (int layer = 0; layer < 2; ++layer) {
      b.begin_part().sides = {0, layer + 1};
      auto at = [&](double s, double zz) {
        Point p{0, 0, zz};
        p[w.axis] = w.at;
        p[1 - w.axis] = s;
        return p;
      };
      add_quad(b, at(0, z[layer]), at(1, z[layer]), at(1, z[layer + 1]), at(0, z[layer + 1]), n);
    }
  }
  c.subdomains.push_back({1, "below", Point{0.5, 0.5, 0.25}, std::nullopt});
  c.subdomains.push_back({2, "above", Point{0.5, 0.5, 0.75}, std::nullopt});
  return c;
}

// Analytic stratum volumes from a testdata NAME.volumes file ("name volume" lines).
std::map<std::string, double> read_volumes(const std::string& path) {
  std::map<std::string, double> volumes;
  std::ifstream in(path);
  std::string name;
  double v = 0;
  while (in >> name >> v) volumes[name] = v;
  return volumes;
}

MeshOptions quick_options(double cell_size) {
  MeshOptions o;
  o.cell_size = cell_size;
  o.threads = 1;
  return o;
}

// What check_mesh measured, for the test log.
struct MeshCheck {
  std::size_t tetrahedra = 0;
  std::size_t centroid_mismatches = 0;
  std::size_t far_mismatches = 0;  // of those, centroids farther than the facet distance from any surface
  std::size_t triangle_surface_mismatches = 0;
  std::size_t triangle_mismatches_at_hard_places = 0;  // of those, where the input's angles bound the mesh
  double worst_volume_error = 0;                       // relative
  std::string worst_stratum;
  double max_distance = 0;  // of boundary vertices, relative to the diagonal
  double min_dihedral = 180, max_dihedral = 0;
  std::size_t below_10 = 0;
};

// Faces of the tetrahedra used by more than two of them, or that bound the
// mesh or separate two strata without being one of its surface triangles.
std::size_t conformity_faults(const TetMesh& mesh) {
  auto key = [](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    std::array<std::uint32_t, 3> k{a, b, c};
    std::sort(k.begin(), k.end());
    return k;
  };
  std::map<std::array<std::uint32_t, 3>, std::vector<int>> uses;
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
    const Tetrahedron& t = mesh.tetrahedra[i];
    for (int f = 0; f < 4; ++f)
      uses[key(t[(f + 1) & 3], t[(f + 2) & 3], t[(f + 3) & 3])].push_back(mesh.tetrahedron_refs[i]);
  }
  std::set<std::array<std::uint32_t, 3>> surface;
  for (const Triangle& t : mesh.triangles) surface.insert(key(t[0], t[1], t[2]));
  std::size_t faults = 0;
  for (const auto& [face, refs] : uses)
    faults += refs.size() > 2 || ((refs.size() == 1 || refs[0] != refs[1]) && !surface.count(face));
  return faults;
}

// The checks every mesh must pass against its input complex. A tetrahedron may
// carry another stratum than its centroid's only where the mesh's interface
// departs from the input's within the facet distance (it cuts an unprotected
// crease, such as the lens's ridges, or a sliver straddles a plane): its
// centroid must then lie within `near` (the largest facet distance) of an
// input surface, and such tetrahedra must be rare.
// Where the input's angles bound the mesh (`explained`: a 1-degree wedge
// thinner than the size), triangles of one surface may lie nearer the other
// one; those are counted apart and not held against the 1 percent rule.
MeshCheck check_mesh(const SurfaceComplex& complex, const TetMesh& mesh, const std::string& label, double near = 0,
                     const HardPlaces* explained = nullptr) {
  MeshCheck r;
  r.tetrahedra = mesh.tetrahedra.size();
  EXPECT_GT(mesh.tetrahedra.size(), 0u) << label;
  EXPECT_EQ(mesh.tetrahedra.size(), mesh.tetrahedron_refs.size()) << label;
  EXPECT_EQ(mesh.triangles.size(), mesh.triangle_refs.size()) << label;
  const SurfaceIndex index(complex);
  std::vector<bool> used(mesh.vertices.size(), false);
  std::size_t non_positive = 0;
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
    const Tetrahedron& t = mesh.tetrahedra[i];
    const Point &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]], &d = mesh.vertices[t[3]];
    for (std::uint32_t v : t) used[v] = true;
    if (signed_volume(a, b, c, d) <= 0) ++non_positive;
    const Point centroid = 0.25 * (a + b + c + d);
    const int located = index.locate(centroid);
    if (located != mesh.tetrahedron_refs[i]) {
      if (index.closest(centroid).distance > near && ++r.far_mismatches <= 5)
        ADD_FAILURE() << label << ": tetrahedron " << i + 1 << " has subdomain " << mesh.tetrahedron_refs[i]
                      << " but its centroid (" << centroid[0] << ", " << centroid[1] << ", " << centroid[2]
                      << ") lies in " << located << ", " << index.closest(centroid).distance
                      << " from the nearest input surface";
      ++r.centroid_mismatches;
    }
    const TetQuality q = tet_quality(a, b, c, d);
    r.min_dihedral = std::min(r.min_dihedral, q[Metric::min_dihedral]);
    r.max_dihedral = std::max(r.max_dihedral, q[Metric::max_dihedral]);
    r.below_10 += q[Metric::min_dihedral] < 10;
  }
  EXPECT_EQ(r.far_mismatches, 0u) << label << ": tetrahedra labelled with another stratum than their centroid's";
  EXPECT_LE(r.centroid_mismatches, mesh.tetrahedra.size() / 1000) << label;
  EXPECT_EQ(non_positive, 0u) << label << ": tetrahedra not positively oriented";
  EXPECT_EQ(conformity_faults(mesh), 0u) << label << ": faces not shared properly";
  std::size_t isolated = 0;
  for (bool u : used) isolated += !u;
  EXPECT_EQ(isolated, 0u) << label << ": vertices used by no tetrahedron";
  // Triangles: ref = the surface they lie on (the nearest input triangle to the centroid).
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Triangle& t = mesh.triangles[i];
    const Point centroid = (1.0 / 3) * (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]);
    const SurfaceIndex::Hit near = index.closest(centroid);
    if (static_cast<int>(index.triangles()[near.triangle].surface) + 1 != mesh.triangle_refs[i]) {
      if (explained && explained->bounds_angles_at(centroid))
        ++r.triangle_mismatches_at_hard_places;
      else
        ++r.triangle_surface_mismatches;
    }
  }
  // A triangle whose centroid is nearest another surface can only be at a junction.
  EXPECT_LE(r.triangle_surface_mismatches, mesh.triangles.size() / 100 + 1) << label;
  const FidelityReport fidelity = check_fidelity(mesh, complex);
  for (const StratumFidelity& s : fidelity.strata) {
    EXPECT_LE(s.relative_error, 0.01) << label << ": stratum " << s.id << " '" << s.name << "' mesh volume "
                                      << s.mesh_volume << ", enclosed " << s.model_volume;
    if (s.relative_error >= r.worst_volume_error) r.worst_volume_error = s.relative_error, r.worst_stratum = s.name;
  }
  r.max_distance = fidelity.max_distance;
  EXPECT_LE(fidelity.max_distance, 1e-6) << label << ": boundary vertices off the input surfaces";
  // Names carried into the mesh.
  for (const Subdomain& s : complex.subdomains)
    if (!s.name.empty()) EXPECT_EQ(mesh.subdomain_names.at(s.id), s.name) << label;
  for (std::size_t s = 0; s < complex.surfaces.size(); ++s)
    EXPECT_EQ(mesh.surface_names.at(static_cast<int>(s) + 1), complex.surfaces[s].name) << label;
  return r;
}

void print(const std::string& label, const MeshResult& result, const MeshCheck& c) {
  std::cout << "[ mesh     ] " << label << ": " << result.mesh.vertices.size() << " vertices, " << c.tetrahedra
            << " tets, " << result.seconds << " s; worst volume error " << 100 * c.worst_volume_error << " % ("
            << c.worst_stratum << "); centroid in another stratum " << c.centroid_mismatches << " (all within the "
            << "facet distance of a surface: " << (c.far_mismatches == 0 ? "yes" : "no")
            << "); triangles nearest another "
            << "surface " << c.triangle_surface_mismatches << "; dihedral " << c.min_dihedral << " to "
            << c.max_dihedral << " deg, " << c.below_10 << " under 10\n";
}

double largest_facet_distance(const MeshResult& result) {
  double d = 0;
  for (double x : result.sizing.patch_facet_distance) d = std::max(d, x);
  return d;
}

SurfaceComplex read_testdata(const std::string& name) { return read_models({testdata(name + ".gtc")}); }

// Meshes a testdata model and runs every check, including the analytic volumes.
void mesh_testdata(const std::string& name, const MeshOptions& options, const std::string& label) {
  const std::string path = testdata(name + ".gtc");
  if (!exists(path)) GTEST_SKIP() << path << " is absent";
  const SurfaceComplex complex = read_testdata(name);
  // The enclosed volumes (divergence theorem) agree with the closed forms.
  for (const auto& [stratum, volume] : read_volumes(testdata(name + ".volumes"))) {
    bool found = false;
    for (const auto& [id, v] : enclosed_volumes(complex))
      if (complex.find_subdomain(id) && complex.find_subdomain(id)->name == stratum) {
        EXPECT_NEAR(v, volume, 1e-9 * volume) << name << " " << stratum;
        found = true;
      }
    EXPECT_TRUE(found) << stratum;
  }
  const MeshResult result = mesh_complex(complex, options);
  const MeshCheck check = check_mesh(complex, result.mesh, label, largest_facet_distance(result));
  print(label, result, check);
  // The sliver removal's promise on models whose own angles allow it, with
  // the sequential mesher and with CGAL's parallel one (no exuder; flat
  // tetrahedra on surfaces and slivers on two feature-curve vertices, which
  // the flips, the surface diagonal moves and the edge splits take out).
  if (options.improve) EXPECT_GE(check.min_dihedral, 10.0) << label;
}

}  // namespace

// CGAL's pair order (facts.md): our (front, back) becomes CGAL's (back, front).
// With it wrong, every tetrahedron of the split cube would carry the other label.
TEST(MesherPairOrder, SplitCubeLabelsMatchTheSideOfTheirCentroid) {
  for (const bool flip : {false, true}) {
    const SurfaceComplex complex = split_cube(flip);
    MeshOptions o = quick_options(0.25);
    const MeshResult result = mesh_complex(complex, o);
    const std::string label = flip ? "split cube, middle normal down" : "split cube, middle normal up";
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < result.mesh.tetrahedra.size(); ++i) {
      const Tetrahedron& t = result.mesh.tetrahedra[i];
      double z = 0;
      for (std::uint32_t v : t) z += result.mesh.vertices[v][2] / 4;
      wrong += result.mesh.tetrahedron_refs[i] != (z < 0.5 ? 1 : 2);
    }
    EXPECT_EQ(wrong, 0u) << label;
    const MeshCheck check = check_mesh(complex, result.mesh, label);
    print(label, result, check);
    // Triangles on the middle plane face the front of their part: up when its front is "above".
    for (std::size_t i = 0; i < result.mesh.triangles.size(); ++i) {
      if (result.mesh.triangle_refs[i] != 2) continue;
      const Triangle& t = result.mesh.triangles[i];
      const Point n = area_normal(result.mesh.vertices[t[0]], result.mesh.vertices[t[1]], result.mesh.vertices[t[2]]);
      EXPECT_GT(flip ? -n[2] : n[2], 0) << label << ": triangle " << i + 1;
    }
  }
}

TEST(MesherThickness, FindsTheThinLayersOfTheFaultedModel) {
  if (!exists(testdata("faulted.gtc"))) GTEST_SKIP() << "testdata/faulted.gtc is absent";
  const SurfaceComplex complex = read_testdata("faulted");
  const SurfaceIndex index(complex);
  const std::vector<StratumThickness> t = measure_thickness(complex, index);
  for (const Subdomain& s : complex.subdomains) {
    const bool thin = s.name.rfind("thin", 0) == 0;
    std::cout << "[ thickness] " << s.name << ": " << t[s.id].thickness << " (min " << t[s.id].minimum << ", median "
              << t[s.id].median << ", " << t[s.id].samples << " samples)\n";
    if (thin) {
      EXPECT_NEAR(t[s.id].thickness, 2.0, 0.05) << s.name;
    } else {
      EXPECT_GT(t[s.id].thickness, 5.0) << s.name;
    }
  }
}

TEST(MesherThickness, SplitCubeHalves) {
  const SurfaceComplex complex = split_cube(false);
  const SurfaceIndex index(complex);
  const std::vector<StratumThickness> t = measure_thickness(complex, index);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[1].thickness, 0.5, 1e-9);
  EXPECT_NEAR(t[2].thickness, 0.5, 1e-9);
}

TEST(MesherSizing, RequestedDistanceTooCoarseForAThinLayerIsRefinedOrRefused) {
  if (!exists(testdata("faulted.gtc"))) GTEST_SKIP() << "testdata/faulted.gtc is absent";
  const SurfaceComplex complex = read_testdata("faulted");
  const SurfaceIndex index(complex);
  MeshOptions o;
  o.cell_size = 20;      // ten times the thin layers' thickness
  o.facet_distance = 2;  // equal to it: the paper's failure (facts.md)
  const SizingPlan plan = plan_sizes(complex, o, measure_thickness(complex, index));
  // Both thin layers, facet size (20 > 4 x 2) and facet distance (2 > 2 / 5), each said once.
  ASSERT_EQ(plan.refined_requested.size(), 4u);
  for (const std::string& layer : {"thin1", "thin2"})
    for (const std::string& what : {"facet size 20 ", "facet distance 2 "}) {
      std::size_t found = 0;
      for (const std::string& m : plan.refined_requested)
        found += m.find(layer) != std::string::npos && m.find(what) != std::string::npos;
      EXPECT_EQ(found, 1u) << layer << ", " << what;
    }
  const std::vector<PatchSource> patches = patch_sources(complex);
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const SidePair& sides = complex.surfaces[patches[p].surface].parts[patches[p].part].sides;
    bool bounds_thin = false;
    for (int id : {sides.front, sides.back})
      if (id > 0 && complex.find_subdomain(id)->name.rfind("thin", 0) == 0) bounds_thin = true;
    if (bounds_thin) {
      EXPECT_LE(plan.patch_facet_distance[p], 0.41) << p;
      EXPECT_LE(plan.patch_facet_size[p], 8.1) << p;
    } else {
      EXPECT_EQ(plan.patch_facet_distance[p], 2) << p;
      EXPECT_EQ(plan.patch_facet_size[p], 20) << p;
    }
  }
  o.strict_sizes = true;
  try {
    plan_sizes(complex, o, measure_thickness(complex, index));
    ADD_FAILURE() << "--strict-sizes accepted a facet distance the thin layers cannot take";
  } catch (const RejectedError& e) {
    EXPECT_NE(e.formatted().find("thin1"), std::string::npos) << e.formatted();
    EXPECT_NE(e.formatted().find("strict"), std::string::npos) << e.formatted();
  }
}

TEST(MesherSizing, PerStratumAndPerSurfaceSizes) {
  const SurfaceComplex complex = split_cube(false);
  const SurfaceIndex index(complex);
  MeshOptions o;
  o.cell_size = 0.3;
  o.stratum_cell_sizes["above"] = 0.1;
  o.stratum_cell_sizes["1"] = 0.2;
  o.surface_facet_sizes["top"] = 0.05;
  const SizingPlan plan = plan_sizes(complex, o, measure_thickness(complex, index));
  EXPECT_EQ(plan.cell_size[1], 0.2);
  EXPECT_EQ(plan.cell_size[2], 0.1);
  const std::vector<PatchSource> patches = patch_sources(complex);
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const std::string& name = complex.surfaces[patches[p].surface].name;
    const SidePair& sides = complex.surfaces[patches[p].surface].parts[patches[p].part].sides;
    const double expected = name == "top" ? 0.05 : (sides.front == 2 || sides.back == 2 ? 0.1 : 0.2);
    EXPECT_EQ(plan.patch_facet_size[p], expected) << name;
  }
  o.stratum_cell_sizes["nonesuch"] = 1;
  EXPECT_THROW(plan_sizes(complex, o, {}), RejectedError);
  o.stratum_cell_sizes.erase("nonesuch");
  o.surface_facet_distances["nonesuch"] = 1;
  EXPECT_THROW(plan_sizes(complex, o, {}), RejectedError);
  o.surface_facet_distances.clear();
  // An option's bad value is a usage error (exit 2, the same as a word would
  // be), naming the option: negative, far larger than the model, or so small
  // that the mesh could never be finished.
  for (double bad : {-1.0, 1e300, 1e-300}) {
    o.cell_size = bad;
    try {
      plan_sizes(complex, o, {});
      ADD_FAILURE() << "--cell-size " << bad << " was accepted";
    } catch (const RejectedError&) {
      ADD_FAILURE() << "--cell-size " << bad << ": a rejected input, not a usage error";
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), kExitFailure);
      EXPECT_NE(e.formatted().find("--cell-size"), std::string::npos) << e.formatted();
    }
  }
  o.cell_size.reset();
  o.facet_distance = 1e-300;
  EXPECT_THROW(plan_sizes(complex, o, {}), Error);
}

// The ranges of check_mesh_options: where CGAL is known to end, and numbers.
TEST(MesherGuards, OptionValuesOutOfRangeAreUsageErrors) {
  const std::vector<std::pair<std::string, std::function<void(MeshOptions&)>>> cases{
      {"--radius-edge", [](MeshOptions& o) { o.radius_edge = 1.5; }},
      {"--radius-edge", [](MeshOptions& o) { o.radius_edge = std::nan(""); }},
      {"--facet-angle", [](MeshOptions& o) { o.facet_angle = 35; }},
      {"--feature-angle", [](MeshOptions& o) { o.feature_angle = -1; }},
      {"--grade", [](MeshOptions& o) { o.grade = 1e300; }},
      {"--odt-time", [](MeshOptions& o) { o.odt.time_limit = -1; }},
      {"--exude-bound", [](MeshOptions& o) { o.exude.sliver_bound = 90; }},
      {"--lloyd-iterations", [](MeshOptions& o) { o.lloyd.max_iterations = -1; }},
      {"--time-limit", [](MeshOptions& o) { o.time_limit = 1e300; }},
      {"--time-limit refinement", [](MeshOptions& o) { o.phase_time_limits["refinement"] = -2; }},
      {"--edge-min-size", [](MeshOptions& o) { o.edge_min_size = std::numeric_limits<double>::infinity(); }},
      {"--threads", [](MeshOptions& o) { o.threads = -1; }},
  };
  check_mesh_options(MeshOptions{});  // the defaults pass
  for (const auto& [option, set] : cases) {
    MeshOptions o;
    set(o);
    try {
      check_mesh_options(o);
      ADD_FAILURE() << option << ": accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), kExitFailure) << option;
      EXPECT_EQ(e.formatted().rfind(option + ": ", 0), 0u) << option << ": " << e.formatted();
    }
  }
}

TEST(MesherGuards, UnlabelledPartsAreRejected) {
  SurfaceComplex complex = split_cube(false);
  complex.surfaces[1].parts[0].sides = {-1, -1};
  try {
    mesh_complex(complex, quick_options(0.25));
    ADD_FAILURE() << "an unlabelled part was accepted";
  } catch (const RejectedError& e) {
    EXPECT_NE(e.formatted().find("middle"), std::string::npos) << e.formatted();
  }
}

TEST(MesherGuards, MaxVerticesStopsAndReturnsNothing) {
  MeshOptions o = quick_options(0.05);
  o.max_vertices = 200;
  try {
    mesh_complex(split_cube(false), o);
    ADD_FAILURE() << "--max-vertices did not stop the mesher";
  } catch (const RejectedError& e) {
    EXPECT_NE(e.formatted().find("max-vertices"), std::string::npos) << e.formatted();
  }
}

TEST(MesherGuards, ExternalStopStopsTheMesher) {
  std::atomic<bool> stop{true};
  MeshOptions o = quick_options(0.02);
  o.stop = &stop;
  EXPECT_THROW(mesh_complex(split_cube(false), o), RejectedError);
}

// A stop names the phase and the budget that stopped it.
TEST(MesherGuards, PhaseTimeAndMemoryBudgetsStopWithTheirPhase) {
  const SurfaceComplex complex = split_cube(false);
  auto stop_message = [&](const MeshOptions& o) {
    try {
      mesh_complex(complex, o);
    } catch (const RejectedError& e) {
      return e.formatted();
    }
    return std::string("not stopped");
  };
  MeshOptions o = quick_options(0.02);
  o.phase_time_limits = {{"refinement", 0.05}};
  std::string m = stop_message(o);
  EXPECT_NE(m.find("stopped during refinement: it ran past its time limit of 0.05 s (--time-limit refinement=0.05)"),
            std::string::npos)
      << m;
  // One byte is below what the process holds already: named as such, before meshing.
  o = quick_options(0.02);
  o.max_memory = 1;
  try {
    mesh_complex(complex, o);
    ADD_FAILURE() << "a one-byte memory budget was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.formatted().rfind("--max-memory: ", 0), 0u) << e.formatted();
    EXPECT_NE(e.formatted().find("is below the"), std::string::npos) << e.formatted();
  }
  // 30 MB above what it holds now: the refinement at 0.02 passes it and stops.
  double pages = 0, resident_pages = 0;
  std::ifstream("/proc/self/statm") >> pages >> resident_pages;
  o.max_memory = resident_pages * static_cast<double>(sysconf(_SC_PAGESIZE)) + 30e6;
  m = stop_message(o);
  EXPECT_NE(m.find("memory use passed"), std::string::npos) << m;
  EXPECT_NE(m.find("nothing was written"), std::string::npos) << m;
  o = quick_options(0.02);
  o.phase_time_limits = {{"odt", 3}};
  EXPECT_THROW(mesh_complex(complex, o), Error);
  o.phase_time_limits = {{"protection", -1}};
  EXPECT_THROW(mesh_complex(complex, o), Error);
  EXPECT_GT(memory_budget(-1), 0);
  EXPECT_EQ(memory_budget(0), 0);
  EXPECT_EQ(memory_budget(5e9), 5e9);
}

// "Run after run" means separate processes: within one process CGAL's sets of
// handles, ordered by address, follow the heap's history. Each run is forked.
TEST(MesherDeterminism, OneThreadGivesTheSameBytesRunAfterRun) {
  const SurfaceComplex complex = split_cube(true);
  MeshOptions o = quick_options(0.2);
  std::vector<std::string> outputs;
  for (int run = 0; run < 2; ++run) {
    char path[] = "/tmp/geotet-mesher-XXXXXX";
    const int fd = ::mkstemp(path);
    ASSERT_GE(fd, 0);
    ::close(fd);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      std::ofstream out(path);
      write_medit(out, mesh_complex(complex, o).mesh);
      out.close();
      std::_Exit(out ? 0 : 1);
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    std::ifstream in(path);
    outputs.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    ::unlink(path);
  }
  EXPECT_GT(outputs[0].size(), 1000u);
  EXPECT_TRUE(outputs[0] == outputs[1]) << "two sequential runs differ";
}

TEST(MesherTestdata, Layercake) { mesh_testdata("layercake", quick_options(12), "layercake, cell size 12"); }

TEST(MesherTestdata, Lens) { mesh_testdata("lens", quick_options(12), "lens, cell size 12"); }

TEST(MesherTestdata, Faulted) { mesh_testdata("faulted", quick_options(12), "faulted, cell size 12"); }

// The paper's failure case (facts.md): sizes ten times a thin layer's thickness
// and a facet distance equal to it. geo-mesh refines and keeps the thin layers.
TEST(MesherTestdata, FaultedWithTheSizesThatLostThinLayers) {
  MeshOptions o = quick_options(20);
  o.facet_distance = 2;
  mesh_testdata("faulted", o, "faulted, cell size 20, facet distance 2");
}

TEST(MesherTestdata, FaultedInParallel) {
  MeshOptions o = quick_options(12);
  o.threads = 2;
  mesh_testdata("faulted", o, "faulted, cell size 12, 2 threads");
}

// The faulted model moved to UTM-size coordinates (not by a round offset).
TEST(MesherTestdata, FaultedAtUtmCoordinates) {
  mesh_testdata("faulted_utm", quick_options(12), "faulted_utm, cell size 12");
}

// Every option at its default, as a user runs it. Before edge contraction the
// sliver removal stopped at 9.08 degrees here (two free vertices holding a
// sliver that no move of one alone improves).
TEST(MesherTestdata, FaultedWithDefaults) { mesh_testdata("faulted", MeshOptions{}, "faulted, defaults"); }

// Two faults meeting at 1 degree (testdata/hardcorner): the default budget
// suffices, every stratum keeps its volume, the hard places are reported
// before meshing, and every tetrahedron left under 5 degrees is where those
// places bound the angles (no tetrahedron in a 1-degree wedge can do better).
TEST(MesherTestdata, HardCornerFinishesAndExplainsItsSlivers) {
  const std::string path = testdata("hardcorner.gtc");
  if (!exists(path)) GTEST_SKIP() << path << " is absent";
  const SurfaceComplex complex = read_testdata("hardcorner");
  std::vector<std::string> warnings;
  const MeshResult result =
      mesh_complex(complex, MeshOptions{}, {}, [&](const std::string& m) { warnings.push_back(m); });
  const HardPlaces places = hard_places(complex, result.sizing);
  const MeshCheck check =
      check_mesh(complex, result.mesh, "hardcorner, defaults", largest_facet_distance(result), &places);
  print("hardcorner, defaults", result, check);
  // The wedge is thinner than the facet distance for most of its length: the
  // mesh's fault triangles there cannot tell the two faults apart (measured:
  // 298 of 6625 triangles nearer the other fault, all in the wedge).
  std::cout << "[ mesh     ] hardcorner: " << check.triangle_mismatches_at_hard_places
            << " triangles nearer another surface where the 1-degree places bound the mesh\n";
  // One warning per kind of hard place, with the count and the worst three.
  std::size_t corners = 0, tangent = 0, wedges = 0;
  for (const std::string& w : warnings) {
    if (w.find("hard places: 4 feature corners where curves meet under 5 degrees (the worst 3: 1.00 degrees at") == 0)
      corners = 4;
    if (w.find("junctions where surfaces meet at small angles (the worst 3: 1.00 degrees at") != std::string::npos)
      ++tangent;
    wedges += w.find("thick between 'fault_a' and 'fault_b'") != std::string::npos &&
              w.find("the mesh cannot separate the two surfaces there") != std::string::npos;
  }
  EXPECT_EQ(corners, 4u) << "the branch line meets bottom, h1, h2 and top";
  EXPECT_GT(tangent, 0u);
  EXPECT_EQ(wedges, 3u) << "each stratum's piece of the wedge is thinner than the facet distance";
  EXPECT_EQ(result.fidelity.strata.size(), 3u);
  EXPECT_EQ(result.below_5_at_hard_places, result.below_5_degrees) << "slivers away from the hard places";
}

TEST(MesherRealData, RingModelA1) {
  const std::string path = std::string(GEOTET_SHARED_DATA) + "/ringmesh_modelA1/modelA1.ml";
  if (!exists(path)) GTEST_SKIP() << path << " is absent";
  SurfaceComplex complex;
  try {
    complex = read_models({path});
    check_meshable(complex);
  } catch (const Error& e) {
    FAIL() << "modelA1.ml is present but cannot be meshed: " << e.formatted();
  }
  Point lo = complex.vertices.front(), hi = lo;
  for (const Point& p : complex.vertices)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  MeshOptions o = quick_options(distance(lo, hi) / 12);
  const MeshResult result = mesh_complex(complex, o);
  const MeshCheck check = check_mesh(complex, result.mesh, "RING model A1", largest_facet_distance(result));
  print("RING model A1, cell size diagonal/12", result, check);
}

namespace {

// Volume per subdomain id.
std::map<int, double> volumes_by_ref(const TetMesh& mesh) {
  std::map<int, double> v;
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
    const Tetrahedron& t = mesh.tetrahedra[i];
    v[mesh.tetrahedron_refs[i]] +=
        signed_volume(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], mesh.vertices[t[3]]);
  }
  return v;
}

// Adds tetrahedron t (turned positive) of stratum ref to m.
void add_tetrahedron(TetMesh& m, Tetrahedron t, int ref) {
  const auto& v = m.vertices;
  if (signed_volume(v[t[0]], v[t[1]], v[t[2]], v[t[3]]) < 0) std::swap(t[0], t[1]);
  m.tetrahedra.push_back(t);
  m.tetrahedron_refs.push_back(ref);
}

// A fan of tetrahedra of stratum ref around the edge ab, from vertex `first`
// through new vertices at `between` to vertex `last`; `boundary` gets each
// fan face that does not contain ab (u, v, w).
void add_fan(TetMesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t first, const std::vector<Point>& between,
             std::uint32_t last, int ref,
             const std::function<void(std::uint32_t, std::uint32_t, std::uint32_t)>& boundary) {
  std::vector<std::uint32_t> arc{first};
  for (const Point& p : between) {
    m.vertices.push_back(p);
    arc.push_back(static_cast<std::uint32_t>(m.vertices.size() - 1));
  }
  arc.push_back(last);
  for (std::size_t i = 0; i + 1 < arc.size(); ++i) {
    add_tetrahedron(m, {a, b, arc[i], arc[i + 1]}, ref);
    boundary(a, arc[i], arc[i + 1]);
    boundary(b, arc[i], arc[i + 1]);
  }
}

// improve_mesh on a copy of `raw` with at most `threads` threads.
std::pair<TetMesh, ImproveReport> improve_on_threads(const TetMesh& raw, const SurfaceIndex& index,
                                                     const ImproveOptions& io, int threads) {
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  TetMesh m = raw;
  const ImproveReport r = improve_mesh(m, &index, io);
  return {std::move(m), r};
}

}  // namespace

TEST(MeshImprove, DihedralAngleOfRegularFlatAndInvertedTetrahedra) {
  const Point a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
  const double regular = std::acos(1.0 / 3) * 180 / M_PI;
  EXPECT_NEAR(min_dihedral_angle(b, a, c, d), regular, 1e-9);
  EXPECT_LT(min_dihedral_angle(a, b, c, d), 0);              // inverted
  EXPECT_LT(min_dihedral_angle(a, b, c, 0.5 * (a + b)), 0);  // flat
  // A sliver: a square with one diagonal pair lifted by 1 percent.
  EXPECT_LT(min_dihedral_angle({0, 0, 0}, {1, 0, 0.01}, {1, 1, 0}, {0, 1, 0.01}), 3.0);
}

// The pass on a CGAL mesh of the split cube: fewer slivers and a better worst
// angle, with the strata's volumes, the surface triangles and conformity kept.
TEST(MeshImprove, KeepsStrataSurfacesAndConformity) {
  const SurfaceComplex complex = split_cube(false);
  MeshOptions o = quick_options(0.12);
  o.improve = false;
  o.perturb.enabled = false;
  const TetMesh raw = mesh_complex(complex, o).mesh;
  ImproveOptions io;
  io.target_angle = 15;
  io.smoothing_sweeps = 0;  // the sliver removal alone
  TetMesh improved = raw;
  const SurfaceIndex index(complex);
  const ImproveReport r = improve_mesh(improved, &index, io);
  std::cout << "[ improve  ] split cube: " << r.slivers_before << " -> " << r.slivers_after << " below 15 deg, min "
            << r.min_dihedral_before << " -> " << r.min_dihedral_after << " (" << r.edge_removals << " edge removals, "
            << r.face_flips << " face flips, " << r.vertex_moves << " moves)\n";
  ASSERT_GT(r.slivers_before, 0u) << "the test needs slivers to remove";
  EXPECT_LT(r.slivers_after, r.slivers_before);
  EXPECT_GT(r.min_dihedral_after, r.min_dihedral_before);
  EXPECT_GT(r.edge_removals + r.face_flips + r.vertex_moves, 0u);
  EXPECT_EQ(improved.triangles, raw.triangles);
  EXPECT_EQ(improved.edges, raw.edges);
  EXPECT_EQ(conformity_faults(improved), 0u);
  for (const auto& [ref, volume] : volumes_by_ref(raw))
    EXPECT_NEAR(volumes_by_ref(improved)[ref], volume, 1e-12) << ref;
  double worst = 180;
  for (const Tetrahedron& t : improved.tetrahedra)
    worst = std::min(worst, min_dihedral_angle(improved.vertices[t[0]], improved.vertices[t[1]],
                                               improved.vertices[t[2]], improved.vertices[t[3]]));
  EXPECT_DOUBLE_EQ(worst, r.min_dihedral_after);
  // Deterministic.
  TetMesh again = raw;
  improve_mesh(again, &index, io);
  EXPECT_EQ(again.vertices, improved.vertices);
  EXPECT_EQ(again.tetrahedra, improved.tetrahedra);
}

TEST(MeshImprove, RadiusRatioMatchesTheQualityMetric) {
  const std::array<std::array<Point, 4>, 3> tets{{{Point{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                                  {Point{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}},
                                                  {Point{0, 0, 0}, {1, 0, 0.01}, {1, 1, 0}, {0, 1, 0.01}}}};
  for (const auto& t : tets)
    EXPECT_NEAR(tet_radius_ratio(t[0], t[1], t[2], t[3]), tet_quality(t[0], t[1], t[2], t[3])[Metric::radius_ratio],
                1e-12);
  EXPECT_NEAR(tet_radius_ratio(tets[1][1], tets[1][0], tets[1][2], tets[1][3]), 1, 1e-12);  // regular
  EXPECT_LT(tet_radius_ratio(tets[1][0], tets[1][1], tets[1][2], tets[1][3]), 0);           // inverted
}

// The bulk stage on a CGAL mesh of the split cube (planar surfaces, so no
// volume may move): a better radius ratio at p5 and the median, no new
// sliver, the surface triangles, curves, strata and conformity kept, and the
// same bytes with one thread and with two.
TEST(MeshImprove, BulkStageRaisesTheRadiusRatioAndKeepsTheModel) {
  const SurfaceComplex complex = split_cube(false);
  MeshOptions o = quick_options(0.1);
  o.improve = false;
  const TetMesh raw = mesh_complex(complex, o).mesh;
  auto radius_ratios = [](const TetMesh& m) {
    std::vector<double> r;
    for (const Tetrahedron& t : m.tetrahedra)
      r.push_back(tet_radius_ratio(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]));
    std::sort(r.begin(), r.end());
    return std::array<double, 2>{r[r.size() / 20], r[r.size() / 2]};
  };
  const SurfaceIndex index(complex);
  ImproveOptions io;
  io.smoothing_sweeps = 2;
  io.max_passes = 0;  // the bulk stage alone
  auto improve_with_threads = [&](int threads) { return improve_on_threads(raw, index, io, threads); };
  const auto [improved, r] = improve_with_threads(1);
  const auto before = radius_ratios(raw), after = radius_ratios(improved);
  std::cout << "[ bulk     ] split cube, " << raw.tetrahedra.size() << " tetrahedra: radius ratio p5 " << before[0]
            << " -> " << after[0] << ", median " << before[1] << " -> " << after[1] << " (" << r.bulk_moves
            << " moves, " << r.bulk_edge_removals << " edge removals, " << r.bulk_face_flips << " face flips)\n";
  EXPECT_GT(r.bulk_moves, 0u);
  EXPECT_GT(after[0], before[0] + 0.02);
  EXPECT_GT(after[1], before[1] + 0.01);
  EXPECT_EQ(improved.triangles, raw.triangles);
  EXPECT_EQ(improved.edges, raw.edges);
  EXPECT_EQ(conformity_faults(improved), 0u);
  for (const auto& [ref, volume] : volumes_by_ref(raw))
    EXPECT_NEAR(volumes_by_ref(improved)[ref], volume, 1e-12 * volume) << ref;
  double worst = 180;
  for (const Tetrahedron& t : improved.tetrahedra)
    worst = std::min(worst, min_dihedral_angle(improved.vertices[t[0]], improved.vertices[t[1]],
                                               improved.vertices[t[2]], improved.vertices[t[3]]));
  EXPECT_GE(worst, std::min(r.min_dihedral_before, io.target_angle));
  const auto [with_two, r2] = improve_with_threads(2);
  EXPECT_EQ(with_two.vertices, improved.vertices);
  EXPECT_EQ(with_two.tetrahedra, improved.tetrahedra);
}

// The bulk's flips in blocks of vertices (here 256 a block, so that a small
// mesh has several): many flips made inside the blocks, the mesh conforming
// with its surfaces, curves and strata' volumes, better than before, and the
// same bytes with one thread and with two.
TEST(MeshImprove, BulkFlipsInBlocksKeepTheModelAndTheBytes) {
  const SurfaceComplex complex = split_cube(false);
  MeshOptions o = quick_options(0.1);
  o.improve = false;
  const TetMesh raw = mesh_complex(complex, o).mesh;
  const SurfaceIndex index(complex);
  ImproveOptions io;
  io.smoothing_sweeps = 1;
  io.max_passes = 0;
  io.flip_block_vertices = 256;
  auto improve_with_threads = [&](int threads) { return improve_on_threads(raw, index, io, threads); };
  const auto [improved, r] = improve_with_threads(2);
  const std::size_t flips = r.bulk_edge_removals + r.bulk_face_flips;
  std::cout << "[ bulk     ] split cube, " << raw.vertices.size() << " vertices in blocks of 256: " << flips
            << " flips, " << r.bulk_block_flips << " in the blocks\n";
  ASSERT_GT(raw.vertices.size(), 3 * io.flip_block_vertices) << "the test needs many blocks";
  EXPECT_GT(r.bulk_block_flips, flips / 4);  // small blocks: many borders
  EXPECT_LT(r.bulk_block_flips, flips);      // some lie across the blocks' borders
  EXPECT_EQ(improved.triangles, raw.triangles);
  EXPECT_EQ(improved.edges, raw.edges);
  EXPECT_EQ(conformity_faults(improved), 0u);
  for (const auto& [ref, volume] : volumes_by_ref(raw))
    EXPECT_NEAR(volumes_by_ref(improved)[ref], volume, 1e-12 * volume) << ref;
  const auto p5 = [](const TetMesh& m) {
    std::vector<double> q;
    for (const Tetrahedron& t : m.tetrahedra)
      q.push_back(tet_radius_ratio(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]));
    std::nth_element(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(q.size() / 20), q.end());
    return q[q.size() / 20];
  };
  EXPECT_GT(p5(improved), p5(raw) + 0.02);
  const auto [with_one, r1] = improve_with_threads(1);
  EXPECT_EQ(r1.bulk_block_flips, r.bulk_block_flips);
  EXPECT_EQ(with_one.vertices, improved.vertices);
  EXPECT_EQ(with_one.tetrahedra, improved.tetrahedra);
  EXPECT_EQ(with_one.tetrahedron_refs, improved.tetrahedron_refs);
}

// A flat tetrahedron on a planar surface, as CGAL's parallel mesher leaves
// them: the square abcd on z = 0 is split along ac for the surface (and the
// stratum below) but along bd for the stratum above, and the flat abcd fills
// the gap. Removing edge bd must work although the flat tetrahedron's own
// orientation is exactly zero.
TEST(MeshImprove, RemovesAFlatTetrahedronOnAPlanarSurface) {
  TetMesh m;
  m.vertices = {{-1, 0, 0}, {0, -1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}};
  const std::uint32_t a = 0, b = 1, c = 2, d = 3, g = 4, e = 5;
  auto add = [&](const Tetrahedron& t, int ref) { add_tetrahedron(m, t, ref); };
  add({a, b, c, d}, 1);  // flat
  add({a, b, d, g}, 1);
  add({b, c, d, g}, 1);
  add({a, b, c, e}, 2);
  add({a, c, d, e}, 2);
  m.triangles = {{a, b, c}, {a, c, d}};
  m.triangle_refs = {1, 1};
  for (std::uint32_t apex : {g, e})  // the boundary
    for (const auto& [u, w] : {std::pair{a, b}, {b, c}, {c, d}, {d, a}}) {
      m.triangles.push_back({u, w, apex});
      m.triangle_refs.push_back(2);
    }
  const auto volumes = volumes_by_ref(m);
  ImproveOptions sliver_removal_alone;
  sliver_removal_alone.smoothing_sweeps = 0;
  const ImproveReport r = improve_mesh(m, nullptr, sliver_removal_alone);
  EXPECT_LT(r.min_dihedral_before, 0);
  EXPECT_EQ(r.edge_removals, 1u);
  EXPECT_GT(r.min_dihedral_after, 30);
  EXPECT_EQ(m.tetrahedra.size(), 4u);
  EXPECT_EQ(conformity_faults(m), 0u);
  for (const auto& [ref, volume] : volumes) EXPECT_NEAR(volumes_by_ref(m)[ref], volume, 1e-12) << ref;
}

// The flat tetrahedron CGAL's parallel mesher leaves sandwiched on a fault
// (seen 1 run in 6 of the faulted model at 250k tetrahedra): abcd flat on
// z = 0, its faces abc and acd the surface's triangles (diagonal ac, the
// stratum below split the same way), its faces abd and bcd shared with the
// stratum above, which is split along bd by a fan of eight tetrahedra, too
// many around bd for an edge removal. Only moving the surface's diagonal to bd
// takes it out: the stratum below is remade around bd, the surface stays in
// its plane, facing the same way. The same flat tetrahedron on the mesh's
// boundary (no stratum below) simply goes; so does one on a surface curved by
// a rounding (c lifted by 1e-8), but not one on a surface folded by 1e-3 at
// ac: that would move the surface.
TEST(MeshImprove, RemovesAFlatTetrahedronSandwichedOnASurface) {
  struct Case {
    bool below_too;
    double lift;
  };
  for (const Case& test : {Case{true, 0}, Case{false, 0}, Case{true, 1e-8}, Case{true, 1e-3}}) {
    const bool below_too = test.below_too;
    SCOPED_TRACE(std::string(below_too ? "on an interface" : "on the boundary") + ", lift " +
                 std::to_string(test.lift));
    const bool goes = test.lift < 1e-6;
    TetMesh m;
    m.vertices = {{-1, 0, 0}, {0, -1, 0}, {1, 0, test.lift}, {0, 1, 0}, {0, 0, -1}};
    const std::uint32_t a = 0, b = 1, c = 2, d = 3, e = 4;
    auto add = [&](const Tetrahedron& t, int ref) { add_tetrahedron(m, t, ref); };
    auto boundary = [&](std::uint32_t u, std::uint32_t v, std::uint32_t w) {
      m.triangles.push_back({u, v, w});
      m.triangle_refs.push_back(2);
    };
    add({a, b, c, d}, 1);  // flat
    // Above: an arc of points from a over to c, a tetrahedron around bd per step.
    std::vector<Point> arc;
    for (int i = 1; i < 8; ++i) arc.push_back({std::cos(M_PI * (1 - i / 8.0)), 0, std::sin(M_PI * (1 - i / 8.0))});
    add_fan(m, b, d, a, arc, c, 1, boundary);
    if (below_too) {
      add({a, b, c, e}, 2);
      add({a, c, d, e}, 2);
      for (const auto& [u, w] : {std::pair{a, b}, {b, c}, {c, d}, {d, a}}) boundary(u, w, e);
    }
    m.triangles.push_back({a, b, c});  // the surface, facing up
    m.triangles.push_back({a, c, d});
    m.triangle_refs.push_back(1);
    m.triangle_refs.push_back(1);
    ASSERT_EQ(conformity_faults(m), 0u);
    const auto volumes = volumes_by_ref(m);
    const std::size_t triangles = m.triangles.size();

    const std::vector<Triangle> surface_before = m.triangles;
    const ImproveReport r = improve_mesh(m, nullptr);
    EXPECT_LT(r.min_dihedral_before, 1);
    if (!goes) {
      EXPECT_EQ(r.flat_on_surfaces, 0u);
      EXPECT_EQ(m.triangles, surface_before);
      EXPECT_EQ(conformity_faults(m), 0u);
      continue;
    }
    EXPECT_EQ(r.flat_on_surfaces, 1u);
    EXPECT_GT(r.min_dihedral_after, 0);
    EXPECT_EQ(m.tetrahedra.size(), below_too ? 10u : 8u);  // the fan, and two below around bd
    EXPECT_EQ(conformity_faults(m), 0u);
    for (const auto& [ref, volume] : volumes) EXPECT_NEAR(volumes_by_ref(m)[ref], volume, 1e-7) << ref;
    ASSERT_EQ(m.triangles.size(), triangles);
    std::set<std::set<std::uint32_t>> surface;
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
      if (m.triangle_refs[i] != 1) continue;
      const Triangle& t = m.triangles[i];
      surface.insert({t[0], t[1], t[2]});
      EXPECT_GT(area_normal(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]])[2], 0) << "faces down";
    }
    EXPECT_EQ(surface, (std::set<std::set<std::uint32_t>>{{a, b, d}, {b, c, d}}));
  }
}

// A sliver that only a new vertex removes, as CGAL's parallel mesher leaves
// them against feature curves: p0 p1 p2 p3, a square with its diagonal p2 p3
// lifted by 0.05, its dihedral angle at p0 p1 172 degrees. Every vertex is
// fixed (each boundary triangle its own surface, at a corner); its upper faces
// are an interface with the stratum above (apex t); below, a fan of eight
// tetrahedra around p0 p1, too many for an edge removal, and a 2-3 flip with
// one of them leaves the same wedge. Splitting p0 p1 at a vertex that moves
// down into the fan takes it out, with volumes, surfaces and conformity kept.
TEST(MeshImprove, SplitsAnEdgeToRemoveASliverOfFixedVertices) {
  TetMesh m;
  const double h = 0.05;
  m.vertices = {{0, 0, 0}, {1, 1, 0}, {1, 0, h}, {0, 1, h}, {0.5, 0.5, 1}};
  const std::uint32_t p0 = 0, p1 = 1, p2 = 2, p3 = 3, t = 4;
  auto add = [&](const Tetrahedron& k, int ref) { add_tetrahedron(m, k, ref); };
  int next_surface = 1;
  auto surface = [&](std::uint32_t u, std::uint32_t v, std::uint32_t w) {
    m.triangles.push_back({u, v, w});
    m.triangle_refs.push_back(next_surface++);
  };
  add({p0, p1, p2, p3}, 1);  // the sliver
  add({t, p0, p2, p3}, 2);
  add({t, p1, p2, p3}, 2);
  surface(p0, p2, p3);
  surface(p1, p2, p3);
  for (std::uint32_t apex : {p0, p1})
    for (std::uint32_t side : {p2, p3}) surface(t, apex, side);
  // The fan below p0 p1: from p3 round under the axis to p2.
  const Point centre{0.5, 0.5, 0}, across{std::sqrt(0.5), -std::sqrt(0.5), 0}, up{0, 0, 1};
  const double from = std::atan2(h, -std::sqrt(0.5)) - 2 * M_PI, to = std::atan2(h, std::sqrt(0.5));
  std::vector<Point> arc;
  for (int i = 1; i < 8; ++i) {
    const double angle = from + (to - from) * i / 8.0;
    arc.push_back(centre + 0.7 * std::cos(angle) * across + 0.7 * std::sin(angle) * up);
  }
  add_fan(m, p0, p1, p3, arc, p2, 1, surface);
  ASSERT_EQ(conformity_faults(m), 0u);
  const auto volumes = volumes_by_ref(m);
  const std::vector<Triangle> triangles = m.triangles;
  const std::size_t vertices = m.vertices.size();

  const ImproveReport r = improve_mesh(m, nullptr);
  EXPECT_LT(r.min_dihedral_before, 6);
  EXPECT_EQ(r.edge_splits, 1u);
  EXPECT_GT(r.min_dihedral_after, 12);
  EXPECT_EQ(m.vertices.size(), vertices + 1);
  EXPECT_EQ(m.vertex_refs.size(), m.vertex_refs.empty() ? 0u : m.vertices.size());
  EXPECT_EQ(m.triangles, triangles);
  EXPECT_EQ(conformity_faults(m), 0u);
  for (const auto& [ref, volume] : volumes) EXPECT_NEAR(volumes_by_ref(m)[ref], volume, 1e-12) << ref;
}

// --grade: small tetrahedra at the surfaces growing to the stratum's size, so
// fewer than a uniform mesh at the surfaces' size and more than the same sizes
// without grading; the mesh passes every check.
TEST(MesherGrading, GradedMeshIsBetweenUniformAndUngraded) {
  const std::string path = testdata("layercake.gtc");
  if (!exists(path)) GTEST_SKIP() << path << " is absent";
  const SurfaceComplex complex = read_testdata("layercake");
  MeshOptions uniform = quick_options(5);
  MeshOptions ungraded = quick_options(25);
  ungraded.facet_size = 5;
  MeshOptions graded = ungraded;
  graded.grade = 0.3;
  const MeshResult u = mesh_complex(complex, uniform);
  const MeshResult n = mesh_complex(complex, ungraded);
  const MeshResult g = mesh_complex(complex, graded);
  const MeshCheck check = check_mesh(complex, g.mesh, "layercake graded", largest_facet_distance(g));
  print("layercake, cell size 25, facet size 5, grade 0.3", g, check);
  std::cout << "[ grading  ] tetrahedra: uniform size 5 " << u.mesh.tetrahedra.size() << ", sizes 25/5 ungraded "
            << n.mesh.tetrahedra.size() << ", graded 0.3 " << g.mesh.tetrahedra.size() << "\n";
  EXPECT_LT(g.mesh.tetrahedra.size(), u.mesh.tetrahedra.size());
  EXPECT_GT(g.mesh.tetrahedra.size(), n.mesh.tetrahedra.size());
  EXPECT_GE(check.min_dihedral, 10.0);
  MeshOptions bad = graded;
  bad.grade = -1;
  EXPECT_THROW(mesh_complex(complex, bad), Error);
}

// Coordinates near 1.6e6 (UTM-like): geo-mesh shifts the model by a round
// offset before CGAL and back after, so the model moved there gives the mesh
// of the model at the origin, moved.
TEST(MesherLargeCoordinates, ModelAtUtmCoordinatesGivesTheShiftedMesh) {
  const SurfaceComplex here = split_cube(false);
  SurfaceComplex there = here;
  const Point shift{1.6e6, 7.8e6, 0};
  for (Point& p : there.vertices) p = p + shift;
  for (Subdomain& s : there.subdomains)
    if (s.seed) s.seed = *s.seed + shift;
  // Both meshes in this process: CGAL's sets of handles follow the heap's
  // history (MesherDeterminism below), which its sequential refinement
  // happens not to feel here and its parallel one, on one thread, does.
  MeshOptions o = quick_options(0.2);
  o.sequential_refinement = true;
  const MeshResult a = mesh_complex(here, o);
  const MeshResult b = mesh_complex(there, o);
  check_mesh(there, b.mesh, "split cube at (1.6e6, 7.8e6, 0)", largest_facet_distance(b));
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  EXPECT_EQ(a.mesh.tetrahedra, b.mesh.tetrahedra);
  EXPECT_EQ(a.mesh.tetrahedron_refs, b.mesh.tetrahedron_refs);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  double worst = 0;
  for (std::size_t v = 0; v < a.mesh.vertices.size(); ++v)
    worst = std::max(worst, distance(a.mesh.vertices[v] + shift, b.mesh.vertices[v]));
  EXPECT_LE(worst, 1e-6) << "vertices moved by more than the rounding of the shift";
}

// The hard places geo-mesh warns about before meshing, with the size they force.
TEST(MesherHardPlaces, SmallCornerIsReportedWithWhereProtectionShrinks) {
  SurfaceComplex spike;
  ComplexBuilder b(spike);
  b.begin_surface("spike", SurfaceKind::fault, "");
  b.begin_part().sides = {1, 1};
  b.add_triangle({b.add_vertex({0, 0, 0}), b.add_vertex({1, 0, 0}), b.add_vertex({1, 0.03, 0})});
  SizingPlan plan;
  plan.edge_size = 0.5;
  plan.edge_min_size = 0.01;
  const HardPlaces places = hard_places(spike, plan);
  // One warning for the kind, with the place; the place itself a note.
  const std::vector<std::string>& messages = places.messages;
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_EQ(
      messages[0].find(
          "hard places: 1 feature corner where curves meet under 5 degrees (1.72 degrees at (0, 0, 0) on 'spike')"),
      0u)
      << messages[0];
  // 0.5 / (2 sin(atan(0.03) / 2)) = 16.67
  EXPECT_NE(messages[0].find("within 16.67 of the sharpest corner"), std::string::npos) << messages[0];
  EXPECT_NE(messages[0].find("floor 0.01"), std::string::npos) << messages[0];
  ASSERT_EQ(places.notes.size(), 1u);
  EXPECT_NE(places.notes[0].find(
                "hard place at (0, 0, 0) ('spike'): feature curves meet at 1.72 degrees; within 16.67 of the corner"),
            std::string::npos)
      << places.notes[0];
  EXPECT_NE(places.protection_summary.find("1 feature corner under 5 degrees (smallest 1.72"), std::string::npos)
      << places.protection_summary;
  EXPECT_TRUE(hard_places(split_cube(false), plan).messages.empty());
}

// Many places of a kind: one warning with the count and the worst three,
// sharpest first; every place a note.
TEST(MesherHardPlaces, ManyPlacesOfAKindAreSummarisedWorstFirst) {
  SurfaceComplex spikes;
  ComplexBuilder b(spikes);
  for (const double degrees : {3.0, 1.0, 4.0, 2.0}) {
    const double x = 10 * degrees;
    b.begin_surface("spike" + std::to_string(static_cast<int>(degrees)), SurfaceKind::fault, "");
    b.begin_part().sides = {1, 1};
    b.add_triangle({b.add_vertex({x, 0, 0}), b.add_vertex({x + 1, 0, 0}),
                    b.add_vertex({x + 1, std::tan(degrees * M_PI / 180), 0})});
  }
  SizingPlan plan;
  plan.edge_size = 0.5;
  plan.edge_min_size = 0.01;
  const HardPlaces places = hard_places(spikes, plan);
  ASSERT_EQ(places.messages.size(), 1u);
  const std::string& m = places.messages[0];
  EXPECT_EQ(m.find("hard places: 4 feature corners where curves meet under 5 degrees (the worst 3: 1.00 degrees at "
                   "(10, 0, 0) on 'spike1'; "
                   "2.00 degrees at (20, 0, 0) on 'spike2'; 3.00 degrees at (30, 0, 0) on 'spike3'): "),
            0u)
      << m;
  EXPECT_EQ(m.find("spike4"), std::string::npos) << m;
  EXPECT_NE(m.find("(-v lists them all)"), std::string::npos) << m;
  EXPECT_EQ(places.notes.size(), 4u);
}

TEST(MesherHardPlaces, CloseCurvesAreReportedWithTheSizeTheyForce) {
  SurfaceComplex strip;  // 10 long, 0.2 wide, long borders in unit edges
  ComplexBuilder b(strip);
  b.begin_surface("strip", SurfaceKind::fault, "");
  b.begin_part().sides = {1, 1};
  for (int i = 0; i < 10; ++i) {
    const double x = i;
    const auto p = b.add_vertex({x, 0, 0}), q = b.add_vertex({x + 1, 0, 0}), r = b.add_vertex({x + 1, 0.2, 0}),
               s = b.add_vertex({x, 0.2, 0});
    b.add_triangle({p, q, r});
    b.add_triangle({p, r, s});
  }
  SizingPlan plan;
  plan.edge_size = 0.5;
  plan.edge_min_size = 0.01;
  HardPlaces places = hard_places(strip, plan);
  // The floor (0.01) lets balls shrink to half the gap: a note, and one warning in all.
  ASSERT_EQ(places.notes.size(), 1u);
  EXPECT_NE(places.notes[0].find("run 0.2 apart, closer than the curve size 0.5"), std::string::npos)
      << places.notes[0];
  EXPECT_NE(places.notes[0].find("shrink to about 0.1"), std::string::npos) << places.notes[0];
  ASSERT_EQ(places.messages.size(), 1u);
  EXPECT_NE(places.messages[0].find("1 pair of feature curves run closer than the curve size (closest 0.2 apart"),
            std::string::npos)
      << places.messages[0];
  EXPECT_DOUBLE_EQ(places.closest_curves, 0.2);
  // A floor above half the gap: the balls would overlap, a warning of its own.
  plan.edge_min_size = 0.15;
  places = hard_places(strip, plan);
  ASSERT_EQ(places.messages.size(), 1u);
  EXPECT_NE(places.messages[0].find(
                "1 pair of feature curves closer than twice the protecting-ball floor 0.15 (0.2 apart at"),
            std::string::npos)
      << places.messages[0];
  EXPECT_NE(places.messages[0].find("balls overlap"), std::string::npos) << places.messages[0];
  ASSERT_EQ(places.notes.size(), 1u);
  EXPECT_NE(places.notes[0].find("the protecting-ball floor 0.15 is larger than that"), std::string::npos)
      << places.notes[0];
  plan.edge_min_size = 0.01;
  plan.edge_size = 0.15;  // finer than the gap: nothing to report
  EXPECT_TRUE(hard_places(strip, plan).messages.empty());
}

// Meshes from our placement of the protecting balls (ball_placement.hpp;
// test_ball_placement_cgal.cpp holds it against CGAL's own check) and from
// CGAL's one-by-one placement (cgal_ball_placement, also the fallback) pass
// every check, on every testdata model at its default sizes (the faulted
// model's close curves, the lens's closed curves, the hard corner's 1-degree
// branch line) and at the bench size.
TEST(MesherProtection, OurBallsMeshLikeCgals) {
  struct Case {
    std::string model;
    std::optional<double> cell_size;
  };
  for (const Case& c :
       {Case{"layercake", {}}, Case{"lens", {}}, Case{"faulted", {}}, Case{"faulted", 2.2}, Case{"hardcorner", {}}}) {
    const std::string label = c.model + (c.cell_size ? ", cell size 2.2" : ", defaults");
    if (!exists(testdata(c.model + ".gtc"))) GTEST_SKIP() << c.model << " is absent";
    const SurfaceComplex complex = read_testdata(c.model);
    MeshOptions o;
    o.cell_size = c.cell_size;
    o.threads = 1;
    o.improve = false;  // the protection is what is tested; the sliver removal has its own tests
    std::vector<std::string> notes;
    const MeshResult ours = mesh_complex(complex, o, {}, {}, [&](const std::string& m) { notes.push_back(m); });
    std::string placement;
    for (const std::string& n : notes)
      if (n.rfind("protection: ", 0) == 0) placement = n;
    std::cout << "[ mesh     ] " << label << ": " << placement << "\n";
    EXPECT_NE(placement.find("; CGAL's rules hold"), std::string::npos) << label << ": " << placement;
    const HardPlaces places = hard_places(complex, ours.sizing);  // the 1-degree wedge's triangles
    check_mesh(complex, ours.mesh, label, largest_facet_distance(ours), &places);
    if (c.model == "hardcorner" || c.cell_size) continue;  // CGAL's own on the quick models only
    o.cgal_ball_placement = true;
    // With CGAL's placement (radius-edge bound 3) the raw refinement of the
    // faulted model leaves slivers across the surfaces whose centroids lie on
    // the other side (0.15 percent; the check allows 0.1): the mesh geo-mesh
    // would write, after the sliver removal, is checked.
    o.improve = true;
    notes.clear();
    const MeshResult theirs = mesh_complex(complex, o, {}, {}, [&](const std::string& m) { notes.push_back(m); });
    EXPECT_NE(std::find(notes.begin(), notes.end(), "protection: balls placed by CGAL, one by one"), notes.end())
        << label;
    check_mesh(complex, theirs.mesh, label + ", CGAL's placement", largest_facet_distance(theirs));
  }
}
