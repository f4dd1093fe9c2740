// Core library: the complex format, welding, text parsing, Medit IO, atomic output.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "geotet/atomic_output.hpp"
#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/medit.hpp"
#include "geotet/model_io.hpp"
#include "geotet/text_reader.hpp"

using namespace geotet;

namespace {

SurfaceComplex two_triangle_complex() {
  SurfaceComplex c;
  ComplexBuilder b(c);
  b.begin_surface("top \"quoted\" name", SurfaceKind::horizon, "in.ts");
  b.begin_part().sides = {2, 1};
  const auto v0 = b.add_vertex({0.1, 0.2, 1.0 / 3.0});
  const auto v1 = b.add_vertex({1e-300, 2.5e300, -7.0});
  const auto v2 = b.add_vertex({0.0, 1.0, std::nextafter(1.0, 2.0)});
  b.add_triangle({v0, v1, v2});
  b.begin_surface("fault", SurfaceKind::fault, "");
  b.begin_part();
  const auto v3 = b.add_vertex({5, 5, 5});
  b.add_triangle({v0, v2, v3});
  b.begin_part().sides = {0, 1};
  b.add_triangle({v3, v2, v1});
  b.add_vertex({9, 9, 9});  // isolated: must survive the round trip
  c.subdomains.push_back({1, "sand stone", Point{0.5, 0.5, 0.5}, 4.0});
  c.subdomains.push_back({2, "clay", std::nullopt, std::nullopt});
  return c;
}

std::string to_text(const SurfaceComplex& c) {
  std::ostringstream out;
  write_complex(out, c);
  return out.str();
}

SurfaceComplex from_text(const std::string& text) {
  std::istringstream in(text);
  SurfaceComplex c;
  read_complex(in, "t.gtc", c);
  return c;
}

std::string parse_error_where(const std::string& text) {
  try {
    from_text(text);
  } catch (const ParseError& e) {
    return e.where() + ": " + e.what();
  }
  return "no error";
}

}  // namespace

