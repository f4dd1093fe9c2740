// Our layout of the protecting balls (ball_placement.hpp) judged by CGAL's
// own check: CGAL's refine_balls, a private member of its protection, run on
// our inserted balls must change none of them. Only this test reaches the
// private member (cgal_adapter.hpp, item 8); geo-mesh never does. Also pins
// the constants ball_placement.hpp copies from CGAL 5.5.
#define GEOTET_CGAL_PRIVATE_ACCESS 1
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/refine_mesh_3.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <iterator>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "geotet/mesher.hpp"
#include "geotet/model_io.hpp"
#include "mesher/cgal_adapter.hpp"
#include "mesher/cgal_domain.hpp"
#include "mesher/cgal_protection.hpp"
#include "mesher/cgal_sizes.hpp"
#include "mesher/sizing.hpp"
#include "mesher/surface_index.hpp"

namespace {

using namespace geotet;
using namespace geotet::detail;

using C3t3 = C3t3Of<CGAL::Sequential_tag>;
using Protection = cgal_adapter::Protection<C3t3, Domain, EdgeSize>;
using VertexSet = boost::unordered_set<C3t3::Vertex_handle, CGAL::Hash_handles_with_or_without_timestamps>;

}  // namespace

GEOTET_EXPOSE_REFINE_BALLS(Protection, VertexSet)

namespace {

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// The balls of the triangulation: centre and weight, sorted.
std::vector<std::pair<K::Point_3, double>> balls_of(const C3t3& c3t3) {
  std::vector<std::pair<K::Point_3, double>> balls;
  const auto& tr = c3t3.triangulation();
  for (auto v : tr.finite_vertex_handles()) balls.emplace_back(tr.point(v).point(), tr.point(v).weight());
  std::sort(balls.begin(), balls.end());
  return balls;
}

struct Judged {
  PlacementReport placement;
  std::size_t changed = 0;  // balls CGAL's check added, removed or resized
};

// Lays out and inserts our balls as geo-mesh does with default options
// (mesher.cpp's sizes, mesh_cgal.cpp's domain), then runs CGAL's check.
Judged judge(const SurfaceComplex& complex, const MeshOptions& options) {
  const std::vector<PatchSource> patches = patch_sources(complex);
  const SurfaceIndex index(complex);
  const SizingPlan plan = plan_sizes(complex, options, measure_thickness(complex, thickness_samples(complex, index)));
  CGAL::get_default_random() = CGAL::Random(0);
  CGAL::Random random(0);
  BuiltDomain built = build_domain(complex, patches, round_offset(complex), options.feature_angle, &random);
  const SizeTables sizes = make_size_tables(*built.domain, plan, built.patch_of_cgal);
  C3t3 c3t3;
  CGAL::Mesh_error_code error = CGAL::CGAL_MESH_3_NO_ERROR;
  std::atomic<bool> stop{false};
  std::vector<C3t3::Vertex_handle> inserted;
  Judged judged;
  judged.placement = protect_placed(c3t3, *built.domain, EdgeSize{&sizes}, plan.edge_min_size, options.max_vertices,
                                    &error, &stop, nullptr, &inserted);
  if (!judged.placement.placed) return judged;
  const auto before = balls_of(c3t3);
  Protection protection(c3t3, *built.domain, EdgeSize{&sizes}, plan.edge_min_size, options.max_vertices, &error, &stop);
  auto& unchecked = protection.*exposed(cgal_adapter::UncheckedVerticesOf<Protection, VertexSet>{});
  unchecked.insert(inserted.begin(), inserted.end());  // as after CGAL's own placement: every ball
  (protection.*exposed(cgal_adapter::RefineBallsOf<Protection>{}))();
  const auto after = balls_of(c3t3);
  std::vector<std::pair<K::Point_3, double>> differ;
  std::set_symmetric_difference(before.begin(), before.end(), after.begin(), after.end(), std::back_inserter(differ));
  judged.changed = differ.size();
  return judged;
}

void expect_cgal_changes_nothing(const std::string& path, const MeshOptions& options, const std::string& label) {
  const Judged judged = judge(read_models({path}), options);
  std::cout << "[ balls    ] " << label << ": " << judged.placement.balls << " balls in " << judged.placement.rounds
            << " rounds, " << judged.placement.special << " at the floor; CGAL's check changed " << judged.changed
            << "\n";
  EXPECT_TRUE(judged.placement.settled) << label << ": the layout broke CGAL's rules after " << judged.placement.rounds
                                        << " rounds";
  ASSERT_TRUE(judged.placement.placed) << label;
  EXPECT_GT(judged.placement.balls, 0u) << label;
  EXPECT_EQ(judged.changed, 0u) << label << ": CGAL's refine_balls changed our balls";
}

}  // namespace

