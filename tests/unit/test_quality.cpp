// geo-quality's library: per-tetrahedron metrics against closed forms and
// VTK's Verdict, summaries, requirements, the fidelity check, and the outputs.
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkMeshQuality.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkTetra.h>
#include <vtkUnstructuredGrid.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/model_io.hpp"
#include "geotet/quality.hpp"

using namespace geotet;

namespace {

const double kSqrt2 = std::sqrt(2.0);
const double kSqrt3 = std::sqrt(3.0);
const double kDeg = 180.0 / 3.14159265358979323846;

using Tet = std::array<Point, 4>;

TetQuality quality(const Tet& t) { return tet_quality(t[0], t[1], t[2], t[3]); }

// Regular tetrahedron, edge 2*sqrt(2), positively oriented.
const Tet kRegular = {{{1, 1, 1}, {1, -1, -1}, {-1, -1, 1}, {-1, 1, -1}}};
const Tet kCorner = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
// A sliver: the square (+-1, 0, 0), (0, +-1, -h) folded by h.
constexpr double kH = 0.1;
const Tet kSliver = {{{-1, 0, 0}, {1, 0, 0}, {0, -1, -kH}, {0, 1, -kH}}};

void expect_rel(double got, double want, double tol, const char* what) {
  EXPECT_NEAR(got, want, tol * std::max(1.0, std::fabs(want))) << what;
}

void expect_all(const TetQuality& q, const std::map<Metric, double>& want) {
  for (const auto& [m, v] : want) expect_rel(q[m], v, 1e-12, metric_info(m).name);
}

// A box [0,nx]x[0,ny]x[0,nz] of unit cubes, each split into 6 positive
// tetrahedra; cells with z < split get subdomain 1, the others 2. Triangles:
// every boundary and interface face.
TetMesh box_mesh(int nx, int ny, int nz, int split) {
  TetMesh m;
  auto id = [&](int i, int j, int k) { return static_cast<std::uint32_t>((k * (ny + 1) + j) * (nx + 1) + i); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        m.vertices.push_back({double(i), double(j), double(k)});
        m.vertex_refs.push_back(0);
      }
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : perms) {
          int c[3] = {i, j, k};
          Tetrahedron t{};
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            c[p[s]] += 1;
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          if (signed_volume(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]) < 0)
            std::swap(t[2], t[3]);
          m.tetrahedra.push_back(t);
          m.tetrahedron_refs.push_back(k < split ? 1 : 2);
        }
  std::map<std::array<std::uint32_t, 3>, std::vector<int>> faces;
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::uint32_t, 3> f{};
      int n = 0;
      for (int v = 0; v < 4; ++v)
        if (v != skip) f[n++] = m.tetrahedra[t][v];
      std::sort(f.begin(), f.end());
      faces[f].push_back(m.tetrahedron_refs[t]);
    }
  for (const auto& [f, refs] : faces)
    if (refs.size() == 1 || refs[0] != refs[1]) {
      m.triangles.push_back({f[0], f[1], f[2]});
      m.triangle_refs.push_back(1);
    }
  return m;
}

// The labelled complex of that box: outer walls (split per stratum) and the
// interface at z = split, as two triangles per unit square, normals outward
// (front 0) and up on the interface (front 2, back 1).
SurfaceComplex box_model(int nx, int ny, int nz, int split) {
  SurfaceComplex c;
  ComplexBuilder b(c);
  auto quad = [&](Point o, Point u, Point v) {  // normal u x v
    const auto a = b.add_vertex(o), p = b.add_vertex(o + u), q = b.add_vertex(o + u + v), r = b.add_vertex(o + v);
    b.add_triangle({a, p, q});
    b.add_triangle({a, q, r});
  };
  const double X = nx, Y = ny, Z = nz, S = split;
  b.begin_surface("bottom", SurfaceKind::boundary, "");
  b.begin_part().sides = {0, 1};
  quad({0, 0, 0}, {0, Y, 0}, {X, 0, 0});
  b.begin_surface("top", SurfaceKind::boundary, "");
  b.begin_part().sides = {0, 2};
  quad({0, 0, Z}, {X, 0, 0}, {0, Y, 0});
  b.begin_surface("interface", SurfaceKind::horizon, "");
  b.begin_part().sides = {2, 1};
  quad({0, 0, S}, {X, 0, 0}, {0, Y, 0});
  b.begin_surface("sides", SurfaceKind::boundary, "");
  for (int s = 1; s <= 2; ++s) {
    const double z0 = s == 1 ? 0 : S, h = s == 1 ? S : Z - S;
    b.begin_part().sides = {0, s};
    quad({0, 0, z0}, {X, 0, 0}, {0, 0, h});   // y = 0, normal -y
    quad({X, 0, z0}, {0, Y, 0}, {0, 0, h});   // x = X, normal +x
    quad({X, Y, z0}, {-X, 0, 0}, {0, 0, h});  // y = Y, normal +y
    quad({0, Y, z0}, {0, -Y, 0}, {0, 0, h});  // x = 0, normal -x
  }
  c.subdomains.push_back({1, "lower", std::nullopt, std::nullopt});
  c.subdomains.push_back({2, "upper", std::nullopt, std::nullopt});
  return c;
}

TetMesh tets_mesh(const std::vector<Tet>& tets, const std::vector<int>& refs) {
  TetMesh m;
  for (std::size_t t = 0; t < tets.size(); ++t) {
    Tetrahedron e{};
    for (int v = 0; v < 4; ++v) {
      e[v] = static_cast<std::uint32_t>(m.vertices.size());
      m.vertices.push_back(tets[t][v]);
    }
    m.tetrahedra.push_back(e);
    m.tetrahedron_refs.push_back(refs.empty() ? 1 : refs[t]);
  }
  return m;
}

Tet scaled(const Tet& t, double s, Point shift = {0, 0, 0}) {
  Tet r;
  for (int v = 0; v < 4; ++v) r[v] = s * t[v] + shift;
  return r;
}

ExitStatus error_status(const std::function<void()>& f, std::string* message = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (message) *message = e.formatted();
    return e.status();
  }
  return kExitOk;
}

}  // namespace

// ---------------------------------------------------------------- closed forms

