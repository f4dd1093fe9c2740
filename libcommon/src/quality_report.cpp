// geo-quality's report as text and as JSON.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <string_view>

#include "geotet/geometry.hpp"
#include "geotet/quality.hpp"
#include "geotet/text_reader.hpp"
#include "json_writer.hpp"
#include "quality_format.hpp"

namespace geotet {

using namespace quality_format;

namespace {
constexpr const char* kPaperBandNames[3] = {"<=0.2", ">=0.5", ">0.4"};
constexpr const char* kAnsysBandNames[5] = {"excellent", "good", "fair", "poor", "bad"};
}  // namespace

// ---------------------------------------------------------------- text

namespace {

// A column `width` wide; a value that fills it still gets a blank on its
// inner side, so that two columns never run together ("3.165644476e+10").
std::string pad(const std::string& s, std::size_t width, bool left = false) {
  if (s.size() >= width) return left ? s + ' ' : ' ' + s;
  return left ? s + std::string(width - s.size(), ' ') : std::string(width - s.size(), ' ') + s;
}

void write_group_text(std::ostream& out, const GroupQuality& g) {
  std::string head =
      g.whole_mesh ? std::string("Whole mesh") : "Subdomain " + std::to_string(g.id) + quoted_name(g.name);
  out << head << ": " << g.tetrahedra << " tetrahedra, volume " << num(g.volume, 10) << ", " << g.negative_volumes
      << " negative, " << g.zero_volumes << " zero\n";
  out << "  " << pad("metric", 15, true);
  for (int s = 0; s < kStatCount; ++s) out << pad(to_string(static_cast<Stat>(s)), 12);
  out << pad("ideal", 10) << "\n";
  for (const MetricInfo& m : all_metrics()) {
    out << "  " << pad(m.name, 15, true);
    for (double v : g[m.metric].stats) out << pad(num(v), 12);
    out << pad(num(m.ideal, 4), 10) << "\n";
  }
  out << "  " << pad("bands", 15, true);
  for (const char* b : kPaperBandNames) out << pad(b, 9);
  for (const char* b : kAnsysBandNames) out << pad(b, 10);
  out << "\n";
  for (const MetricInfo& m : all_metrics()) {
    if (!m.paper_bands && !m.ansys_bands) continue;
    out << "  " << pad(m.name, 15, true);
    for (double s : g[m.metric].paper_bands) out << pad(percent(s), 9);
    for (double s : g[m.metric].ansys_bands) out << pad(percent(s), 10);
    out << "\n";
  }
  out << "\n";
}

void write_histogram_text(std::ostream& out, const MetricInfo& m, const Histogram& h) {
  out << m.name << ": " << m.title << (m.higher_is_better ? " (higher is better" : " (lower is better");
  if (!std::isnan(m.ideal)) out << ", ideal " << num(m.ideal, 4);
  out << ")\n";
  std::size_t top = 0;
  for (std::size_t c : h.counts) top = std::max(top, c);
  const std::size_t bins = h.counts.size();
  const double width = (h.hi - h.lo) / static_cast<double>(bins);
  if (h.below) out << "  " << pad("< " + num(h.lo, 4), 21) << " | " << h.below << "\n";
  for (std::size_t k = 0; k < bins; ++k) {
    const double a = h.lo + width * static_cast<double>(k), b = h.lo + width * static_cast<double>(k + 1);
    std::size_t len = top ? (h.counts[k] * 50 + top / 2) / top : 0;
    if (h.counts[k] && len == 0) len = 1;
    out << "  " << pad(num(a, 4), 9) << " - " << pad(num(b, 4), 9) << " |" << pad(std::string(len, '#'), 50, true)
        << ' ' << h.counts[k] << "\n";
  }
  if (h.above) out << "  " << pad("> " + num(h.hi, 4), 21) << " | " << h.above << "\n";
  out << "\n";
}

}  // namespace

void write_quality_text(std::ostream& out, const QualityReport& r) {
  out << "geo-quality report: " << r.mesh << "\n";
  out << r.vertices << " vertices, " << r.triangles << " triangles, " << r.whole.tetrahedra << " tetrahedra in "
      << r.subdomains.size() << " subdomain(s)\n";
  const MeshStructure& st = r.structure;
  out << "Structure: " << st.isolated_vertices << " isolated vertices, " << st.stray_triangles
      << " triangles on no tetrahedron, " << st.crowded_faces << " faces of three or more tetrahedra, ";
  if (st.covered_checked)
    out << st.uncovered_faces << " boundary and interface faces with no triangle"
        << (st.uncovered_faces > 0 ? " (their surfaces' face groups have holes there)" : "") << "\n";
  else
    out << "boundary and interface faces not checked (the mesh has no triangles)\n";
  out << "Percentiles are nearest-rank; b = V/Lmin^3 (regular 0.1179), b_normalized = 6*sqrt(2)*V/Lmin^3 (regular 1); "
         "angles in degrees.\n\n";
  write_group_text(out, r.whole);
  for (const GroupQuality& g : r.subdomains) write_group_text(out, g);

  out << "Histograms (whole mesh, " << (r.whole.metrics[0].histogram.counts.size()) << " bins)\n\n";
  for (const MetricInfo& m : all_metrics()) write_histogram_text(out, m, r.whole[m.metric].histogram);

  if (r.fidelity) {
    const FidelityReport& f = *r.fidelity;
    out << "Fidelity against the model (bounding-box diagonal " << num(f.diagonal) << "; limits: volume error "
        << num(f.options.max_volume_error) << ", distance " << num(f.options.max_distance) << " of the diagonal)\n";
    out << "  " << pad("stratum", 24, true) << pad("mesh volume", 15) << pad("model volume", 15)
        << pad("rel. error", 12) << pad("vertices", 10) << pad("max dist", 11) << pad("mean dist", 11) << "  status\n";
    for (const StratumFidelity& s : f.strata) {
      out << "  " << pad(std::to_string(s.id) + quoted_name(s.name), 24, true) << pad(num(s.mesh_volume, 10), 15)
          << pad(num(s.model_volume, 10), 15) << pad(num(s.relative_error, 4), 12)
          << pad(std::to_string(s.surface_vertices), 10) << pad(num(s.max_distance, 4), 11)
          << pad(num(s.mean_distance, 4), 11) << "  " << (s.failures.empty() ? "ok" : "FAIL") << "\n";
    }
    out << "  all surface vertices: " << f.surface_vertices << ", max distance " << num(f.max_distance, 4) << ", mean "
        << num(f.mean_distance, 4) << "\n";
    if (!f.surfaces.empty()) {
      out << "  Surfaces against their own (vertices, centroids, edge midpoints; limit "
          << (f.options.max_surface_distance >= 0 ? num(f.options.max_surface_distance) + " of the diagonal"
                                                  : std::string("none, --max-surface-distance sets one"))
          << ")\n";
      out << "  " << pad("surface", 24, true) << pad("triangles", 10) << pad("max dist", 11) << pad("mean dist", 11)
          << "  " << pad("worst at", 36, true) << "  status\n";
      for (const SurfaceFidelity& s : f.surfaces)
        out << "  " << pad(std::to_string(s.id) + quoted_name(s.name), 24, true) << pad(std::to_string(s.triangles), 10)
            << pad(num(s.max_distance, 4), 11) << pad(num(s.mean_distance, 4), 11) << "  "
            << pad(format_point(s.worst), 36, true) << "  " << (s.failures.empty() ? "ok" : "FAIL") << "\n";
    }
    for (const std::string& note : f.notes) out << "  note: " << note << "\n";
    out << "\n";
  }
  if (!r.requirements.empty()) {
    out << "Requirements\n";
    for (const RequirementResult& q : r.requirements)
      out << "  " << (q.passed ? "ok    " : "FAIL  ") << pad(q.requirement.text, 28, true) << ' ' << q.message << "\n";
    out << "\n";
  }
  out << "Result: " << (r.failures.empty() ? "PASS" : "FAIL") << "\n";
  for (const std::string& f : r.failures) out << "  " << f << "\n";
}

// ---------------------------------------------------------------- JSON

namespace {

// A name, or null when there is none.
void name_field(JsonWriter& j, std::string_view key, const std::string& name) {
  j.key(key);
  if (name.empty())
    j.null();
  else
    j.value(name);
}

void write_group_json(JsonWriter& j, const GroupQuality& g) {
  j.begin_object();
  if (!g.whole_mesh) j.field("id", g.id);
  name_field(j, "name", g.name);
  j.field("tetrahedra", g.tetrahedra);
  j.field("negative_volumes", g.negative_volumes);
  j.field("zero_volumes", g.zero_volumes);
  j.field("volume", g.volume);
  j.key("metrics");
  j.begin_object();
  for (const MetricInfo& m : all_metrics()) {
    const MetricSummary& s = g[m.metric];
    j.key(m.name);
    j.begin_object();
    for (int k = 0; k < kStatCount; ++k) j.field(to_string(static_cast<Stat>(k)), s.stats[k]);
    for (const auto& [p, value] : s.percentiles) j.field("p" + shortest(p), value);
    if (m.paper_bands) {
      j.key("bands");
      j.begin_object();
      for (int k = 0; k < 3; ++k) j.field(kPaperBandNames[k], s.paper_bands[k]);
      j.end_object();
    }
    if (m.ansys_bands) {
      j.key("ansys_bands");
      j.begin_object();
      for (int k = 0; k < 5; ++k) j.field(kAnsysBandNames[k], s.ansys_bands[k]);
      j.end_object();
    }
    j.key("histogram");
    j.begin_object();
    j.field("lo", s.histogram.lo);
    j.field("hi", s.histogram.hi);
    j.field("below", s.histogram.below);
    j.field("above", s.histogram.above);
    j.key("counts");
    j.begin_array(JsonWriter::Layout::one_line);
    for (std::size_t c : s.histogram.counts) j.value(c);
    j.end_array();
    j.end_object();
    j.end_object();
  }
  j.end_object();
  j.end_object();
}

}  // namespace

namespace {
// "passed" and the "failures" that decide it.
void write_verdict(JsonWriter& j, const std::vector<std::string>& failures) {
  j.field("passed", failures.empty());
  j.key("failures");
  j.begin_array();
  for (const std::string& x : failures) j.value(x);
  j.end_array();
}
}  // namespace

void write_quality_json(std::ostream& out, const QualityReport& r) {
  JsonWriter j(out, text_format::kShortest);
  j.begin_object();
  j.field("tool", "geo-quality");
  j.field("version", GEOTET_VERSION);
  j.field("mesh", r.mesh);
  j.field("vertices", r.vertices);
  j.field("triangles", r.triangles);
  j.field("tetrahedra", r.whole.tetrahedra);
  j.field("passed", r.failures.empty());
  j.key("failures");
  j.begin_array();
  for (const std::string& f : r.failures) j.value(f);
  j.end_array();
  j.key("structure");
  j.begin_object();
  j.field("isolated_vertices", r.structure.isolated_vertices);
  j.field("stray_triangles", r.structure.stray_triangles);
  j.field("crowded_faces", r.structure.crowded_faces);
  j.key("uncovered_faces");
  if (r.structure.covered_checked)
    j.value(r.structure.uncovered_faces);
  else
    j.null();
  j.end_object();
  j.key("metric_definitions");
  j.begin_array();
  for (const MetricInfo& m : all_metrics()) {
    j.begin_object();
    j.field("name", m.name);
    j.field("title", m.title);
    j.field("higher_is_better", m.higher_is_better);
    j.field("ideal", m.ideal);
    j.field("default_stat", m.higher_is_better ? "min" : "max");
    j.end_object();
  }
  j.end_array();
  j.key("whole_mesh");
  write_group_json(j, r.whole);
  j.key("subdomains");
  j.begin_array();
  for (const GroupQuality& g : r.subdomains) write_group_json(j, g);
  j.end_array();
  j.key("bad_tetrahedra");
  j.begin_array();
  for (const BadTetrahedron& b : r.bad) {
    j.begin_object();
    j.field("number", b.index + 1);
    j.field("subdomain", b.subdomain);
    j.field("kind", b.negative ? "negative" : "zero");
    j.field("volume", b.volume);
    j.end_object();
  }
  j.end_array();
  if (r.fidelity) {
    const FidelityReport& f = *r.fidelity;
    j.key("fidelity");
    j.begin_object();
    j.field("passed", f.ok());
    j.field("diagonal", f.diagonal);
    j.field("max_volume_error", f.options.max_volume_error);
    j.field("max_distance_limit", f.options.max_distance);
    j.key("max_surface_distance_limit");
    if (f.options.max_surface_distance >= 0)
      j.value(f.options.max_surface_distance);
    else
      j.null();
    j.field("surface_vertices", f.surface_vertices);
    j.field("max_distance", f.max_distance);
    j.field("mean_distance", f.mean_distance);
    j.key("notes");
    j.begin_array();
    for (const std::string& note : f.notes) j.value(note);
    j.end_array();
    j.key("strata");
    j.begin_array();
    for (const StratumFidelity& s : f.strata) {
      j.begin_object();
      j.field("id", s.id);
      name_field(j, "name", s.name);
      j.field("mesh_volume", s.mesh_volume);
      j.field("model_volume", s.model_volume);
      j.field("relative_error", s.relative_error);
      j.field("surface_vertices", s.surface_vertices);
      j.field("max_distance", s.max_distance);
      j.field("mean_distance", s.mean_distance);
      write_verdict(j, s.failures);
      j.end_object();
    }
    j.end_array();
    j.key("surfaces");
    j.begin_array();
    for (const SurfaceFidelity& s : f.surfaces) {
      j.begin_object();
      j.field("id", s.id);
      name_field(j, "name", s.name);
      j.field("triangles", s.triangles);
      j.field("max_distance", s.max_distance);
      j.field("mean_distance", s.mean_distance);
      j.key("worst");
      j.begin_array();
      for (double x : s.worst) j.value(x);
      j.end_array();
      write_verdict(j, s.failures);
      j.end_object();
    }
    j.end_array();
    j.end_object();
  }
  j.key("requirements");
  j.begin_array();
  for (const RequirementResult& q : r.requirements) {
    j.begin_object();
    j.field("expression", q.requirement.text);
    j.field("subject", q.requirement.subject());
    j.field("value", q.value);
    j.field("passed", q.passed);
    j.field("message", q.message);
    j.end_object();
  }
  j.end_array();
  j.end_object();
}

}  // namespace geotet
