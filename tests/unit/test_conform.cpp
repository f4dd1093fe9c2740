// geo-conform's library call on the raw testdata models and on small cases
// made here: the result is a valid complex (geo-validate's own checks), it
// encloses the volumes the model's planes enclose, and the report names
// every change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <sstream>

#include "conform/conform_steps.hpp"
#include "geotet/conform.hpp"
#include "geotet/error.hpp"
#include "geotet/label.hpp"
#include "geotet/model_io.hpp"
#include "geotet/validate.hpp"

namespace {

namespace fs = std::filesystem;
using geotet::Box;
using geotet::ConformOptions;
using geotet::ConformResult;
using geotet::Point;
using geotet::SurfaceComplex;

fs::path testdata(const std::string& name) { return fs::path(GEOTET_SOURCE_DIR) / "testdata" / name; }

SurfaceComplex read(const std::string& name) { return geotet::read_models({testdata(name).string()}); }

ConformOptions box_options() {
  ConformOptions o;
  o.box = Box{{0, 0, 0}, {100, 80, 60}};
  return o;
}

const geotet::SurfaceChanges& changes(const ConformResult& r, const std::string& name) {
  for (const auto& s : r.report.surfaces)
    if (s.name == name) return s;
  throw std::runtime_error("no surface " + name);
}

// Labels the complex from the testdata seeds and returns each stratum's volume.
std::map<std::string, double> volumes(SurfaceComplex complex, const std::string& seeds) {
  geotet::LabelOptions options;
  options.seeds = geotet::read_seeds_file(testdata(seeds).string());
  const geotet::LabelResult result = geotet::label_subdomains(complex, options);
  std::map<std::string, double> out;
  for (const auto& s : result.subdomains) out[s.name] = s.volume;
  return out;
}

// geo-validate's checks pass, with `free_borders` free-border chains (fault tips) left.
void expect_valid(const SurfaceComplex& complex, std::size_t free_borders = 0) {
  const geotet::ValidationReport report = geotet::validate_complex(complex);
  EXPECT_EQ(report.count(geotet::Severity::error), 0u);
  EXPECT_EQ(report[geotet::Check::free_border].count, free_borders);
}

// A grid sheet z = f(x, y) over a rectangle, as one surface.
void add_sheet(SurfaceComplex& c, const std::string& name, double x0, double x1, double y0, double y1, int n,
               const std::function<double(double, double)>& z, bool skip_middle = false) {
  geotet::ComplexBuilder b(c);
  b.begin_surface(name, geotet::SurfaceKind::horizon, "test");
  b.begin_part();
  auto at = [&](int i, int j) {
    const double x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * j / n;
    return b.add_vertex({x, y, z(x, y)});
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (skip_middle && i == n / 2 && j == n / 2) continue;
      b.add_triangle({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      b.add_triangle({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
}

}  // namespace

TEST(Conform, RawFaultedBecomesAValidComplexWithTheVolumesOfItsPlanes) {
  const ConformResult r = geotet::conform_surfaces(read("raw_faulted.gtc"), box_options());
  expect_valid(r.complex);
  // The planes of raw_faulted.gtc's generator, the fault at x = 50.
  const double lower = 80 * (20 * 50 + 0.025 * 2500) + 80 * (26 * 50 + 0.025 * 7500);
  const double middle = (160000 - 4800) + (180000 - 4800) - lower;
  const auto v = volumes(r.complex, "raw_faulted.seeds");
  EXPECT_NEAR(v.at("lower"), lower, 1e-9 * lower);
  EXPECT_NEAR(v.at("middle"), middle, 1e-9 * middle);
  EXPECT_NEAR(v.at("upper"), 480000 - lower - middle, 1e-9 * 480000);
  // Every defect the generator put in is reported.
  EXPECT_EQ(changes(r, "h1").degenerate_removed, 1u);
  EXPECT_EQ(changes(r, "h2").duplicates_removed, 1u);
  const auto& fault = changes(r, "fault");
  EXPECT_NE(std::find(fault.extended_to.begin(), fault.extended_to.end(), "top"), fault.extended_to.end());
  EXPECT_GT(fault.area_clipped, 0);  // it ran past the south and north walls
  for (const std::string& h : {"h1", "h2"}) {
    const auto& c = changes(r, h);
    EXPECT_NE(std::find(c.extended_to.begin(), c.extended_to.end(), "north"), c.extended_to.end()) << h;
    EXPECT_GE(c.pieces_trimmed, 2u) << h << ": both pieces overshoot the fault";
    EXPECT_EQ(c.free_border_chains, 0u) << h;
  }
  EXPECT_NE(std::find(changes(r, "h2").extended_to.begin(), changes(r, "h2").extended_to.end(), "east"),
            changes(r, "h2").extended_to.end());
}

TEST(Conform, FaultNetworkWithABoxMakesFiveBlocks) {
  const ConformResult r = geotet::conform_surfaces(read("raw_faults.gtc"), box_options());
  expect_valid(r.complex);
  const auto v = volumes(r.complex, "raw_faults.seeds");
  ASSERT_EQ(v.size(), 5u);
  double total = 0;
  for (const auto& [name, volume] : v) {
    EXPECT_GT(volume, 1000) << name;
    total += volume;
  }
  EXPECT_NEAR(total, 480000, 1e-6);
  // f3 stopped about 2 m short of f2: extended to it, its overshoot trimmed.
  const auto& f3 = changes(r, "f3");
  EXPECT_NE(std::find(f3.extended_to.begin(), f3.extended_to.end(), "f2"), f3.extended_to.end());
  EXPECT_GE(f3.pieces_trimmed, 1u);
}

TEST(Conform, AValidComplexKeepsItsVolumes) {
  // faulted.gtc already conforms, walls included: its walls are replaced by
  // the box's, everything else stays where it is.
  SurfaceComplex input = read("faulted.gtc");
  input.subdomains.clear();
  for (auto& s : input.surfaces)
    for (auto& p : s.parts) p.sides = {};
  ConformOptions o;
  o.box_auto = true;
  // faulted names its walls like the box's: rename them, they are replaced anyway.
  for (auto& s : input.surfaces) s.name = "input_" + s.name;
  const ConformResult r = geotet::conform_surfaces(input, o);
  expect_valid(r.complex, 1);  // the fault's tip inside L3
  const auto v = volumes(r.complex, "faulted.seeds");
  std::ifstream expected(testdata("faulted.volumes"));
  std::string name;
  double volume = 0;
  int n = 0;
  while (expected >> name >> volume) {
    EXPECT_NEAR(v.at(name), volume, 1e-9 * volume) << name;
    ++n;
  }
  EXPECT_EQ(n, 5);
}

TEST(Conform, SmallHoleIsFilledAndReported) {
  SurfaceComplex c;
  add_sheet(
      c, "h", -5, 105, -5, 85, 10, [](double, double) { return 30.0; }, true);
  const ConformResult r = geotet::conform_surfaces(c, box_options());
  expect_valid(r.complex);
  EXPECT_EQ(changes(r, "h").holes_filled, 1u);
  EXPECT_NEAR(changes(r, "h").area_out, 8000, 1e-6);
}

TEST(Conform, SheetShortOfEveryWallReachesThemAll) {
  SurfaceComplex c;
  add_sheet(c, "h", 2, 97, 3, 78, 8, [](double x, double y) { return 25 + 0.1 * x - 0.05 * y; });
  const ConformResult r = geotet::conform_surfaces(c, box_options());
  expect_valid(r.complex);
  const auto& h = changes(r, "h");
  EXPECT_EQ(h.extended_to.size(), 4u);
  EXPECT_EQ(h.free_border_chains, 0u);
  EXPECT_GT(h.area_out, 8000);  // a tilted plane over the whole 100 x 80 box
}

TEST(Conform, FarBorderStaysAndIsReported) {
  SurfaceComplex c;
  add_sheet(c, "h", -5, 105, -5, 85, 10, [](double, double) { return 30.0; });
  add_sheet(c, "tip", 20, 40, 20, 40, 4, [](double, double) { return 45.0; });  // 15 m above h, far from the walls
  const ConformResult r = geotet::conform_surfaces(c, box_options());
  const auto& tip = changes(r, "tip");
  EXPECT_EQ(tip.border_edges_extended, 0u);
  EXPECT_EQ(tip.free_border_chains, 1u);
  EXPECT_NEAR(tip.free_border_length, 80, 1e-9);
}

TEST(Conform, OverlappingSurfacesAreRejectedWithALocation) {
  SurfaceComplex c;
  add_sheet(c, "a", -5, 105, -5, 85, 6, [](double, double) { return 30.0; });
  add_sheet(c, "b", 10, 60, 10, 60, 5, [](double, double) { return 30.0; });  // lies in a
  try {
    geotet::conform_surfaces(c, box_options());
    FAIL() << "overlapping surfaces were accepted";
  } catch (const geotet::RejectedError& e) {
    const std::string what = e.formatted();
    EXPECT_TRUE(what.find("'a'") != std::string::npos || what.find("'b'") != std::string::npos) << what;
  }
}

TEST(Conform, OptionsAndNamesAreChecked) {
  EXPECT_THROW(geotet::parse_box("0,0,0,1,1", "--box"), geotet::Error);
  EXPECT_THROW(geotet::parse_box("0,0,0,1,1,x", "--box"), geotet::Error);
  EXPECT_THROW(geotet::parse_box("0,0,0,1,0,1", "--box"), geotet::Error);
  EXPECT_THROW(geotet::parse_box("0,0,0,1,nan,1", "--box"), geotet::Error);
  const Box b = geotet::parse_box("10, 20, 30, 0, 0, 0", "--box");
  EXPECT_EQ(b.min, (Point{0, 0, 0}));
  EXPECT_EQ(b.max, (Point{10, 20, 30}));
  SurfaceComplex c;
  add_sheet(c, "top", -5, 105, -5, 85, 2, [](double, double) { return 30.0; });
  EXPECT_THROW(geotet::conform_surfaces(c, box_options()), geotet::RejectedError);
  ConformOptions no_box;
  EXPECT_THROW(geotet::conform_surfaces(c, no_box), geotet::Error);
  ConformOptions unknown_top = box_options();
  unknown_top.top = "nothing";
  c.surfaces.front().name = "h";
  EXPECT_THROW(geotet::conform_surfaces(c, unknown_top), geotet::Error);
}

TEST(Conform, TopographyIsTheTopOfTheModel) {
  SurfaceComplex c;
  add_sheet(c, "topo", -5, 105, -5, 85, 10, [](double x, double) { return 50 + 0.05 * x; });
  add_sheet(c, "h", -5, 105, -5, 85, 10, [](double, double) { return 20.0; });
  ConformOptions o = box_options();
  o.top = "topo";
  const ConformResult r = geotet::conform_surfaces(c, o);
  expect_valid(r.complex);
  EXPECT_TRUE(changes(r, "top").removed);  // the box's top is above the topography everywhere
  const geotet::SurfaceChanges& east = changes(r, "east");
  EXPECT_NEAR(east.area_out, 80 * 55, 1e-6);  // the east wall up to the topography at x = 100
  SurfaceComplex labelled = r.complex;
  geotet::LabelOptions lo;
  lo.seeds = {{"below", {50, 40, 10}}, {"above", {50, 40, 40}}};
  const auto result = geotet::label_subdomains(labelled, lo);
  double total = 0;
  for (const auto& s : result.subdomains) total += s.volume;
  EXPECT_NEAR(total, 100 * 80 * 52.5, 1e-6);  // under z = 50 + 0.05 x
}

TEST(Conform, ReportIsTextAndJson) {
  const ConformResult r = geotet::conform_surfaces(read("raw_faulted.gtc"), box_options());
  std::ostringstream text, json;
  geotet::write_conform_text(text, r.report);
  geotet::write_conform_json(json, r.report);
  EXPECT_NE(text.str().find("surface 'h1'"), std::string::npos);
  EXPECT_NE(text.str().find("extend:"), std::string::npos);
  EXPECT_NE(text.str().find("trim:"), std::string::npos);
  EXPECT_NE(json.str().find("\"name\": \"fault\""), std::string::npos);
  EXPECT_NE(json.str().find("\"crossings\""), std::string::npos);
}

// Cells of random models far from the origin (soak seed 2 under UBSan:
// 424023562992 * 73856093 overflowed a signed multiplication in the snap
// grid's hash): it wraps in unsigned arithmetic, the same bits for any
// cell, negative coordinates too.
TEST(ConformGrid, CellHashWrapsWithoutOverflow) {
  using geotet::conform::CellHash;
  const std::array<std::int64_t, 3> far{424023562992, -565685424949, 140634845029};
  const std::uint64_t x = 424023562992u, y = static_cast<std::uint64_t>(-565685424949ll), z = 140634845029u;
  EXPECT_EQ(CellHash{}(far), static_cast<std::size_t>(x * 73856093u ^ y * 19349663u ^ z * 83492791u));
  EXPECT_NE(CellHash{}(far), CellHash{}({424023562992, -565685424949, 140634845030}));
}
