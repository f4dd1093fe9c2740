// CGAL's sequential perturber and exuder with a step limit (their visitors
// count the steps), so that they end with the same output on any machine.
// Private to the mesher; CGAL's classes through cgal_adapter.hpp.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>

#include "cgal_adapter.hpp"
#include "geotet/mesh_options.hpp"
#include "geotet/progress.hpp"

namespace geotet::detail {

constexpr std::size_t kMinOptimiserSteps = 20000;
constexpr std::size_t kExudeStepsPerQueued = 4;
constexpr std::size_t kPerturbStepsPerVertex = 4;

// Bounds on the sequential perturber's and exuder's work that, unlike a time
// limit, keep the output the same run after run. Without one, CGAL 5.5's
// exuder can cycle for ever (measured on the faulted testdata model at cell
// size 12) and its perturber ran 270 s after a 9 s refinement (RING A1).
// Their visitors count the steps (one per vertex or tetrahedron taken from the
// queue) and stop them by throwing between two steps, when the mesh is
// consistent; the parallel versions call no visitor.
struct StepLimitReached {};
struct StepCounter {
  std::size_t steps = 0;
  std::size_t first_queue = 0;
  std::size_t limit = 0;  // 0: per_first_queue times the first queue size
  std::size_t per_first_queue = 0;
  LiveCounts* live = nullptr;  // for the progress ticker; may be null
  void step(std::size_t queue) {
    if (steps++ == 0) {
      first_queue = queue;
      if (limit == 0) limit = std::max(kMinOptimiserSteps, per_first_queue * queue);
    }
    if (live) live->done.store(steps, std::memory_order_relaxed), live->total.store(limit, std::memory_order_relaxed);
    if (steps >= limit) throw StepLimitReached{};
  }
};
template <class C3t3>
struct ExudeVisitor {
  StepCounter* counter;
  void after_cell_pumped(std::size_t queue) { counter->step(queue); }
};
template <class C3t3>
struct PerturbVisitor {
  StepCounter* counter;
  void bound_reached(const double&) {}
  void end_of_perturbation_iteration(std::size_t queue) { counter->step(queue); }
};

// Runs `optimiser` (which calls a visitor holding `counter`); a reached step
// limit is CGAL's MAX_ITERATION_NUMBER_REACHED.
template <class Run>
CGAL::Mesh_optimization_return_code with_step_limit(const char* name, StepCounter& counter, const Run& optimiser,
                                                    const MessageCallback& note) {
  CGAL::Mesh_optimization_return_code code = CGAL::MESH_OPTIMIZATION_UNKNOWN_ERROR;
  try {
    code = optimiser();
  } catch (const StepLimitReached&) {
    code = CGAL::MAX_ITERATION_NUMBER_REACHED;
  }
  if (note)
    note(std::string(name) + ": " + std::to_string(counter.steps) + " steps of at most " +
         std::to_string(counter.limit) + " (first queue " + std::to_string(counter.first_queue) + ")");
  return code;
}

template <class C3t3>
CGAL::Mesh_optimization_return_code exude_sequential(C3t3& c3t3, double time_limit, const OptimiserSettings& settings,
                                                     const MessageCallback& note, LiveCounts* live) {
  const cgal_adapter::SliverCriterion<C3t3> criterion(settings.sliver_bound, c3t3.triangulation());
  cgal_adapter::Exuder<C3t3, ExudeVisitor<C3t3>> exuder(c3t3, criterion);
  exuder.set_time_limit(time_limit);
  StepCounter counter;
  counter.limit = static_cast<std::size_t>(std::max(0, settings.max_iterations));
  counter.per_first_queue = kExudeStepsPerQueued;
  counter.live = live;
  return with_step_limit(
      "exude", counter, [&] { return exuder(ExudeVisitor<C3t3>{&counter}); }, note);
}

template <class C3t3, class Domain>
CGAL::Mesh_optimization_return_code perturb_sequential(C3t3& c3t3, const Domain& domain, double time_limit,
                                                       const OptimiserSettings& settings, const MessageCallback& note,
                                                       LiveCounts* live) {
  const cgal_adapter::SliverCriterion<C3t3> criterion(settings.sliver_bound, c3t3.triangulation());
  cgal_adapter::Perturber<C3t3, Domain, PerturbVisitor<C3t3>> perturber(c3t3, domain, criterion);
  cgal_adapter::add_default_perturbations(perturber, c3t3, domain, criterion);  // as perturb_mesh_3
  perturber.set_time_limit(time_limit);
  StepCounter counter;
  counter.live = live;
  counter.limit =
      settings.max_iterations > 0
          ? static_cast<std::size_t>(settings.max_iterations)
          : std::max(kMinOptimiserSteps, kPerturbStepsPerVertex * c3t3.triangulation().number_of_vertices());
  const auto code = with_step_limit(
      "perturb", counter, [&] { return perturber(PerturbVisitor<C3t3>{&counter}); }, note);
  // The perturber clears its cache of sliver values when it ends normally.
  if (code == CGAL::MAX_ITERATION_NUMBER_REACHED) cgal_adapter::reset_sliver_cache(c3t3, domain);
  return code;
}

}  // namespace geotet::detail