TEST(QualityClosedForm, RegularTetrahedron) {
  const double acos13 = std::acos(1.0 / 3.0) * kDeg;  // 70.5288 degrees
  expect_all(quality(kRegular), {{Metric::volume, 8.0 / 3.0},
                                 {Metric::b, 1 / (6 * kSqrt2)},
                                 {Metric::b_normalized, 1},
                                 {Metric::skew, 0},
                                 {Metric::aspect_ratio, 1},
                                 {Metric::orthogonality, 1},
                                 {Metric::ortho_skew, 0},
                                 {Metric::radius_ratio, 1},
                                 {Metric::min_dihedral, acos13},
                                 {Metric::max_dihedral, acos13},
                                 {Metric::radius_edge, std::sqrt(6.0) / 4},
                                 {Metric::mmg_q, 1}});
  // The table's ideal values are the regular tetrahedron's.
  for (const MetricInfo& m : all_metrics())
    if (!std::isnan(m.ideal) && m.metric != Metric::volume)
      expect_rel(quality(kRegular)[m.metric], m.ideal, 1e-12, m.name);
}

TEST(QualityClosedForm, RightCornerTetrahedron) {
  // Edges 1, 1, 1, sqrt 2 x3; R = sqrt(3)/2; r = 1/(3 + sqrt 3); V_ideal(R) = 1/3.
  expect_all(quality(kCorner), {{Metric::volume, 1.0 / 6},
                                {Metric::b, 1.0 / 6},
                                {Metric::b_normalized, kSqrt2},
                                {Metric::skew, 0.5},
                                {Metric::aspect_ratio, kSqrt2},
                                {Metric::orthogonality, 3 / std::sqrt(11.0)},
                                {Metric::ortho_skew, 1 - 3 / std::sqrt(11.0)},
                                {Metric::radius_ratio, kSqrt3 - 1},
                                {Metric::min_dihedral, std::acos(1 / kSqrt3) * kDeg},
                                {Metric::max_dihedral, 90},
                                {Metric::radius_edge, kSqrt3 / 2},
                                {Metric::mmg_q, 4 * kSqrt3 / 9}});
}

TEST(QualityClosedForm, Sliver) {
  const double h = kH, h2 = h * h;
  const double lmin = std::sqrt(2 + h2), R = std::sqrt(1 + h2 / 4);
  expect_all(quality(kSliver), {{Metric::volume, 2 * h / 3},
                                {Metric::b, (2 * h / 3) / (lmin * lmin * lmin)},
                                {Metric::b_normalized, 6 * kSqrt2 * (2 * h / 3) / (lmin * lmin * lmin)},
                                {Metric::skew, 1 - (3 * kSqrt3 * h / 4) / std::pow(1 + h2 / 4, 1.5)},
                                {Metric::aspect_ratio, 2 / lmin},
                                {Metric::orthogonality, 3 * h / (std::sqrt(1 + h2) * std::sqrt(4 + h2))},
                                {Metric::ortho_skew, 1 - 3 * h / (std::sqrt(1 + h2) * std::sqrt(4 + h2))},
                                {Metric::radius_ratio, 3 * h / (std::sqrt(1 + h2) * std::sqrt(4 + h2))},
                                {Metric::min_dihedral, std::acos(1 / (1 + h2)) * kDeg},
                                {Metric::max_dihedral, 180 - 2 * std::atan(h) * kDeg},
                                {Metric::radius_edge, R / lmin},
                                {Metric::mmg_q, 6 * kSqrt3 * h / std::pow(4 + h2, 1.5)}});
  EXPECT_LT(quality(kSliver)[Metric::min_dihedral], 10);
  // The radius-edge ratio misses slivers: it stays near the regular value.
  EXPECT_LT(quality(kSliver)[Metric::radius_edge], 0.8);
}

TEST(QualityClosedForm, ScaleAndTranslationInvariant) {
  const TetQuality a = quality(kCorner);
  const TetQuality b = quality(scaled(kCorner, 1000.0, {6.5e5, 4.1e6, -2000}));
  for (const MetricInfo& m : all_metrics()) {
    if (m.metric == Metric::volume) continue;
    expect_rel(b[m.metric], a[m.metric], 1e-9, m.name);
  }
  expect_rel(b[Metric::volume], 1e9 / 6, 1e-9, "volume");
}

TEST(QualityClosedForm, InvertedElementKeepsShapeButFlipsSignedMetrics) {
  const Tet inverted = {kCorner[0], kCorner[1], kCorner[3], kCorner[2]};
  const TetQuality q = quality(kCorner), r = quality(inverted);
  for (Metric m : {Metric::volume, Metric::b, Metric::b_normalized, Metric::radius_ratio, Metric::mmg_q})
    expect_rel(r[m], -q[m], 1e-12, metric_info(m).name);
  expect_rel(r[Metric::skew], 2 - q[Metric::skew], 1e-12, "skew");
  for (Metric m :
       {Metric::aspect_ratio, Metric::orthogonality, Metric::min_dihedral, Metric::max_dihedral, Metric::radius_edge})
    expect_rel(r[m], q[m], 1e-12, metric_info(m).name);
}

TEST(QualityClosedForm, DegenerateElementsGiveNoNaN) {
  const Tet flat = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
  const Tet line = {{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}};
  const Tet point = {{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}};
  for (const Tet& t : {flat, line, point}) {
    const TetQuality q = quality(t);
    for (const MetricInfo& m : all_metrics()) EXPECT_FALSE(std::isnan(q[m.metric])) << m.name;
    EXPECT_EQ(q[Metric::volume], 0);
    EXPECT_EQ(q[Metric::skew], 1);
    EXPECT_EQ(q[Metric::radius_ratio], 0);
    EXPECT_EQ(q[Metric::mmg_q], 0);
    EXPECT_EQ(q[Metric::orthogonality], 0);
    EXPECT_EQ(q[Metric::min_dihedral], 0);
    EXPECT_TRUE(std::isinf(q[Metric::radius_edge]));
  }
  EXPECT_NEAR(quality(flat)[Metric::max_dihedral], 180, 1e-12);
  EXPECT_TRUE(std::isinf(quality(point)[Metric::aspect_ratio]));
}

