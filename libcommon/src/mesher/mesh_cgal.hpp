// Internal to the mesher: the interface between the orchestration
// (mesher.cpp) and the one translation unit that includes CGAL's Mesh_3
// headers (mesh_cgal.cpp). No CGAL here.
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "geotet/mesh_options.hpp"
#include "geotet/mesh_result.hpp"
#include "geotet/progress.hpp"
#include "sizing.hpp"
#include "surface_index.hpp"

namespace geotet::detail {

// Work the run need not wait for (freeing CGAL's triangulation while the
// sliver removal runs): each task on a thread of its own, all joined when
// this goes out of scope.
class Background {
 public:
  Background() = default;
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  ~Background() {
    for (std::thread& t : threads_) t.join();
  }
  void run(std::function<void()> task) { threads_.emplace_back(std::move(task)); }

 private:
  std::vector<std::thread> threads_;
};

struct CgalRun {
  const SurfaceComplex& complex;
  const std::vector<PatchSource>& patches;
  const SizingPlan& plan;
  const MeshOptions& options;
  const SurfaceIndex& index;  // orients triangles on surfaces with one stratum on both sides
  std::atomic<bool>& stop;
  std::function<double()> remaining_seconds;  // of the time budget; infinity when there is none
  ProgressCallback progress;
  bool live_progress = false;  // the caller shows progress: publish counts while CGAL works
  MessageCallback note;
  Background* background = nullptr;  // for work after the mesh is out; none: done in place
};

// Thrown when the stop flag or --max-vertices stopped CGAL; the mesh is junk.
struct MeshStopped {
  std::string phase;
  bool max_vertices = false;
};

// The threads a run uses: --threads, or every core for 0.
inline int thread_count(const MeshOptions& options) {
  return options.threads > 0 ? options.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Whether CGAL's parallel refinement (CGAL::Parallel_tag) meshes: with
// several threads, and on one thread too unless the options ask for CGAL's
// sliver perturber or exuder, whose parallel versions stop only at a time
// limit (the same options would give other meshes on another machine), or
// for the sequential path (the flat-tetrahedron fallback). One thread of the
// parallel refinement is deterministic and refines in 0.5 to 0.7 of the
// sequential one's time, for a fifth to a half more memory
// (bench/results/scale-2026-12-21-d2dfd42.md: RING A1 at 2.6M tetrahedra and
// four models at default sizes). GEOTET_CGAL_TAG=parallel or sequential
// overrides it on one thread, for benchmarks (other values are ignored).
bool parallel_refinement(const MeshOptions& options);

// Fills result.mesh, result.phases and the counts. The mesh's coordinates
// are CGAL's, near the origin: the model's minus the returned offset (zero
// unless the model lies far from the origin), for the caller to add back.
Point run_cgal_mesher(const CgalRun& run, MeshResult& result);

}  // namespace geotet::detail