template <class T, class = void>
struct HasEraseCounter : std::false_type {};
template <class T>
struct HasEraseCounter<T, std::void_t<decltype(std::declval<const T&>().erase_counter())>> : std::true_type {};

// cgal_adapter.hpp, entry 9: the sequential refinement with the parallel
// one's lazy queues, whose cells and vertices carry an erase counter.
TEST(CgalAdapter, SequentialRefinementAsConfigured) {
  static_assert(HasEraseCounter<C3t3::Triangulation::Cell>::value,
                "the sequential cells have no erase counter: the lazy refinement queue is not configured");
  static_assert(HasEraseCounter<C3t3::Triangulation::Vertex>::value,
                "the sequential vertices have no erase counter: the lazy refinement queue is not configured");
  // And a refinement runs with it (the queue's type is CGAL's choice from the macro).
  const SurfaceComplex complex = read_models({std::string(GEOTET_SOURCE_DIR) + "/testdata/layercake.gtc"});
  CGAL::get_default_random() = CGAL::Random(0);
  CGAL::Random random(0);
  BuiltDomain built =
      build_domain(complex, patch_sources(complex), round_offset(complex), MeshOptions{}.feature_angle, &random);
  C3t3 c3t3;
  using Criteria = CGAL::Mesh_criteria_3<C3t3::Triangulation>;
  namespace P = CGAL::parameters;
  const Criteria criteria(P::facet_angle = 25, P::facet_size = 20, P::facet_distance = 2, P::cell_radius_edge_ratio = 3,
                          P::cell_size = 20);
  cgal_adapter::add_initial_points_if_needed(c3t3, *built.domain, criteria);
  CGAL::refine_mesh_3(c3t3, *built.domain, criteria, P::no_exude(), P::no_perturb(), P::no_reset_c3t3());
  EXPECT_GT(c3t3.number_of_cells_in_complex(), 100u);
  EXPECT_EQ(c3t3.number_of_far_points(), 0u) << "a far sphere is configured (cgal_adapter.hpp, entry 9)";
}