// ---------------------------------------------------------------- VTK (Verdict)
//
// VTK 9.1's TetRadiusRatio is R/(3r) and TetEdgeRatio is Lmax/Lmin. Its
// TetMinAngle (Verdict's tet_minimum_angle) is not quite the minimum dihedral
// angle: it takes arccos of the dot products of face normals of which two
// (abc, acd) point inward and two (abd, bcd) outward, so it returns
// min(t01, 180 - t02, t12, t03, 180 - t13, t23) for the dihedral angles t_ij at
// the edges. Where no angle exceeds 180 minus the minimum, the minimum over two
// vertex orders whose "180 -" edges differ, (0 1 2 3) and (0 2 1 3), is the
// true minimum dihedral angle; the tests compare that, and check the formula.

namespace {

vtkNew<vtkTetra> vtk_tetra(const Tet& t) {
  vtkNew<vtkTetra> cell;
  for (int v = 0; v < 4; ++v) {
    cell->GetPoints()->SetPoint(v, t[v][0], t[v][1], t[v][2]);
    cell->GetPointIds()->SetId(v, v);
  }
  return cell;
}

// The six dihedral angles (edges 01 02 03 12 13 23) by projecting the two
// other vertices onto the plane normal to the edge: independent of tet_quality.
std::array<double, 6> edge_dihedrals(const Tet& t) {
  static constexpr int kEdges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                       {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  std::array<double, 6> out{};
  for (int e = 0; e < 6; ++e) {
    const auto& k = kEdges[e];
    const Point axis = t[k[1]] - t[k[0]];
    auto across = [&](const Point& p) {
      const Point d = p - t[k[0]];
      return d - (dot(d, axis) / dot(axis, axis)) * axis;
    };
    const Point u = across(t[k[2]]), w = across(t[k[3]]);
    out[e] = std::atan2(norm(cross(u, w)), dot(u, w)) * kDeg;
  }
  return out;
}

double rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(a), std::fabs(b)); }

std::vector<Tet> random_tets(std::size_t count) {
  std::mt19937_64 rng(20261206);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Tet> tets = {kRegular, kCorner, kSliver};
  while (tets.size() < count) {
    Tet t;
    for (auto& p : t) p = {u(rng), u(rng), u(rng)};
    const double v = signed_volume(t[0], t[1], t[2], t[3]);
    if (std::fabs(v) < 1e-4) continue;
    if (v < 0) std::swap(t[2], t[3]);
    tets.push_back(t);
  }
  return tets;
}

}  // namespace

TEST(QualityVtk, VerdictRadiusRatioIsTheInverse) {
  EXPECT_NEAR(vtkMeshQuality::TetRadiusRatio(vtk_tetra(kRegular)), 1.0, 1e-12);
  EXPECT_NEAR(vtkMeshQuality::TetRadiusRatio(vtk_tetra(kCorner)), 1 / (kSqrt3 - 1), 1e-12);
  EXPECT_NEAR(vtkMeshQuality::TetMinAngle(vtk_tetra(kCorner)), std::acos(1 / kSqrt3) * kDeg, 1e-9);
}

TEST(QualityVtk, AgreesWithVerdictOnRandomTetrahedra) {
  double worst_rr = 0, worst_edge = 0, worst_angle = 0, worst_formula = 0, worst_independent = 0;
  std::size_t compared = 0;
  const std::vector<Tet> tets = random_tets(3000);
  for (const Tet& t : tets) {
    const TetQuality q = quality(t);
    const double vtk_angle = vtkMeshQuality::TetMinAngle(vtk_tetra(t));
    worst_rr = std::max(worst_rr, rel(q[Metric::radius_ratio], 1 / vtkMeshQuality::TetRadiusRatio(vtk_tetra(t))));
    worst_edge = std::max(worst_edge, rel(q[Metric::aspect_ratio], vtkMeshQuality::TetEdgeRatio(vtk_tetra(t))));
    const auto d = edge_dihedrals(t);
    worst_independent =
        std::max(worst_independent, rel(q[Metric::min_dihedral], *std::min_element(d.begin(), d.end())));
    worst_independent =
        std::max(worst_independent, rel(q[Metric::max_dihedral], *std::max_element(d.begin(), d.end())));
    const double formula = std::min({d[0], 180 - d[1], d[3], d[2], 180 - d[4], d[5]});
    worst_formula = std::max(worst_formula, rel(vtk_angle, formula));
    if (q[Metric::min_dihedral] + q[Metric::max_dihedral] <= 180) {
      const Tet swapped = {t[0], t[2], t[1], t[3]};
      const double both = std::min(vtk_angle, vtkMeshQuality::TetMinAngle(vtk_tetra(swapped)));
      worst_angle = std::max(worst_angle, rel(q[Metric::min_dihedral], both));
      ++compared;
    }
  }
  EXPECT_LT(worst_rr, 1e-9);
  EXPECT_LT(worst_edge, 1e-9);
  EXPECT_LT(worst_angle, 1e-9);
  EXPECT_GT(compared, tets.size() / 2);
  EXPECT_LT(worst_independent, 1e-11);
  EXPECT_LT(worst_formula, 1e-9);  // Verdict's definition, as described above
}

TEST(QualityVtk, AgreesWithVtkMeshQualityOnAMesh) {
  // A jittered 4x4x4 grid of cubes (384 tetrahedra), through compute_quality and vtkMeshQuality.
  TetMesh mesh = box_mesh(4, 4, 4, 2);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  for (Point& p : mesh.vertices)
    if (p[0] > 0 && p[0] < 4 && p[1] > 0 && p[1] < 4 && p[2] > 0 && p[2] < 4) p = p + Point{u(rng), u(rng), u(rng)};
  const QualityReport r = compute_quality(mesh);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();  // the default is float
  for (const Point& p : mesh.vertices) points->InsertNextPoint(p[0], p[1], p[2]);
  auto grid_quality = [&](int measure, bool swap12) {
    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points);
    for (const Tetrahedron& t : mesh.tetrahedra) {
      vtkIdType ids[4] = {t[0], swap12 ? t[2] : t[1], swap12 ? t[1] : t[2], t[3]};
      grid->InsertNextCell(VTK_TETRA, 4, ids);
    }
    vtkNew<vtkMeshQuality> filter;
    filter->SetInputData(grid);
    filter->SetTetQualityMeasure(measure);
    filter->Update();
    vtkDataArray* a = filter->GetOutput()->GetCellData()->GetArray("Quality");
    std::vector<double> out;
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) out.push_back(a->GetTuple1(i));
    return out;
  };
  const auto rr = grid_quality(VTK_QUALITY_RADIUS_RATIO, false);
  const auto er = grid_quality(VTK_QUALITY_EDGE_RATIO, false);
  const auto a1 = grid_quality(VTK_QUALITY_MIN_ANGLE, false), a2 = grid_quality(VTK_QUALITY_MIN_ANGLE, true);
  ASSERT_EQ(rr.size(), mesh.tetrahedra.size());
  double rr_min = 1e300, er_min = 1e300, er_max = 0, angle_min = 1e300;
  for (std::size_t i = 0; i < rr.size(); ++i) {
    rr_min = std::min(rr_min, 1 / rr[i]);
    er_min = std::min(er_min, er[i]);
    er_max = std::max(er_max, er[i]);
    angle_min = std::min(angle_min, std::min(a1[i], a2[i]));
  }
  EXPECT_LE(r.whole[Metric::max_dihedral].stat(Stat::max) + r.whole[Metric::min_dihedral].stat(Stat::min), 180);
  EXPECT_LT(rel(r.whole[Metric::radius_ratio].stat(Stat::min), rr_min), 1e-9);
  EXPECT_LT(rel(r.whole[Metric::aspect_ratio].stat(Stat::min), er_min), 1e-9);
  EXPECT_LT(rel(r.whole[Metric::aspect_ratio].stat(Stat::max), er_max), 1e-9);
  EXPECT_LT(rel(r.whole[Metric::min_dihedral].stat(Stat::min), angle_min), 1e-9);
}

