// mesh_complex: checks, thickness and sizes, the guards (time budget,
// external stop), then the CGAL part (mesh_cgal.cpp), then the self-check
// that every stratum kept its volume.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/mesher.hpp"
#include "geotet/quality.hpp"
#include "hard_places.hpp"
#include "live_progress.hpp"
#include "mesh_cgal.hpp"
#include "message_numbers.hpp"
#include "sizing.hpp"
#include "surface_index.hpp"

namespace geotet {

using detail::format_fixed;
using detail::format_number;

namespace {

// A tetrahedron whose smallest dihedral angle (degrees) is below this is flat.
constexpr double kFlatDegrees = 1;

// Resident memory of this process, in bytes (0 where /proc is missing).
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0;
  return pages_resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

enum class StopReason { none, external, total_time, phase_time, memory };

// Sets `stop` when the time budget of the run or of the current phase is
// spent, memory use passes its budget, or the caller's flag is set. It learns
// the phase from the progress reports (a fraction of 0 starts one).
class Watchdog {
 public:
  Watchdog(std::atomic<bool>& stop, const MeshOptions& options)
      : stop_(stop),
        limit_(options.time_limit),
        phase_limits_(options.phase_time_limits),
        memory_limit_(memory_budget(options.max_memory)),
        external_(options.stop),
        start_(std::chrono::steady_clock::now()),
        phase_start_(start_) {
    thread_ = std::thread([this] { watch(); });
  }
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void begin_phase(const std::string& name) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      phase_ = name;
      phase_start_ = std::chrono::steady_clock::now();
    }
    wake_.notify_all();  // a phase's limit may be shorter than the polling interval
  }
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  double remaining() const { return limit_ > 0 ? limit_ - elapsed() : std::numeric_limits<double>::infinity(); }
  StopReason reason() const { return reason_.load(); }
  double phase_limit(const std::string& phase) const {
    const auto it = phase_limits_.find(phase);
    return it != phase_limits_.end() ? it->second : 0;
  }
  double memory_limit() const { return memory_limit_; }
  double peak_memory() const { return peak_memory_.load(); }

 private:
  void stop(StopReason why) {
    reason_.store(why);
    stop_.store(true);
  }
  void watch() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!done_) {
      const double memory = resident_bytes();
      if (memory > peak_memory_.load()) peak_memory_.store(memory);
      const double phase_limit = this->phase_limit(phase_);
      const double phase_left =
          phase_limit > 0
              ? phase_limit - std::chrono::duration<double>(std::chrono::steady_clock::now() - phase_start_).count()
              : std::numeric_limits<double>::infinity();
      if (external_ && external_->load()) return stop(StopReason::external);
      if (limit_ > 0 && remaining() <= 0) return stop(StopReason::total_time);
      if (phase_left <= 0) return stop(StopReason::phase_time);
      if (memory_limit_ > 0 && memory > memory_limit_) return stop(StopReason::memory);
      const double wait = std::min({0.1, phase_left, remaining()});
      wake_.wait_for(lock, std::chrono::duration<double>(wait));
    }
  }

  std::atomic<bool>& stop_;
  double limit_;
  std::map<std::string, double> phase_limits_;
  double memory_limit_;
  std::atomic<bool>* external_;
  std::chrono::steady_clock::time_point start_, phase_start_;
  std::string phase_;
  std::atomic<StopReason> reason_{StopReason::none};
  std::atomic<double> peak_memory_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace

double memory_budget(double max_memory) {
  if (max_memory >= 0) return max_memory;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? 0.75 * static_cast<double>(pages) * static_cast<double>(page) : 0;
}