TEST(ComplexFormat, RoundTripIsExact) {
  const SurfaceComplex c = two_triangle_complex();
  const std::string text = to_text(c);
  const SurfaceComplex back = from_text(text);
  ASSERT_EQ(back.vertices.size(), c.vertices.size());
  for (std::size_t i = 0; i < c.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(back.vertices[i][k], c.vertices[i][k]) << i << ' ' << k;
  ASSERT_EQ(back.surfaces.size(), 2u);
  EXPECT_EQ(back.surfaces[0].name, "top \"quoted\" name");
  EXPECT_EQ(back.surfaces[0].kind, SurfaceKind::horizon);
  EXPECT_EQ(back.surfaces[0].source, "in.ts");
  EXPECT_EQ(back.surfaces[1].parts.size(), 2u);
  EXPECT_EQ(back.surfaces[1].parts[1].sides, (SidePair{0, 1}));
  EXPECT_EQ(back.surfaces[1].parts[0].sides, (SidePair{-1, -1}));
  EXPECT_EQ(back.surfaces[1].parts[1].triangles[0], (Triangle{3, 2, 1}));
  ASSERT_EQ(back.subdomains.size(), 2u);
  EXPECT_EQ(back.subdomains[0].name, "sand stone");
  EXPECT_EQ(*back.subdomains[0].size, 4.0);
  EXPECT_FALSE(back.subdomains[1].seed.has_value());
  EXPECT_EQ(to_text(back), text);  // byte-identical second generation
}

TEST(ComplexFormat, ReadsTwoFilesIntoOneComplexWelded) {
  const std::string text = to_text(two_triangle_complex());
  SurfaceComplex c;
  std::istringstream a(text), b(text);
  read_complex(a, "a.gtc", c);
  read_complex(b, "b.gtc", c);
  EXPECT_EQ(c.vertices.size(), 5u);  // the second copy welds onto the first
  EXPECT_EQ(c.surfaces.size(), 4u);
  EXPECT_EQ(c.surfaces[2].parts[0].triangles[0], c.surfaces[0].parts[0].triangles[0]);
}

TEST(ComplexFormat, ErrorsNameTheLine) {
  const std::string good = to_text(two_triangle_complex());
  EXPECT_NE(parse_error_where("").find("t.gtc:0"), std::string::npos);
  EXPECT_NE(parse_error_where("GEOTET-COMPLEX 7\n").find("t.gtc:1: format version 7"), std::string::npos);
  EXPECT_NE(parse_error_where("hello\n").find("t.gtc:1: not a GeoTet complex"), std::string::npos);
  // Truncated in the middle of the vertices.
  EXPECT_NE(parse_error_where(good.substr(0, good.find("SUBDOMAINS") - 30)).find("truncated"), std::string::npos);
  EXPECT_NE(parse_error_where("GEOTET-COMPLEX 1\nVERTICES -3\n").find("t.gtc:2: VERTICES count is negative"),
            std::string::npos);
  EXPECT_NE(parse_error_where("GEOTET-COMPLEX 1\nVERTICES 1\n0 nan 0\n").find("t.gtc:3: y is 'nan'"),
            std::string::npos);
  const std::string bad_index =
      "GEOTET-COMPLEX 1\nVERTICES 3\n0 0 0\n1 0 0\n0 1 0\nSUBDOMAINS 0\nSURFACES 1\n"
      "SURFACE \"s\" KIND horizon PARTS 1\nPART 1 FRONT -1 BACK -1\n0 1 3\nEND\n";
  EXPECT_NE(parse_error_where(bad_index).find("t.gtc:10: triangle refers to vertex 3, the file has 3"),
            std::string::npos);
  EXPECT_NE(parse_error_where(std::string("GEOTET-COMPLEX 1\n\x01\xff\xfe garbage\n")).find("t.gtc:2"),
            std::string::npos);
}

TEST(ComplexFormat, HugeCountIsRejectedBeforeAllocation) {
  std::istringstream in("GEOTET-COMPLEX 1\nVERTICES 99999999999\n");
  SurfaceComplex c;
  ReadOptions options;
  options.max_elements = 1000;
  EXPECT_THROW(read_complex(in, "t.gtc", c, options), ParseError);
}

TEST(Welding, ExactlyEqualCoordinatesOnly) {
  SurfaceComplex c;
  ComplexBuilder b(c);
  EXPECT_EQ(b.add_vertex({0.0, 1.0, 2.0}), 0u);
  EXPECT_EQ(b.add_vertex({-0.0, 1.0, 2.0}), 0u);  // -0 is 0
  EXPECT_EQ(b.add_vertex({0.0, std::nextafter(1.0, 2.0), 2.0}), 1u);
  EXPECT_EQ(b.welded_count(), 1u);
}

TEST(FormatDetection, ByExtensionAndContent) {
  EXPECT_EQ(model_format_from_path("a/b.TS"), ModelFormat::gocad_tsurf);
  EXPECT_EQ(model_format_from_path("x.ml"), ModelFormat::gocad_model3d);
  EXPECT_EQ(model_format_from_path("dir.v2/file"), ModelFormat::automatic);
  EXPECT_EQ(model_format_from_content("GEOTET-COMPLEX 1\n"), ModelFormat::complex);
  EXPECT_EQ(model_format_from_content("GOCAD Model3d 1\n"), ModelFormat::gocad_model3d);
  EXPECT_EQ(model_format_from_content("ply\nformat ascii 1.0\n"), ModelFormat::ply);
  EXPECT_EQ(model_format_from_content("<?xml version=\"1.0\"?>"), ModelFormat::vtp);
  EXPECT_THROW(model_format_from_name("dwg"), Error);
}

TEST(TextReader, NumbersAreStrict) {
  std::istringstream in("1.5 +2 0x10 1e999\n");
  TextReader r(in, "f.txt");
  ASSERT_TRUE(r.next_line());
  auto w = split_words(r.line());
  EXPECT_EQ(parse_double(r, w[0], "x"), 1.5);
  EXPECT_EQ(parse_integer(r, w[1], "n"), 2);
  EXPECT_THROW(parse_integer(r, w[2], "n"), ParseError);
  EXPECT_THROW(parse_double(r, w[3], "x"), ParseError);
}

TEST(Medit, RoundTripWithNamesAndSkippedSections) {
  TetMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.0 / 3.0}};
  m.vertex_refs = {0, 0, 0, 0};
  m.tetrahedra = {{0, 1, 2, 3}};
  m.tetrahedron_refs = {3};
  m.triangles = {{0, 2, 1}};
  m.triangle_refs = {7};
  m.subdomain_names[3] = "red sandstone";
  m.surface_names[7] = "fault_1";
  std::ostringstream out;
  write_medit(out, m);
  std::string text = out.str();
  text.insert(text.find("End"), "Corners\n1\n1\nRequiredVertices 2 1 2\n");
  std::istringstream in(text);
  const TetMesh back = read_medit(in, "m.mesh");
  EXPECT_EQ(back.vertices, m.vertices);
  EXPECT_EQ(back.tetrahedra, m.tetrahedra);
  EXPECT_EQ(back.tetrahedron_refs, m.tetrahedron_refs);
  EXPECT_EQ(back.triangles, m.triangles);
  EXPECT_EQ(back.subdomain_names.at(3), "red sandstone");
  EXPECT_EQ(back.surface_names.at(7), "fault_1");
  EXPECT_NEAR(signed_volume(m.vertices[0], m.vertices[1], m.vertices[2], m.vertices[3]), 1.0 / 18.0, 1e-15);
}