// cgal_adapter.hpp, entry 5: the voxel grid numbers the triangles in the
// order of the tree's traversal, so the triangle it gives for a segment (the
// first of the segment's voxels' triangles that the segment crosses) is the
// tree's any_intersected_primitive: the same point and patch with the grid
// as without, on segments that cross two triangles or more (where the order
// decides) and segments along the box's walls.
TEST(CgalAdapter, GridOrderIsTheTreesTraversal) {
  for (const char* name : {"hardcorner", "faulted"}) {
    const SurfaceComplex complex = read_models({std::string(GEOTET_SOURCE_DIR) + "/testdata/" + name + ".gtc"});
    CGAL::get_default_random() = CGAL::Random(0);
    CGAL::Random random(0);
    BuiltDomain built =
        build_domain(complex, patch_sources(complex), round_offset(complex), MeshOptions{}.feature_angle, &random);
    Domain& domain = *built.domain;
    const auto ids = cgal_adapter::primitives_in_traversal_order<CgalDomain, Polyhedron>(domain);
    ASSERT_EQ(ids.size(), domain.aabb_tree().size()) << name;
    const auto box = cgal_adapter::bounding_box<CgalDomain>(domain);
    const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                      CGAL::square(box.zmax() - box.zmin()));
    CGAL::Random draw(3);
    std::vector<K::Segment_3> segments;
    for (int i = 0; i < 20000; ++i) {
      const K::Triangle_3 t = cgal_adapter::triangle_of<CgalDomain, Polyhedron>(ids[draw.get_int(0, int(ids.size()))]);
      const double u = draw.get_double(), v = draw.get_double() * (1 - u);
      const K::Point_3 on = t[0] + u * (t[1] - t[0]) + v * (t[2] - t[0]);
      const double reach = diagonal * (i % 10 == 0 ? 0.2 : 0.01);
      const auto offset = [&] {
        return K::Vector_3(draw.get_double(-reach, reach), draw.get_double(-reach, reach),
                           draw.get_double(-reach, reach));
      };
      const K::Point_3 a = on + offset();
      // Every fifth segment runs in the plane of a wall through its point.
      K::Point_3 b = a + offset();
      if (i % 5 == 1) b = K::Point_3(b.x(), b.y(), a.z());
      segments.emplace_back(a, b);
    }
    std::vector<Domain::Intersection> without;
    for (const auto& s : segments) without.push_back(domain.construct_intersection_object()(s));
    domain.install_locator(domain.build_locator(voxel_budget(complex)));
    std::size_t crossed = 0, crossed_twice = 0;
    std::vector<cgal_adapter::PrimitiveId<CgalDomain, Polyhedron>> all;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const Domain::Intersection with = domain.construct_intersection_object()(segments[i]);
      ASSERT_EQ(std::get<2>(with), std::get<2>(without[i])) << name << ", segment " << i;
      if (std::get<2>(with) == 0) continue;
      ++crossed;
      ASSERT_EQ(std::get<0>(with), std::get<0>(without[i])) << name << ", segment " << i;
      ASSERT_EQ(std::get<1>(with), std::get<1>(without[i])) << name << ", segment " << i;
      all.clear();
      domain.aabb_tree().all_intersected_primitives(segments[i], std::back_inserter(all));
      crossed_twice += all.size() > 1;
    }
    std::cout << "[ grid     ] " << name << ": " << crossed << " of " << segments.size() << " segments cross, "
              << crossed_twice << " of them two triangles or more\n";
    EXPECT_GT(crossed, segments.size() / 4) << name;
    EXPECT_GT(crossed_twice, 500u) << name;
  }
}

TEST(CgalAdapter, BallRulesAreCgals) {
  EXPECT_EQ(cgal_ball_rules::kWeightModifier, cgal_adapter::cgal_constants::weight_modifier);
  EXPECT_EQ(cgal_ball_rules::kMinIntersectionFactor, cgal_adapter::cgal_constants::min_intersection_factor);
  EXPECT_EQ(cgal_ball_rules::kDistanceDivisor, cgal_adapter::cgal_constants::distance_divisor);
}

// On every testdata model at its default sizes (the faulted model's close
// curves, the lens's closed curves, the hard corner's 1-degree branch line)
// and at the bench size.
TEST(MesherProtection, CgalsCheckChangesNoneOfOurBalls) {
  for (const std::string model : {"layercake", "lens", "faulted", "hardcorner"}) {
    const std::string path = std::string(GEOTET_SOURCE_DIR) + "/testdata/" + model + ".gtc";
    ASSERT_TRUE(exists(path)) << path;
    expect_cgal_changes_nothing(path, MeshOptions{}, model + ", defaults");
  }
  MeshOptions bench;
  bench.cell_size = 2.2;
  expect_cgal_changes_nothing(std::string(GEOTET_SOURCE_DIR) + "/testdata/faulted.gtc", bench,
                              "faulted, cell size 2.2");
}

// The same judge on the real models (../shared/data; skipped where absent):
// RING A1, A2 (curves 35 apart, over a thousand balls at the floor) and A5.
TEST(MesherProtection, CgalsCheckChangesNoneOfOurBallsOnRingModels) {
  bool any = false;
  for (const char* model :
       {"ringmesh_modelA1/modelA1.ml", "ringmesh_modelA2/modelA2.ml", "ringmesh_modelA5/modelA5.ml"}) {
    const std::string path = std::string(GEOTET_SHARED_DATA) + "/" + model;
    if (!exists(path)) continue;
    any = true;
    expect_cgal_changes_nothing(path, MeshOptions{}, model);
  }
  if (!any) GTEST_SKIP() << "the RING models are absent";
}