// ---------------------------------------------------------------- summaries

TEST(QualitySummary, PercentilesAreExactNearestRank) {
  // Volumes k/6 for k = 1..n, shuffled; subdomain 1 'odd' holds the odd k, 2 the even ones.
  for (int n : {1, 7, 100, 1001}) {
    std::vector<Tet> tets;
    std::vector<int> refs;
    for (int k = 1; k <= n; ++k) {
      tets.push_back(scaled(kCorner, std::cbrt(double(k))));
      refs.push_back(k % 2 ? 1 : 2);
    }
    std::vector<std::size_t> perm(tets.size());
    for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
    std::vector<Tet> t2;
    std::vector<int> r2;
    for (std::size_t i : perm) {
      t2.push_back(tets[i]);
      r2.push_back(refs[i]);
    }
    TetMesh mesh = tets_mesh(t2, r2);
    mesh.subdomain_names[1] = "odd";
    const QualityReport r = compute_quality(mesh);
    const MetricSummary& v = r.whole[Metric::volume];
    auto kth = [&](double p) { return std::ceil(p * n - 1e-9) / 6.0; };  // the ceil(p n)-th smallest of k/6
    EXPECT_NEAR(v.stat(Stat::min), 1.0 / 6, 1e-9) << n;
    EXPECT_NEAR(v.stat(Stat::p1), kth(0.01), 1e-9) << n;
    EXPECT_NEAR(v.stat(Stat::p5), kth(0.05), 1e-9) << n;
    EXPECT_NEAR(v.stat(Stat::median), kth(0.5), 1e-9) << n;
    EXPECT_NEAR(v.stat(Stat::p99), kth(0.99), 1e-9) << n;
    EXPECT_NEAR(v.stat(Stat::max), n / 6.0, 1e-9) << n;
    EXPECT_NEAR(v.stat(Stat::mean), (n + 1) / 12.0, 1e-9) << n;
    EXPECT_NEAR(r.whole.volume, n * (n + 1) / 12.0, 1e-6) << n;
    // Shape metrics do not depend on the size.
    EXPECT_NEAR(r.whole[Metric::skew].stat(Stat::max), 0.5, 1e-12);
    ASSERT_EQ(r.subdomains.size(), n == 1 ? 1u : 2u);
    EXPECT_EQ(r.subdomains[0].name, "odd");
    EXPECT_EQ(r.subdomains[0].tetrahedra, std::size_t((n + 1) / 2));
    EXPECT_NEAR(r.subdomains[0][Metric::volume].stat(Stat::max), (n % 2 ? n : n - 1) / 6.0, 1e-9);
    if (n > 1) {
      EXPECT_NEAR(r.subdomains[1][Metric::volume].stat(Stat::min), 2.0 / 6, 1e-9);
    }
    EXPECT_EQ(r.find_group("odd"), &r.subdomains[0]);
    EXPECT_EQ(r.find_group("1"), &r.subdomains[0]);
    EXPECT_EQ(r.find_group("3"), nullptr);
  }
}

TEST(QualitySummary, BandsAndHistograms) {
  const Tet flat = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
  const Tet tall = {{{0, 0, 0}, {1, 0, 0}, {0.5, 0.8, 0}, {0.5, 0.3, 3}}};
  const std::vector<Tet> tets = {kRegular, kSliver, flat, tall, kRegular};
  const QualityReport r = compute_quality(tets_mesh(tets, {}));
  for (Metric m : {Metric::skew, Metric::ortho_skew, Metric::radius_ratio}) {
    std::array<int, 3> paper{};
    std::array<int, 5> ansys{};
    for (const Tet& t : tets) {
      const double x = quality(t)[m];
      paper[0] += x <= 0.2;
      paper[1] += x >= 0.5;
      paper[2] += x > 0.4;
      ansys[x < 0.25 ? 0 : x < 0.5 ? 1 : x < 0.75 ? 2 : x < 0.9 ? 3 : 4]++;
    }
    const MetricSummary& s = r.whole[m];
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(s.paper_bands[i], paper[i] / 5.0) << metric_info(m).name << i;
    if (metric_info(m).ansys_bands) {
      for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(s.ansys_bands[i], ansys[i] / 5.0) << metric_info(m).name << i;
    }
  }
  // Skew: the two regular ones excellent, the sliver (0.87) poor, the flat one bad.
  EXPECT_DOUBLE_EQ(r.whole[Metric::skew].ansys_bands[0], 2 / 5.0);
  EXPECT_GE(r.whole[Metric::skew].ansys_bands[3], 1 / 5.0);
  EXPECT_GE(r.whole[Metric::skew].ansys_bands[4], 1 / 5.0);
  for (const MetricInfo& m : all_metrics()) {
    const Histogram& h = r.whole[m.metric].histogram;
    std::size_t total = h.below + h.above;
    for (std::size_t c : h.counts) total += c;
    EXPECT_EQ(total, 5u) << m.name;
    EXPECT_EQ(h.counts.size(), 20u);
    EXPECT_LT(h.lo, h.hi) << m.name;
  }
  // Skew histogram [0, 1]: the regular tetrahedra in the first bin, the flat one in the last.
  const Histogram& h = r.whole[Metric::skew].histogram;
  EXPECT_EQ(h.counts.front(), 2u);
  EXPECT_GE(h.counts.back(), 1u);
  // Radius-edge of the flat element is infinite: counted above the range.
  EXPECT_EQ(r.whole[Metric::radius_edge].histogram.above, 1u);
}