TEST(Medit, ErrorsNameTheLine) {
  auto where = [](const std::string& text) {
    std::istringstream in(text);
    try {
      read_medit(in, "m.mesh");
    } catch (const ParseError& e) {
      return e.where() + ": " + e.what();
    }
    return std::string("no error");
  };
  EXPECT_NE(where("MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 0 0\nTetrahedra\n1\n1 2 3 4 1\nEnd\n")
                .find("m.mesh:8: Tetrahedra element 1 refers to vertex 2, the file has 1"),
            std::string::npos);
  EXPECT_NE(where("MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 0\n").find("truncated"), std::string::npos);
  EXPECT_NE(where("MeshVersionFormatted 2\nDimension 2\n").find("m.mesh:2"), std::string::npos);
  EXPECT_NE(where("\x7f"
                  "ELF\x02\x01")
                .find("not a Medit"),
            std::string::npos);
  EXPECT_NE(where("").find("empty"), std::string::npos);
}

TEST(AtomicOutput, CommitRenamesAndFailureLeavesTargetUntouched) {
  const std::string dir = ::testing::TempDir();
  const std::string target = dir + "/atomic_target.txt";
  { std::ofstream(target) << "previous"; }
  {
    AtomicOutput out(target);
    out.stream() << "half";
    // no commit: as if an exception left the scope
  }
  std::ifstream in(target);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "previous");
  {
    AtomicOutput out(target);
    out.stream() << "new";
    out.commit();
  }
  std::ifstream in2(target);
  std::string text2((std::istreambuf_iterator<char>(in2)), {});
  EXPECT_EQ(text2, "new");
  struct stat st {};
  ASSERT_EQ(stat(target.c_str(), &st), 0);
  EXPECT_NE(st.st_mode & S_IRGRP, 0u) << "committed file keeps the usual permissions, not mkstemp's 0600";
  EXPECT_THROW(AtomicOutput("/nonexistent-dir/x.txt"), Error);
}

// A tool killed while it writes: the child writes a megabyte through
// AtomicOutput, flushes it (the temporary file is on disk) and is killed
// before commit(); the handler must unlink the temporary file, and the
// process must still die by the signal.
class AtomicOutputKilled : public testing::TestWithParam<int> {};

TEST_P(AtomicOutputKilled, MidWriteLeavesThePreviousTargetAndNoTemporaryFile) {
  const int signal = GetParam();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("killed_" + std::to_string(signal));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string target = (dir / "out.mesh").string();
  std::ofstream(target) << "previous";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    install_interrupt_handlers();
    AtomicOutput out(target);
    out.stream() << std::string(1 << 20, 'x');
    out.stream().flush();
    ::kill(::getpid(), signal);
    std::_Exit(0);  // not reached: the handler re-raises the signal with its default action
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child exited with status " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), signal);
  std::ifstream in(target);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}), "previous");
  std::vector<std::string> left;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) left.push_back(entry.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"out.mesh"}) << "a temporary file was left";
}

INSTANTIATE_TEST_SUITE_P(Signals, AtomicOutputKilled, testing::Values(SIGINT, SIGTERM, SIGHUP));

TEST(AtomicOutput, DevicesAreWrittenInPlaceNotReplaced) {
  {
    AtomicOutput out("/dev/null");
    out.stream() << "discarded";
    out.commit();
  }
  struct stat st {};
  ASSERT_EQ(stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null must stay a device";
  EXPECT_THROW(AtomicOutput(::testing::TempDir()), Error);  // a folder
}
