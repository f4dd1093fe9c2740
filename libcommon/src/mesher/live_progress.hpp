// Live progress of a phase that runs inside a library call we cannot
// interrupt (CGAL's refinement, our sliver removal): the phase publishes
// LiveCounts (progress.hpp) as it goes, and a ticker thread draws them a few
// times a second through the progress callback, until it goes out of scope.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "geotet/progress.hpp"

namespace geotet::detail {

// The line a tick shows: counts, the rate, the time, and the end where one
// can be told (steps of a known count; the vertices the sizes call for,
// while the mesh is under them; the phase's time limit).
// `seconds` since the phase began, `stage_seconds` since its current stage did.
std::string live_detail(const LiveCounts& counts, double seconds, double stage_seconds, double expected_vertices,
                        double time_limit);

class PhaseTicker {
 public:
  // No thread when `shown` is false (stderr is not a terminal).
  PhaseTicker(bool shown, const ProgressCallback& progress, std::string phase, const LiveCounts& counts,
              double expected_vertices = 0, double time_limit = 0, double interval = 0.25);
  ~PhaseTicker();
  PhaseTicker(const PhaseTicker&) = delete;
  PhaseTicker& operator=(const PhaseTicker&) = delete;

 private:
  void tick_until_done();

  ProgressCallback progress_;  // empty: no thread
  std::string phase_;
  const LiveCounts& counts_;
  double expected_vertices_, time_limit_, interval_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace geotet::detail