namespace {

std::string gigabytes(double bytes) { return format_fixed(bytes / (1024.0 * 1024 * 1024), 2) + " GB"; }

// Why a guard stopped CGAL, and what to change.
std::string stop_explanation(const detail::MeshStopped& stopped, const Watchdog& watchdog, const MeshOptions& options,
                             const SizingPlan& plan, const HardPlaces& places) {
  std::string why;
  const StopReason reason = stopped.max_vertices ? StopReason::none : watchdog.reason();
  const std::size_t limit = vertex_limit(options, plan);
  if (stopped.max_vertices && limit != options.max_vertices)
    return "it reached " + std::to_string(limit) + " vertices, its budget of " + format_number(options.vertex_budget) +
           " times the " + format_number(std::max(kMinExpectedVertices, plan.expected_vertices)) +
           " its sizes call for (--vertex-budget): the refinement does not converge (a facet angle near 30 "
           "degrees, surfaces meeting at tiny angles: see the hard places above) or the model needs far more "
           "vertices than its sizes say (curved surfaces at a small --facet-distance); ask for larger sizes, or "
           "raise --vertex-budget";
  if (stopped.max_vertices)
    why = "it reached --max-vertices " + std::to_string(options.max_vertices);
  else if (reason == StopReason::external)
    return "stopped on request";
  else if (reason == StopReason::phase_time)
    why = "it ran past its time limit of " + format_number(watchdog.phase_limit(stopped.phase)) + " s (--time-limit " +
          stopped.phase + "=" + format_number(watchdog.phase_limit(stopped.phase)) + ")";
  else if (reason == StopReason::memory)
    why = "its memory use passed " + gigabytes(watchdog.memory_limit()) + " (--max-memory)";
  else
    why = "the time limit of " + format_fixed(options.time_limit, 0) + " s was reached (--time-limit)";
  if (stopped.phase == "protection") {
    // CGAL 5.5's protection shrinks balls where curves come close and may not finish there.
    why +=
        "; CGAL's protection of the feature curves shrinks its balls where curves meet at small angles or "
        "run close together";
    if (!places.protection_summary.empty()) why += ", as at the hard places above: " + places.protection_summary;
    // A larger floor ends the shrinking at corners; above half the gap of two
    // close curves their balls would overlap, so it stays below that.
    const double floor = std::min(std::max(10 * plan.edge_min_size, 1e-3 * plan.diagonal), places.closest_curves / 2);
    if (floor > 1.01 * plan.edge_min_size)
      why += "; give a larger floor for the ball sizes, such as --edge-min-size " + format_number(floor) + " (now " +
             format_number(plan.edge_min_size) + "), or trim the curves there";
    else
      why += "; trim or merge the curves there, or raise the limit";
  } else {
    why += "; ask for larger sizes (--cell-size, --facet-size), fewer optimisers, or raise the limit";
  }
  return why;
}

}  // namespace

std::size_t vertex_limit(const MeshOptions& options, const SizingPlan& plan) {
  if (!(options.vertex_budget > 0)) return options.max_vertices;
  const double budget = options.vertex_budget * std::max(kMinExpectedVertices, plan.expected_vertices);
  if (options.max_vertices != 0 && budget >= static_cast<double>(options.max_vertices)) return options.max_vertices;
  return static_cast<std::size_t>(std::llround(budget));
}