TEST(QualitySummary, NegativeAndZeroVolumesAreCountedAndFail) {
  const Tet inverted = {kCorner[0], kCorner[1], kCorner[3], kCorner[2]};
  const Tet flat = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
  QualityReport r = compute_quality(tets_mesh({kCorner, inverted, flat, kRegular, inverted}, {1, 1, 2, 2, 3}));
  EXPECT_EQ(r.whole.negative_volumes, 2u);
  EXPECT_EQ(r.whole.zero_volumes, 1u);
  EXPECT_EQ(r.subdomains[0].negative_volumes, 1u);
  EXPECT_EQ(r.subdomains[1].zero_volumes, 1u);
  ASSERT_EQ(r.bad.size(), 3u);
  EXPECT_EQ(r.bad[0].index, 1u);
  EXPECT_TRUE(r.bad[0].negative);
  EXPECT_FALSE(r.bad[1].negative);
  collect_failures(r);
  ASSERT_EQ(r.failures.size(), 2u);
  EXPECT_NE(r.failures[0].find("2 tetrahedra with negative volume; first: 2 (subdomain 1), 5 (subdomain 3)"),
            std::string::npos)
      << r.failures[0];
  EXPECT_NE(r.failures[1].find("1 tetrahedra with zero volume; first: 3 (subdomain 2)"), std::string::npos)
      << r.failures[1];

  QualityReport good = compute_quality(tets_mesh({kCorner}, {}));
  collect_failures(good);
  EXPECT_TRUE(good.failures.empty());
  QualityReport empty = compute_quality(TetMesh{});
  collect_failures(empty);
  ASSERT_EQ(empty.failures.size(), 1u);
  EXPECT_TRUE(std::isnan(empty.whole[Metric::skew].stat(Stat::median)));
}

// Two tetrahedra of two subdomains on one face, with every boundary and
// interface face as a triangle; then each fault a converter would trip on.
TEST(QualityStructure, CountsWhatConvertersNeed) {
  TetMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.tetrahedra = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  m.tetrahedron_refs = {1, 2};
  m.triangles = {{0, 1, 2}, {0, 1, 3}, {1, 2, 3}, {0, 2, 3}, {0, 1, 4}, {1, 2, 4}, {0, 2, 4}};
  m.triangle_refs.assign(m.triangles.size(), 1);
  auto checked = [](const TetMesh& mesh) {
    QualityReport r = compute_quality(mesh);
    collect_failures(r);
    return r;
  };
  QualityReport whole = checked(m);
  EXPECT_TRUE(whole.structure.covered_checked);
  EXPECT_EQ(whole.structure.uncovered_faces, 0u);
  EXPECT_EQ(whole.structure.stray_triangles, 0u);
  EXPECT_EQ(whole.structure.isolated_vertices, 0u);
  EXPECT_EQ(whole.structure.crowded_faces, 0u);
  EXPECT_TRUE(whole.failures.empty()) << whole.failures.front();

  TetMesh holed = m;  // the interface's triangle left out
  holed.triangles.erase(holed.triangles.begin());
  holed.triangle_refs.pop_back();
  QualityReport r = checked(holed);
  EXPECT_EQ(r.structure.uncovered_faces, 1u);
  EXPECT_TRUE(r.failures.empty()) << "reported, not a failure";
  std::ostringstream holed_text;
  write_quality_text(holed_text, r);
  EXPECT_NE(
      holed_text.str().find("1 boundary and interface faces with no triangle (their surfaces' face groups have holes"),
      std::string::npos)
      << holed_text.str();

  TetMesh one_stratum = holed;  // one subdomain: that face is inside it and needs none
  one_stratum.tetrahedron_refs = {1, 1};
  EXPECT_EQ(checked(one_stratum).structure.uncovered_faces, 0u);

  TetMesh stray = m;  // a triangle across both tetrahedra, and an unused vertex
  stray.triangles.push_back({3, 4, 1});
  stray.triangle_refs.push_back(1);
  stray.vertices.push_back({5, 5, 5});
  r = checked(stray);
  EXPECT_EQ(r.structure.stray_triangles, 1u);
  EXPECT_EQ(r.structure.first_stray, 7u);
  EXPECT_EQ(r.structure.isolated_vertices, 1u);
  EXPECT_EQ(r.structure.first_isolated, 5u);
  ASSERT_EQ(r.failures.size(), 2u);
  EXPECT_NE(r.failures[0].find("1 vertices are used by no tetrahedron; first: 6"), std::string::npos) << r.failures[0];
  EXPECT_NE(r.failures[1].find("1 triangles are not a face of any tetrahedron"), std::string::npos) << r.failures[1];
  EXPECT_NE(r.failures[1].find("first: 8"), std::string::npos) << r.failures[1];

  TetMesh crowded = m;  // a third tetrahedron on the shared face
  crowded.vertices.push_back({0.2, 0.2, 0.5});
  crowded.tetrahedra.push_back({0, 1, 2, 5});
  crowded.tetrahedron_refs.push_back(1);
  EXPECT_EQ(checked(crowded).structure.crowded_faces, 1u);

  TetMesh bare = m;  // no triangles at all: coverage is not asked
  bare.triangles.clear();
  bare.triangle_refs.clear();
  r = checked(bare);
  EXPECT_FALSE(r.structure.covered_checked);
  EXPECT_TRUE(r.failures.empty());
  std::ostringstream text;
  write_quality_text(text, r);
  EXPECT_NE(text.str().find("boundary and interface faces not checked (the mesh has no triangles)"), std::string::npos);
}

TEST(QualitySummary, OutOfRangeVertexIsAnError) {
  TetMesh m = tets_mesh({kCorner}, {});
  m.tetrahedra[0][2] = 99;
  EXPECT_EQ(error_status([&] { compute_quality(m); }), kExitFailure);
}

// ---------------------------------------------------------------- requirements

