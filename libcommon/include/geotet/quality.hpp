// Element quality of a tetrahedral mesh (geo-quality): per-tetrahedron metrics
// (the paper's four and the usual others), their summaries for the whole mesh
// and per subdomain, gates over those summaries (--require), and the fidelity
// of a mesh to the labelled surface complex it came from (--against).
//
// Definitions (man page geo-quality(1); /work/shared/reference/facts.md):
// V signed volume det[p1-p0, p2-p0, p3-p0]/6, L_min/L_max shortest/longest edge,
// R circumradius, r inradius.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "geotet/model.hpp"
#include "geotet/progress.hpp"
#include "geotet/tet_mesh.hpp"

namespace geotet {

// The metrics, in report order.
enum class Metric : int {
  volume,         // V (signed)
  b,              // V / L_min^3 (the paper's B; regular 0.1179)
  b_normalized,   // 6 sqrt(2) V / L_min^3 (regular 1)
  skew,           // equivolume skew 1 - V / V_ideal(R)
  aspect_ratio,   // L_max / L_min
  orthogonality,  // min over faces of cos(face normal, centroid-to-face-centroid)
  ortho_skew,     // 1 - orthogonality
  radius_ratio,   // 3 r / R
  min_dihedral,   // degrees
  max_dihedral,   // degrees
  radius_edge,    // R / L_min
  mmg_q,          // 12 sqrt(3) 6V / (sum of squared edges)^(3/2)
};
constexpr int kMetricCount = 12;

struct MetricInfo {
  Metric metric;
  const char* name;   // as in --require and JSON
  const char* title;  // for plots
  bool higher_is_better;
  double ideal;    // the regular tetrahedron's value (NaN for volume)
  double hist_lo;  // histogram range; NaN hi = from the data (nice ceiling of p99)
  double hist_hi;
  bool paper_bands;  // shares <= 0.2, >= 0.5, > 0.4
  bool ansys_bands;  // skew bands
};
const MetricInfo& metric_info(Metric metric);
const std::array<MetricInfo, kMetricCount>& all_metrics();

// Every metric of one tetrahedron; a pure function of its four corners. Never
// NaN for finite input: degenerate cases give 0 (ratios that vanish), 1 (skew)
// or +infinity (ratios that blow up). Shape metrics that contain V carry its
// sign (an inverted element scores below 0); dihedral angles, aspect ratio,
// orthogonality and radius-edge ratio do not depend on the orientation.
struct TetQuality {
  std::array<double, kMetricCount> values{};
  double operator[](Metric m) const { return values[static_cast<int>(m)]; }
  double& operator[](Metric m) { return values[static_cast<int>(m)]; }
};
TetQuality tet_quality(const Point& p0, const Point& p1, const Point& p2, const Point& p3);

// Summary statistics, in this order; percentiles are exact nearest-rank values
// (the ceil(p n)-th smallest).
enum class Stat : int { min, p1, p5, median, mean, p99, max };
constexpr int kStatCount = 7;
const char* to_string(Stat stat);

struct Histogram {
  double lo = 0, hi = 1;
  std::vector<std::size_t> counts;  // values in [lo, hi], hi in the last bin
  std::size_t below = 0;            // values < lo (not in counts)
  std::size_t above = 0;            // values > hi, infinite (not in counts)
};

struct MetricSummary {
  std::array<double, kStatCount> stats{};  // NaN when there are no tetrahedra
  std::array<double, 3> paper_bands{};     // shares <= 0.2, >= 0.5, > 0.4
  std::array<double, 5> ansys_bands{};     // shares < 0.25, < 0.5, < 0.75, < 0.9, >= 0.9
  Histogram histogram;
  // Further percentiles asked for (QualityOptions::percentiles): {p, value}.
  std::vector<std::pair<double, double>> percentiles;
  double stat(Stat s) const { return stats[static_cast<int>(s)]; }
  double percentile(double p) const;  // one of `percentiles`; NaN when not computed
};

struct GroupQuality {
  int id = 0;        // subdomain id (Medit tetrahedron ref); 0 for the whole mesh
  std::string name;  // subdomain name, empty when the mesh carries none
  bool whole_mesh = false;
  std::size_t tetrahedra = 0;
  std::size_t negative_volumes = 0;  // exact orientation test
  std::size_t zero_volumes = 0;
  double volume = 0;  // sum of signed volumes
  std::array<MetricSummary, kMetricCount> metrics;
  const MetricSummary& operator[](Metric m) const { return metrics[static_cast<int>(m)]; }
  std::string label() const;  // "whole mesh", "subdomain 2 'sandstone'"
};

struct BadTetrahedron {
  std::size_t index;  // 0-based
  int subdomain;
  double volume;
  bool negative;  // else zero (exact orientation test)
};

// Per stratum: the mesh against the surfaces it came from.
struct StratumFidelity {
  int id = 0;
  std::string name;
  double mesh_volume = 0;
  double model_volume = 0;
  double relative_error = 0;         // |mesh - model| / |model|; infinite when the model has none
  std::size_t surface_vertices = 0;  // vertices of mesh triangles used by its tetrahedra
  double max_distance = 0;           // relative to the model's bounding-box diagonal
  double mean_distance = 0;
  std::vector<std::string> failures;
};

// The mesh's triangles of one surface against that surface of the model
// (not any surface: a triangle across an unresolved wedge has its vertices
// on two surfaces, and its centroid and edge midpoints on neither).
struct SurfaceFidelity {
  int id = 0;        // the mesh's surface id (triangle ref)
  std::string name;  // the model surface it was measured against
  std::size_t triangles = 0;
  double max_distance = 0;   // over vertices, centroids and edge midpoints, relative to the diagonal
  double mean_distance = 0;  // of the centroids
  Point worst{0, 0, 0};      // where the largest distance is
  std::vector<std::string> failures;
};

struct FidelityOptions {
  double max_volume_error = 0.01;
  double max_distance = 0.01;
  // For SurfaceFidelity: the points of a surface triangle, relative to the
  // diagonal; negative: measured and reported, not a failure. Not a failure
  // by default yet: geo-mesh's own default meshes of testdata/hardcorner
  // (the 1-degree wedge: 0.0048, every run) and testdata/faulted (2 of 12
  // runs with two threads: a triangle of h3 or h4 with a vertex on the
  // other, where the 2-thick layer meets the fault: 0.014) would fail any
  // limit that catches an unresolved wedge.
  double max_surface_distance = -1;
};

struct FidelityReport {
  std::string model;  // its label, for messages
  FidelityOptions options;
  double diagonal = 0;               // of the model's bounding box
  std::size_t surface_vertices = 0;  // 0 when the mesh has no triangles (distances not measured)
  double max_distance = 0;           // relative, over all surface vertices
  double mean_distance = 0;
  std::vector<StratumFidelity> strata;    // by id
  std::vector<SurfaceFidelity> surfaces;  // by mesh surface id
  std::vector<std::string> notes;         // things not measured, and why
  bool ok() const;
};

// The labelled model's enclosed volume per subdomain id (divergence theorem
// over the parts that have it on one side). Throws Error when a part's sides
// are unknown.
std::vector<std::pair<int, double>> enclosed_volumes(const SurfaceComplex& model);
FidelityReport check_fidelity(const TetMesh& mesh, const SurfaceComplex& model, const FidelityOptions& options = {});
// The SurfaceFidelity of each surface of the mesh (check_fidelity calls it).
// A mesh surface is the model's of the same name (geo-mesh writes the
// names); one without a name or with a name the model lacks is left out,
// with a note.
// `centre`: the model's box centre, around which distances are measured (UTM coordinates keep their digits).
std::vector<SurfaceFidelity> surface_fidelity(const TetMesh& mesh, const SurfaceComplex& model, const Point& centre,
                                              double diagonal, const FidelityOptions& options,
                                              std::vector<std::string>& notes);

// --require: [SUBDOMAIN:]NAME[.STAT] OP NUMBER.
enum class CompareOp { lt, le, gt, ge, eq, ne };
enum class Count { tetrahedra, negative_volumes, zero_volumes };

struct Requirement {
  std::string text;
  std::string subdomain;  // name or id; empty = whole mesh
  bool is_count = false;
  Metric metric = Metric::volume;
  Count count = Count::tetrahedra;
  Stat stat = Stat::min;
  // A percentile not among the fixed statistics ("p10", "p95.5"), 0 to 100;
  // negative when `stat` applies.
  double percentile = -1;
  CompareOp op = CompareOp::ge;
  double number = 0;
  std::string subject() const;    // "sandstone:min_dihedral.min"
  std::string stat_text() const;  // "min", "p10"
};

// Throws Error (exit 2) saying what was expected.
Requirement parse_requirement(const std::string& text);
std::vector<Requirement> parse_requirements(const std::vector<std::string>& texts);

struct RequirementResult {
  Requirement requirement;
  double value = 0;  // NaN when there is nothing to measure (no tetrahedra)
  bool passed = false;
  std::string message;  // "min_dihedral min is 3.2 (whole mesh)"
};

// How the mesh's parts fit together, which converters rely on: FLAC3D's
// face groups are faces of zones, ParaView's surfaces bound cells.
struct MeshStructure {
  std::size_t isolated_vertices = 0;  // used by no tetrahedron
  std::size_t stray_triangles = 0;    // not a face of any tetrahedron
  std::size_t crowded_faces = 0;      // faces of three or more tetrahedra (overlapping elements)
  // Faces on the mesh's boundary or between two subdomains with no triangle;
  // counted only when the mesh has triangles (covered_checked). Reported, not
  // a failure: other meshers write triangles only for the surfaces asked for.
  std::size_t uncovered_faces = 0;
  bool covered_checked = false;
  std::size_t first_isolated = 0, first_stray = 0;  // 0-based, when counted
};

struct QualityOptions {
  int bins = 20;
  std::vector<double> percentiles;  // further percentiles to compute (0 to 100), such as a requirement's p10
  std::size_t listed_bad = 10;      // how many negative/zero tetrahedra to name
  ProgressCallback progress;        // "metrics", by tetrahedra measured
};

struct QualityReport {
  std::string mesh;  // label
  std::size_t vertices = 0, triangles = 0;
  GroupQuality whole;
  std::vector<GroupQuality> subdomains;  // by id
  std::vector<BadTetrahedron> bad;       // the first negative or zero volumes
  MeshStructure structure;
  std::optional<FidelityReport> fidelity;
  std::vector<RequirementResult> requirements;
  std::vector<std::string> failures;  // "where: what"; the mesh fails when not empty

  // A subdomain's summary, by name or by id; nullptr when there is none.
  const GroupQuality* find_group(const std::string& subdomain) const;
};

QualityReport compute_quality(const TetMesh& mesh, const QualityOptions& options = {},
                              const std::string& label = "mesh");

// Throws Error (exit 2) for a subdomain the mesh does not have.
std::vector<RequirementResult> evaluate(const std::vector<Requirement>& requirements, const QualityReport& report);

// Fills report.failures from the volumes, the structure (isolated vertices,
// stray triangles, overlapping tetrahedra), the fidelity check and the requirements.
void collect_failures(QualityReport& report);

void write_quality_text(std::ostream& out, const QualityReport& report);
void write_quality_json(std::ostream& out, const QualityReport& report);
// One SVG histogram per metric, DIR/<metric>.svg (the folder is created), each
// written atomically.
void write_quality_svgs(const std::string& dir, const QualityReport& report);
// The SVG of one metric's histogram (whole mesh).
std::string quality_svg(const QualityReport& report, Metric metric);

}  // namespace geotet