MeshResult mesh_complex(const SurfaceComplex& complex, const MeshOptions& options, const ProgressCallback& progress,
                        const MessageCallback& warn, const MessageCallback& note) {
  const auto started = std::chrono::steady_clock::now();
  check_meshable(complex);
  check_mesh_options(options);
  // A memory budget under what the process holds already (the model read,
  // the libraries loaded) is a budget no run fits, not a mesh too large.
  if (const double budget = memory_budget(options.max_memory), held = resident_bytes(); budget > 0 && held >= budget)
    throw Error("--max-memory",
                format_number(budget / (1024 * 1024)) + " MB is below the " + format_number(held / (1024 * 1024)) +
                    " MB geo-mesh holds before meshing (the model read); ask for much more, such as 4G");

  // --threads bounds every parallel loop of the run, ours and CGAL's.
  const int threads = detail::thread_count(options);
  const tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism,
                                        static_cast<std::size_t>(threads));
  detail::Background background;  // joined on the way out

  std::atomic<bool> stop{false};
  Watchdog watchdog(stop, options);
  const ProgressCallback tracked = [&](const ProgressEvent& event) {
    if (event.fraction == 0.0) watchdog.begin_phase(event.phase);
    if (progress) progress(event);
  };

  MeshResult result;
  // Phases of our own (CGAL's are recorded in mesh_cgal.cpp), so that -v shows where the time goes.
  auto phase_start = std::chrono::steady_clock::now();
  auto record = [&](const char* name) {
    const auto now = std::chrono::steady_clock::now();
    result.phases.push_back({name,
                             std::chrono::duration<double>(now - phase_start).count(),
                             result.mesh.vertices.size(),
                             result.mesh.tetrahedra.size(),
                             {}});
    phase_start = now;
  };
  report(progress, "thickness", 0.0);
  const SurfaceIndex index(complex);
  const std::vector<ThicknessSample> samples = thickness_samples(complex, index);
  result.sizing = plan_sizes(complex, options, measure_thickness(complex, samples));
  plan_thinning(complex, samples, options, result.sizing);
  const SizingPlan& plan = result.sizing;
  report(progress, "thickness", 1.0);
  record("thickness");
  for (const std::string& m : plan.refined_requested)
    if (warn) warn(m);
  for (const std::string& m : plan.refined_defaults)
    if (note) note(m);
  if (!plan.thinning_warning.empty() && warn) warn(plan.thinning_warning);
  if (!plan.thinning_note.empty() && note) note(plan.thinning_note);
  if (note) {
    for (std::size_t id = 1; id < plan.thickness.size(); ++id) {
      const StratumThickness& t = plan.thickness[id];
      const Subdomain* s = complex.find_subdomain(static_cast<int>(id));
      note("stratum " + std::to_string(id) + (s && !s->name.empty() ? " '" + s->name + "'" : "") + ": thickness " +
           format_fixed(t.thickness, 4) + " (min " + format_fixed(t.minimum, 4) + ", median " +
           format_fixed(t.median, 4) + ", " + std::to_string(t.samples) + " samples), cell size " +
           format_fixed(plan.cell_size[id], 4) +
           (id < plan.grade.size() && plan.grade[id] > 0
                ? ", graded from the surface triangles at " + format_number(plan.grade[id])
                : std::string(", one size")));
    }
    note("edge size " + (plan.edge_size ? format_fixed(*plan.edge_size, 4) : std::string("per curve")) +
         ", protecting-ball floor " + format_fixed(plan.edge_min_size, 5));
  }

  phase_start = std::chrono::steady_clock::now();
  const HardPlaces places = hard_places(complex, plan);
  record("hard places");
  for (const std::string& m : places.messages)
    if (warn) warn(m);
  for (const std::string& m : places.notes)
    if (note) note(m);
  // The thinnest few as warnings, the rest counted (and listed at -v).
  const std::vector<std::string> thin = thin_pieces(complex, index, samples, plan);
  for (std::size_t i = 0; i < thin.size(); ++i)
    if (i < kHardPlacesListed ? static_cast<bool>(warn) : static_cast<bool>(note))
      (i < kHardPlacesListed ? warn : note)(thin[i]);
  if (thin.size() > kHardPlacesListed && warn)
    warn(std::to_string(thin.size() - kHardPlacesListed) +
         " more pieces of strata are thinner than the facet distance "
         "there (-v lists them)");

  const std::vector<PatchSource> patches = patch_sources(complex);
  const std::size_t limit = vertex_limit(options, plan);
  if (note)
    note("the sizes call for about " + format_fixed(plan.expected_vertices, 0) + " vertices; meshing stops at " +
         std::to_string(limit) + (limit == options.max_vertices ? " (--max-vertices)" : " (--vertex-budget)"));
  // CGAL's mesher, then the sliver removal, with `run_options` (the options,
  // or the options with one thread when the parallel mesh is redone), its
  // vertex limit the budget's.
  const auto mesh_and_improve = [&](MeshOptions run_options) {
    run_options.max_vertices = limit;
    Point origin{0, 0, 0};  // of CGAL's coordinates, until the mesh is moved back (below)
    const detail::CgalRun run{complex,
                              patches,
                              plan,
                              run_options,
                              index,
                              stop,
                              [&watchdog] { return watchdog.remaining(); },
                              tracked,
                              static_cast<bool>(progress),
                              note,
                              &background};
    try {
      const auto cgal_start = std::chrono::steady_clock::now();
      origin = detail::run_cgal_mesher(run, result);
      // What CGAL's phases do not count: building the domain's AABB trees and the conversion to our mesh.
      double in_phases = 0;
      for (const MeshPhase& p : result.phases)
        if (p.name != "thickness" && p.name != "hard places") in_phases += p.seconds;
      result.phases.push_back(
          {"output",
           std::chrono::duration<double>(std::chrono::steady_clock::now() - cgal_start).count() - in_phases,
           result.mesh.vertices.size(),
           result.mesh.tetrahedra.size(),
           {}});
    } catch (const detail::MeshStopped& stopped) {
      throw RejectedError("", "meshing stopped during " + stopped.phase + ": " +
                                  stop_explanation(stopped, watchdog, options, plan, places) + "; nothing was written");
    }
    if (result.mesh.tetrahedra.empty())
      throw RejectedError("",
                          "CGAL produced no tetrahedra; check that the strata are closed (geo-validate) and the "
                          "pairs are right (geo-label)");

    if (options.improve) {
      const auto start = std::chrono::steady_clock::now();
      report(tracked, "improve", 0.0);
      ImproveOptions improvement = options.improvement;
      improvement.origin = origin;
      improvement.stop = &stop;  // the watchdog's: the run's time limit and --time-limit improve=S
      LiveCounts live;
      improvement.live = &live;
      try {
        const detail::PhaseTicker ticker(static_cast<bool>(progress), tracked, "improve", live, 0,
                                         watchdog.phase_limit("improve"));
        result.improvement = improve_mesh(result.mesh, &index, improvement);
      } catch (const ImproveStopped&) {
        throw RejectedError(
            "", "meshing stopped during improve: " +
                    stop_explanation(detail::MeshStopped{"improve", false}, watchdog, options, plan, places) +
                    "; nothing was written");
      }
      const ImproveReport& r = result.improvement;
      MeshPhase phase{"improve",
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                      result.mesh.vertices.size(),
                      result.mesh.tetrahedra.size(),
                      {}};
      const std::string flats =
          r.flat_on_surfaces > 0 ? std::to_string(r.flat_on_surfaces) + " of them under flat tetrahedra on a surface, "
                                 : "";
      const double target = options.improvement.target_angle;
      phase.outcome =
          std::to_string(r.slivers_before) + " -> " + std::to_string(r.slivers_after) + " below " +
          format_fixed(target, 1) + " or above " + format_fixed(options.improvement.max_angle, 1) + " deg, min " +
          format_fixed(r.min_dihedral_before, 2) + " -> " + format_fixed(r.min_dihedral_after, 2) + ", max " +
          format_fixed(r.max_dihedral_before, 2) + " -> " + format_fixed(r.max_dihedral_after, 2) + " deg (" +
          std::to_string(r.edge_removals) + " edge removals, " + flats + std::to_string(r.face_flips) +
          " face flips, " + std::to_string(r.vertex_moves) + " moves, " + std::to_string(r.edge_contractions) +
          " contractions, " + std::to_string(r.edge_splits) + " splits, " + std::to_string(r.passes) +
          " passes; bulk: " + std::to_string(r.bulk_moves) + " moves in " + std::to_string(r.bulk_sweeps) + " sweeps)";
      report(progress, "improve", 1.0, phase.outcome);
      if (note) {
        note("improve: " + phase.outcome);
        note("improve steps: setup " + format_fixed(r.setup_seconds, 2) + " s, bulk flips " +
             format_fixed(r.bulk_flip_seconds, 2) + " s (" + std::to_string(r.bulk_edge_removals + r.bulk_face_flips) +
             " flips, " + std::to_string(r.bulk_block_flips) + " in parallel blocks), smoothing " +
             format_fixed(r.smoothing_seconds, 2) + " s, sliver passes " + format_fixed(r.sliver_seconds, 2) + " s");
      }
      result.phases.push_back(std::move(phase));
    }
    if (origin != Point{0, 0, 0})
      for (Point& p : result.mesh.vertices) p = p + origin;
  };
  mesh_and_improve(options);
  // CGAL's parallel mesher leaves flat tetrahedra on planar surfaces; the one
  // kind no flip inside a stratum can take out (two faces on the surface,
  // measured 1 run in 6 of the faulted model at 250k tetrahedra) the sliver
  // removal takes out by moving the surface's diagonal (0 fallbacks in 16
  // runs at cell sizes 2.2 and 12 since). Any other flat tetrahedron that
  // remains, which FLAC3D cannot use and the sequential mesher does not make,
  // has the mesh made again with one thread.
  // (No scan when the sliver removal's minimum is above the bound already.)
  if (detail::parallel_refinement(options) && options.improve && result.improvement.min_dihedral_after < kFlatDegrees) {
    std::size_t flat = 0;
    const auto& v = result.mesh.vertices;
    for (const Tetrahedron& t : result.mesh.tetrahedra)
      if (min_dihedral_angle(v[t[0]], v[t[1]], v[t[2]], v[t[3]]) < kFlatDegrees &&
          !places.bounds_angles_at(0.25 * (v[t[0]] + v[t[1]] + v[t[2]] + v[t[3]])))
        ++flat;
    if (flat > 0) {
      if (warn)
        warn("CGAL's parallel mesher left " + std::to_string(flat) + " flat tetrahedra (a dihedral angle under " +
             format_fixed(kFlatDegrees, 0) +
             " degree) that the sliver removal cannot remove, away from any hard place; "
             "meshing again with CGAL's sequential refinement on one thread");
      MeshOptions sequential = options;
      sequential.threads = 1;
      sequential.sequential_refinement = true;
      result.mesh = TetMesh{};
      result.flipped_tetrahedra = 0;
      result.improvement = ImproveReport{};
      mesh_and_improve(sequential);
    }
  }

  // Self-check: every stratum keeps its volume.
  phase_start = std::chrono::steady_clock::now();
  result.fidelity = check_fidelity(result.mesh, complex);
  for (const StratumFidelity& v : result.fidelity.strata) {
    if (v.relative_error <= 0.01 || v.model_volume <= 0) continue;
    if (warn)
      warn("stratum " + std::to_string(v.id) + (v.name.empty() ? "" : " '" + v.name + "'") + ": mesh volume " +
           format_fixed(v.mesh_volume, 6) + " differs from the volume its surfaces enclose, " +
           format_fixed(v.model_volume, 6) + ", by " + format_fixed(100 * v.relative_error, 2) +
           " percent; try a smaller --facet-distance on its surfaces");
  }
  result.min_dihedral = 180;
  const auto& v = result.mesh.vertices;
  const auto& tets = result.mesh.tetrahedra;
  // The dihedral angles in parallel, each tetrahedron's into its own slot.
  std::vector<std::array<double, 2>> angles(tets.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tets.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const Tetrahedron& t = tets[i];
                        const TetQuality q = tet_quality(v[t[0]], v[t[1]], v[t[2]], v[t[3]]);
                        angles[i] = {q[Metric::min_dihedral], q[Metric::max_dihedral]};
                      }
                    });
  // The worst tetrahedra by where they are: one group per hard place kind and
  // surfaces (the places along one junction share it), and the rest.
  struct BadGroup {
    std::size_t count = 0;
    double lowest_angle = 180, highest_angle = 0;  // of the input there
    double worst = 180;                            // the smallest of min dihedral and 180 - max
    double worst_min = 180, worst_max = 0;
    Point at{};
  };
  std::map<std::string, BadGroup> bad_at_places;
  BadGroup bad_elsewhere;
  // The input surfaces each vertex lies on (mesh triangle refs are surface
  // index + 1): a tetrahedron is in a place's wedge when it lies within the
  // place's reach and touches two of the surfaces that meet there (a zone's
  // reach, where the surfaces are closer than the size, runs far from the
  // junction along the wedge, and would take in everything around it).
  std::vector<std::vector<std::uint32_t>> on_surfaces;
  if (!places.angle_bound.empty()) {
    on_surfaces.resize(v.size());
    for (std::size_t i = 0; i < result.mesh.triangles.size(); ++i)
      for (std::uint32_t corner : result.mesh.triangles[i]) {
        auto& list = on_surfaces[corner];
        const auto s = static_cast<std::uint32_t>(result.mesh.triangle_refs[i] - 1);
        if (std::find(list.begin(), list.end(), s) == list.end()) list.push_back(s);
      }
  }
  // The nearest such place, so that a wedge's tetrahedra go to its junction rather than a far corner's reach.
  const auto wedge_of = [&](const Tetrahedron& t, const Point& centroid) -> const HardPlaces::Zone* {
    const HardPlaces::Zone* nearest = nullptr;
    double nearest_distance = 0;
    for (const HardPlaces::Zone& z : places.angle_bound) {
      const double d = distance(centroid, z.centre);
      if (d > z.radius || (nearest && d >= nearest_distance)) continue;
      std::size_t touched = 0;
      for (std::uint32_t s : z.surfaces)
        touched += std::any_of(t.begin(), t.end(), [&](std::uint32_t corner) {
          const auto& list = on_surfaces[corner];
          return std::find(list.begin(), list.end(), s) != list.end();
        });
      if (touched >= 2) nearest = &z, nearest_distance = d;
    }
    return nearest;
  };
  for (std::size_t i = 0; i < tets.size(); ++i) {
    const Tetrahedron& t = tets[i];
    const auto [lowest, highest] = angles[i];
    result.min_dihedral = std::min(result.min_dihedral, lowest);
    result.max_dihedral = std::max(result.max_dihedral, highest);
    result.below_10_degrees += lowest < 10;
    const bool bad = lowest < MeshResult::kBadMinDihedral || highest > MeshResult::kBadMaxDihedral;
    if (!bad && lowest >= 5) continue;
    const Point centroid = 0.25 * (v[t[0]] + v[t[1]] + v[t[2]] + v[t[3]]);
    const HardPlaces::Zone* zone = places.zone_at(centroid);
    if (lowest < 5) {
      ++result.below_5_degrees;
      result.below_5_at_hard_places += zone != nullptr;
    }
    if (!bad) continue;
    zone = wedge_of(t, centroid);
    BadGroup& g = zone ? bad_at_places[zone->what] : bad_elsewhere;
    ++(zone ? result.bad_at_hard_places : result.bad_elsewhere);
    ++g.count;
    if (zone)
      g.lowest_angle = std::min(g.lowest_angle, zone->angle), g.highest_angle = std::max(g.highest_angle, zone->angle);
    const double worst = std::min(lowest, 180 - highest);
    if (worst < g.worst) g.worst = worst, g.worst_min = lowest, g.worst_max = highest, g.at = centroid;
  }
  const std::size_t bad = result.bad_at_hard_places + result.bad_elsewhere;
  if (bad > 0 && (warn || note)) {
    const auto worst = [](const BadGroup& g) {
      return "the worst " + format_fixed(g.worst_min, 2) + " / " + format_fixed(g.worst_max, 2) + " degrees at " +
             format_point(g.at);
    };
    std::string m = std::to_string(bad) + " tetrahedra under " + format_fixed(MeshResult::kBadMinDihedral, 0) +
                    " or over " + format_fixed(MeshResult::kBadMaxDihedral, 0) + " degrees: ";
    if (result.bad_at_hard_places > 0) {
      std::vector<std::pair<std::string, const BadGroup*>> groups;
      for (const auto& [what, g] : bad_at_places) groups.emplace_back(what, &g);
      std::stable_sort(groups.begin(), groups.end(),
                       [](const auto& a, const auto& b) { return a.second->count > b.second->count; });
      m += std::to_string(result.bad_at_hard_places) + " where the input's own angles bound them (";
      for (std::size_t i = 0; i < groups.size() && i < kHardPlacesListed; ++i) {
        const BadGroup& g = *groups[i].second;
        m += (i ? "; " : "") + std::to_string(g.count) + " at " + groups[i].first + ", " +
             (g.lowest_angle == g.highest_angle
                  ? format_fixed(g.lowest_angle, 2)
                  : format_fixed(g.lowest_angle, 2) + " to " + format_fixed(g.highest_angle, 2)) +
             " degrees, " + worst(g);
      }
      if (groups.size() > kHardPlacesListed)
        m += "; " + std::to_string(groups.size() - kHardPlacesListed) + " more places";
      m += ")";
    } else {
      m += "none where the input's own angles bound them";
    }
    m += result.bad_elsewhere > 0
             ? "; " + std::to_string(result.bad_elsewhere) + " elsewhere (" + worst(bad_elsewhere) + ")"
             : "; none elsewhere";
    // A warning where the sliver removal fell short of what the input allows; a note otherwise.
    const auto& tell = result.bad_elsewhere > 0 ? warn : note;
    if (tell) tell(m);
  }
  if (result.below_5_degrees > 0 && warn) {
    std::string m = std::to_string(result.below_5_degrees) +
                    " tetrahedra with a dihedral angle under 5 degrees remain (smallest " +
                    format_fixed(result.min_dihedral, 2) + ")";
    if (result.below_5_at_hard_places > 0)
      m += ", " + std::to_string(result.below_5_at_hard_places) +
           " of them where the hard places above (small-angle corners, near-tangent surfaces) bound the angles";
    warn(m + "; geo-quality locates them");
  }
  record("check");
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace geotet