TEST(QualityRequirements, ParsesTheForms) {
  Requirement r = parse_requirement("min_dihedral>=10");
  EXPECT_EQ(r.metric, Metric::min_dihedral);
  EXPECT_EQ(r.stat, Stat::min);  // higher is better: the minimum by default
  EXPECT_EQ(r.op, CompareOp::ge);
  EXPECT_EQ(r.number, 10);
  EXPECT_TRUE(r.subdomain.empty());

  r = parse_requirement("skew.p99<0.9");
  EXPECT_EQ(r.metric, Metric::skew);
  EXPECT_EQ(r.stat, Stat::p99);
  EXPECT_EQ(r.op, CompareOp::lt);

  r = parse_requirement(" skew < 0.9 ");
  EXPECT_EQ(r.stat, Stat::max);  // lower is better: the maximum by default

  r = parse_requirement("negative_volumes==0");
  EXPECT_TRUE(r.is_count);
  EXPECT_EQ(r.count, Count::negative_volumes);
  EXPECT_EQ(r.op, CompareOp::eq);

  r = parse_requirement("sandstone:min_dihedral>=10");
  EXPECT_EQ(r.subdomain, "sandstone");
  EXPECT_EQ(r.subject(), "sandstone:min_dihedral.min");

  r = parse_requirement("upper sand: aspect_ratio.median <= 2.5e0");
  EXPECT_EQ(r.subdomain, "upper sand");
  EXPECT_EQ(r.stat, Stat::median);
  EXPECT_EQ(r.op, CompareOp::le);
  EXPECT_EQ(r.number, 2.5);

  r = parse_requirement("2:zero_volumes!=1");
  EXPECT_EQ(r.subdomain, "2");
  EXPECT_EQ(r.op, CompareOp::ne);
  EXPECT_EQ(parse_requirement("mmg_q.mean>0.5").op, CompareOp::gt);
  EXPECT_EQ(parse_requirement("volume>-1").number, -1);
}

TEST(QualityRequirements, MalformedIsAUsageError) {
  for (const char* bad :
       {"min_dihedral", "min_dihedral=>10", "min_dihedral>=abc", "min_dihedral>=", "foo>1", "skew.p101<1", "skew.p-1<1",
        "skew.pfoo<1", "skew.p5x<1", "negative_volumes.max==0", ":skew<1", "min_dihedral>=inf", "min_dihedral=10",
        ">=10", "skew<0.9x", "min_dihedral>=10>=2"}) {
    std::string message;
    EXPECT_EQ(error_status([&] { parse_requirement(bad); }, &message), kExitFailure) << bad;
    EXPECT_NE(message.find("expected"), std::string::npos) << bad << ": " << message;
    EXPECT_NE(message.find(std::string("--require '") + bad + "'"), std::string::npos) << message;
  }
  EXPECT_EQ(error_status([] { parse_requirements({"skew<1", "nope"}); }), kExitFailure);
}

TEST(QualityRequirements, EvaluatesOnWholeMeshAndSubdomains) {
  TetMesh mesh = tets_mesh({kRegular, kCorner, kSliver}, {1, 1, 2});
  mesh.subdomain_names[2] = "sandstone";
  QualityReport r = compute_quality(mesh);
  const auto results = evaluate(
      parse_requirements({"min_dihedral>=10", "1:min_dihedral>=10", "sandstone:min_dihedral>=10", "skew.median<0.6",
                          "negative_volumes==0", "tetrahedra==3", "sandstone:tetrahedra>=2"}),
      r);
  ASSERT_EQ(results.size(), 7u);
  EXPECT_FALSE(results[0].passed);  // the sliver
  EXPECT_NEAR(results[0].value, std::acos(1 / (1 + kH * kH)) * kDeg, 1e-9);
  EXPECT_TRUE(results[1].passed);
  EXPECT_FALSE(results[2].passed);
  EXPECT_NE(results[2].message.find("subdomain 2 'sandstone'"), std::string::npos) << results[2].message;
  EXPECT_TRUE(results[3].passed);  // median skew is the corner's 0.5
  EXPECT_TRUE(results[4].passed);
  EXPECT_TRUE(results[5].passed);
  EXPECT_FALSE(results[6].passed);
  r.requirements = results;
  collect_failures(r);
  ASSERT_EQ(r.failures.size(), 3u);
  EXPECT_EQ(r.failures[0].rfind("--require 'min_dihedral>=10': min_dihedral min is", 0), 0u) << r.failures[0];

  std::string message;
  EXPECT_EQ(error_status([&] { evaluate(parse_requirements({"shale:skew<1"}), r); }, &message), kExitFailure);
  EXPECT_NE(message.find("no subdomain 'shale'"), std::string::npos) << message;
  EXPECT_NE(message.find("2 'sandstone'"), std::string::npos) << message;
}

// Any percentile: p10 of ten tetrahedra is the smallest of them (nearest
// rank), p50.0 and p5.0 are the fixed median and p5, per subdomain too.
TEST(QualityRequirements, AnyPercentile) {
  EXPECT_EQ(parse_requirement("radius_ratio.p10>=0.6").percentile, 10);
  EXPECT_EQ(parse_requirement("radius_ratio.p97.5>=0.6").percentile, 97.5);
  const Requirement median = parse_requirement("radius_ratio.p50.0>=0.6");
  EXPECT_LT(median.percentile, 0);
  EXPECT_EQ(median.stat, Stat::median);
  EXPECT_EQ(parse_requirement("skew.p5.0<1").stat, Stat::p5);

  TetMesh mesh = tets_mesh({kRegular, kCorner, kCorner, kCorner, kCorner, kCorner, kCorner, kCorner, kCorner, kSliver},
                           {1, 1, 1, 1, 1, 2, 2, 2, 2, 2});
  QualityOptions options;
  options.percentiles = {10, 95};
  const QualityReport r = compute_quality(mesh, options);
  const auto results = evaluate(parse_requirements({"radius_ratio.p10<0.2", "radius_ratio.p95>0.99",
                                                    "1:radius_ratio.p10>0.5", "min_dihedral.p0<1"}),
                                r);
  // p0 was not computed: no value, so the requirement fails rather than passing unseen.
  ASSERT_EQ(results.size(), 4u);
  EXPECT_TRUE(results[0].passed) << results[0].message;  // the sliver is the lowest tenth
  EXPECT_TRUE(results[1].passed) << results[1].message;  // nearest rank 10 of 10: the regular one
  EXPECT_TRUE(results[2].passed) << results[2].message;  // subdomain 1 has no sliver
  EXPECT_FALSE(results[3].passed);
  EXPECT_NE(results[0].message.find("radius_ratio p10 is"), std::string::npos) << results[0].message;
  EXPECT_NEAR(r.whole[Metric::radius_ratio].percentile(95), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(r.whole[Metric::radius_ratio].percentile(42)));
}

// ---------------------------------------------------------------- fidelity

TEST(QualityFidelity, EnclosedVolumeSignOnACube) {
  // Unit cube, outward normals: front 0 (outside), back 1.
  SurfaceComplex c;
  ComplexBuilder b(c);
  b.begin_surface("cube", SurfaceKind::boundary, "");
  Part& part = b.begin_part();
  part.sides = {0, 1};
  const Point corner[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::uint32_t v[8];
  for (int i = 0; i < 8; ++i) v[i] = b.add_vertex(corner[i]);
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  for (const auto& f : faces) {
    b.add_triangle({v[f[0]], v[f[1]], v[f[2]]});
    b.add_triangle({v[f[0]], v[f[2]], v[f[3]]});
  }
  auto volumes = enclosed_volumes(c);
  ASSERT_EQ(volumes.size(), 1u);
  EXPECT_EQ(volumes[0].first, 1);
  EXPECT_NEAR(volumes[0].second, 1.0, 1e-12);
  // The same cube with the labels the other way round: normals into subdomain 1 (front 1, back 0).
  c.surfaces[0].parts[0].sides = {1, 0};
  EXPECT_NEAR(enclosed_volumes(c)[0].second, -1.0, 1e-12);
  for (Triangle& t : c.surfaces[0].parts[0].triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(enclosed_volumes(c)[0].second, 1.0, 1e-12);
  // Far from the origin (UTM-like coordinates), still exact enough.
  for (Point& p : c.vertices) p = 1000.0 * p + Point{6.5e5, 4.1e6, -3000};
  EXPECT_NEAR(enclosed_volumes(c)[0].second, 1e9, 1e-3);
  c.surfaces[0].parts[0].sides = {-1, 0};
  std::string message;
  EXPECT_EQ(error_status([&] { enclosed_volumes(c); }, &message), kExitFailure);
  EXPECT_NE(message.find("surface 'cube'"), std::string::npos) << message;
}

TEST(QualityFidelity, TestdataModelsEncloseTheirClosedFormVolumes) {
  // testdata/NAME.volumes: "stratum volume" lines computed from each model's parameters.
  int checked = 0;
  for (const char* name : {"layercake", "faulted", "lens", "hardcorner", "faulted_utm"}) {
    const std::string base = std::string(GEOTET_SOURCE_DIR) + "/testdata/" + name;
    std::ifstream volumes(base + ".volumes");
    if (!volumes) continue;
    SurfaceComplex model;
    read_model(base + ".gtc", model);
    const auto enclosed = enclosed_volumes(model);
    std::string stratum;
    double want = 0;
    double total = 0;
    while (volumes >> stratum >> want) {
      int id = -1;
      for (const Subdomain& s : model.subdomains)
        if (s.name == stratum) id = s.id;
      ASSERT_GE(id, 1) << name << ": " << stratum;
      const auto it = std::find_if(enclosed.begin(), enclosed.end(), [&](const auto& e) { return e.first == id; });
      ASSERT_NE(it, enclosed.end()) << name << ": " << stratum;
      EXPECT_NEAR(it->second, want, 1e-9 * want) << name << ": " << stratum;
      total += want;
      ++checked;
    }
    EXPECT_NEAR(total, 100.0 * 80 * 60, 1e-6) << name;  // the strata fill the box
  }
  if (checked == 0) GTEST_SKIP() << "testdata/*.volumes are absent";
}

TEST(QualityFidelity, TheMeshOfTheModelPasses) {
  const TetMesh mesh = box_mesh(2, 2, 2, 1);
  const SurfaceComplex model = box_model(2, 2, 2, 1);
  const auto volumes = enclosed_volumes(model);
  ASSERT_EQ(volumes.size(), 2u);
  EXPECT_NEAR(volumes[0].second, 4.0, 1e-12);
  EXPECT_NEAR(volumes[1].second, 4.0, 1e-12);
  const FidelityReport f = check_fidelity(mesh, model);
  EXPECT_TRUE(f.ok());
  ASSERT_EQ(f.strata.size(), 2u);
  EXPECT_EQ(f.strata[0].name, "lower");
  EXPECT_NEAR(f.strata[0].mesh_volume, 4.0, 1e-12);
  EXPECT_NEAR(f.strata[0].relative_error, 0.0, 1e-12);
  EXPECT_EQ(f.surface_vertices, 27u);  // the centre is on the interface
  EXPECT_GT(f.strata[1].surface_vertices, 0u);
  EXPECT_NEAR(f.max_distance, 0.0, 1e-12);
  EXPECT_NEAR(f.diagonal, std::sqrt(12.0), 1e-12);
}

TEST(QualityFidelity, MislabelledOrRemovedStratumFails) {
  const SurfaceComplex model = box_model(2, 2, 2, 1);
  TetMesh mislabelled = box_mesh(2, 2, 2, 1);
  for (std::size_t t = 0; t < 6; ++t) mislabelled.tetrahedron_refs[t] = 2;  // one cube of 'lower' labelled 'upper'
  FidelityReport f = check_fidelity(mislabelled, model);
  EXPECT_FALSE(f.ok());
  ASSERT_EQ(f.strata.size(), 2u);
  EXPECT_NEAR(f.strata[0].relative_error, 0.25, 1e-12);
  EXPECT_NEAR(f.strata[1].relative_error, 0.25, 1e-12);
  EXPECT_NE(f.strata[0].failures.at(0).find("relative error 0.25 exceeds --max-volume-error 0.01"), std::string::npos)
      << f.strata[0].failures.at(0);

  TetMesh removed = box_mesh(2, 2, 2, 1);
  std::vector<Tetrahedron> kept;
  std::vector<int> refs;
  for (std::size_t t = 0; t < removed.tetrahedra.size(); ++t)
    if (removed.tetrahedron_refs[t] == 1) {
      kept.push_back(removed.tetrahedra[t]);
      refs.push_back(1);
    }
  removed.tetrahedra = kept;
  removed.tetrahedron_refs = refs;
  QualityReport r = compute_quality(removed);
  r.fidelity = check_fidelity(removed, model);
  collect_failures(r);
  // The removed tetrahedra leave their vertices and triangles behind: both fail too.
  ASSERT_EQ(r.failures.size(), 3u);
  EXPECT_NE(r.failures[0].find("vertices are used by no tetrahedron"), std::string::npos) << r.failures[0];
  EXPECT_NE(r.failures[1].find("triangles are not a face of any tetrahedron"), std::string::npos) << r.failures[1];
  EXPECT_NE(r.failures[2].find("stratum 2 'upper': mesh volume 0 against 4"), std::string::npos) << r.failures[2];
  EXPECT_NE(r.failures[2].find("missing from the mesh"), std::string::npos) << r.failures[2];

  // Within the tolerance: passes when the limit is raised.
  EXPECT_TRUE(check_fidelity(mislabelled, model, {0.3, 0.01}).ok());
}

TEST(QualityFidelity, ShiftedMeshFailsOnDistanceOnly) {
  const SurfaceComplex model = box_model(2, 2, 2, 1);
  TetMesh shifted = box_mesh(2, 2, 2, 1);
  for (Point& p : shifted.vertices) p[0] += 0.1;
  const FidelityReport f = check_fidelity(shifted, model);
  EXPECT_FALSE(f.ok());
  for (const StratumFidelity& s : f.strata) {
    EXPECT_NEAR(s.relative_error, 0.0, 1e-12);
    EXPECT_NEAR(s.max_distance, 0.1 / std::sqrt(12.0), 1e-12);
    ASSERT_EQ(s.failures.size(), 1u);
    EXPECT_NE(s.failures[0].find("--max-distance"), std::string::npos);
  }
  EXPECT_TRUE(check_fidelity(shifted, model, {0.01, 0.05}).ok());
}

TEST(QualityFidelity, NamesThatDisagreeFail) {
  TetMesh mesh = box_mesh(1, 1, 2, 1);
  mesh.subdomain_names[1] = "upper";
  mesh.subdomain_names[2] = "lower";
  const FidelityReport f = check_fidelity(mesh, box_model(1, 1, 2, 1));
  ASSERT_EQ(f.strata.size(), 2u);
  ASSERT_FALSE(f.strata[0].failures.empty());
  EXPECT_NE(f.strata[0].failures[0].find("named 'upper' in the mesh but 'lower' in the model"), std::string::npos);
}

TEST(QualityFidelity, StratumOnlyInTheMeshFails) {
  TetMesh mesh = box_mesh(1, 1, 2, 1);
  mesh.tetrahedron_refs.back() = 7;
  const FidelityReport f = check_fidelity(mesh, box_model(1, 1, 2, 1));
  ASSERT_EQ(f.strata.size(), 3u);
  EXPECT_EQ(f.strata[2].id, 7);
  EXPECT_TRUE(std::isinf(f.strata[2].relative_error));
  EXPECT_NE(f.strata[2].failures.at(0).find("the model has no such stratum"), std::string::npos);
}

// ---------------------------------------------------------------- outputs

TEST(QualityOutput, JsonHasEverySectionAndNoNaN) {
  TetMesh mesh = box_mesh(2, 1, 2, 1);
  const Tet flat = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
  for (const Point& p : flat) mesh.vertices.push_back(p);
  const auto n = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.tetrahedra.push_back({n - 4, n - 3, n - 2, n - 1});  // infinite radius-edge ratio
  mesh.tetrahedron_refs.push_back(3);
  mesh.subdomain_names[1] = "lo\"wer";
  QualityReport r = compute_quality(mesh, {}, "box.mesh");
  r.fidelity = check_fidelity(mesh, box_model(2, 1, 2, 1));
  r.requirements = evaluate(parse_requirements({"min_dihedral>=10", "3:skew<0.5"}), r);
  collect_failures(r);
  std::ostringstream a, b;
  write_quality_json(a, r);
  write_quality_json(b, r);
  const std::string json = a.str();
  EXPECT_EQ(json, b.str());  // deterministic
  for (const char* bad : {"nan", "inf", "NaN", "Infinity"}) EXPECT_EQ(json.find(bad), std::string::npos) << bad;
  for (const char* key : {"\"whole_mesh\"", "\"subdomains\"", "\"fidelity\"", "\"requirements\"", "\"ansys_bands\"",
                          "\"histogram\"", "\"p99\"", "\"lo\\\"wer\"", "\"passed\": false", "\"radius_edge\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_NE(json.find("\"max\": null"), std::string::npos);  // the infinite radius-edge ratio
  // Shortest round-trip numbers: the regular tetrahedron's ideal dihedral angle.
  EXPECT_NE(json.find("70.52877936550931"), std::string::npos);

  std::ostringstream text;
  write_quality_text(text, r);
  for (const char* s : {"Whole mesh", "Subdomain 1 'lo\"wer'", "Subdomain 3", "median", "excellent", "####",
                        "Fidelity against the model", "Requirements", "Result: FAIL"})
    EXPECT_NE(text.str().find(s), std::string::npos) << s;
}

TEST(QualityOutput, SvgHistogramsAreWrittenAtomically) {
  const QualityReport r = compute_quality(box_mesh(2, 2, 2, 1), {}, "a<b>.mesh");
  const std::string svg = quality_svg(r, Metric::skew);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_NE(svg.find("Equivolume skew"), std::string::npos);
  EXPECT_NE(svg.find("a&lt;b&gt;.mesh"), std::string::npos);
  EXPECT_NE(svg.find("<rect"), std::string::npos);
  EXPECT_NE(svg.find("number of tetrahedra"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);

  char tmpl[] = "/tmp/geotet-quality-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = std::string(tmpl) + "/plots";
  write_quality_svgs(dir, r);
  for (const MetricInfo& m : all_metrics()) {
    std::ifstream in(dir + "/" + m.name + ".svg");
    std::stringstream content;
    content << in.rdbuf();
    EXPECT_EQ(content.str(), quality_svg(r, m.metric)) << m.name;
  }
  EXPECT_EQ(error_status([&] { write_quality_svgs(dir + "/skew.svg", r); }), kExitFailure);
  std::filesystem::remove_all(tmpl);
}
