// The progress line of long phases (mesher/live_progress.hpp): what a tick
// says, and that the ticker draws while a phase runs and stops with it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mesher/live_progress.hpp"

namespace geotet {
namespace {

using detail::live_detail;
using detail::PhaseTicker;

TEST(LiveProgress, RefinementCountsRateAndEstimate) {
  LiveCounts counts;
  counts.vertices = 20000;
  counts.tetrahedra = 110000;
  // Under the estimate: its count and the time left at the rate so far.
  EXPECT_EQ(live_detail(counts, 4, 4, 60000, 0), "20.0k of ~60.0k vertices, 110k tets, 5.00k/s, 4 s, ~8 s left");
  // Past it: the estimate was wrong, so neither is shown.
  counts.vertices = 80000;
  EXPECT_EQ(live_detail(counts, 4, 4, 60000, 30), "80.0k vertices, 110k tets, 20.0k/s, 4 s of at most 30 s");
}

TEST(LiveProgress, StepsOfAStage) {
  LiveCounts counts;
  counts.stage = "sliver pass";
  counts.done = 250;
  counts.total = 1000;
  // The time left from the stage's own rate, not the phase's.
  EXPECT_EQ(live_detail(counts, 10, 3, 0, 0), "sliver pass, 250 of 1.00k, 10 s, ~9 s left");
  counts.reset();
  EXPECT_EQ(live_detail(counts, 150, 150, 0, 0), "2 min");
}

TEST(LiveProgress, TickerDrawsWhileThePhaseRunsAndStopsWithIt) {
  std::mutex mutex;
  std::vector<ProgressEvent> events;
  const ProgressCallback callback = [&](const ProgressEvent& e) {
    std::lock_guard<std::mutex> lock(mutex);
    events.push_back(e);
  };
  LiveCounts counts;
  const auto drawn_so_far = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return events.size();
  };
  {
    const PhaseTicker ticker(true, callback, "refinement", counts, 0, 0, 0.01);
    // Until three ticks came (on a loaded machine that may take a while), at most 10 s.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (std::size_t i = 1; drawn_so_far() < 3 && std::chrono::steady_clock::now() < give_up; ++i) {
      counts.vertices = i * 100;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  std::lock_guard<std::mutex> lock(mutex);
  const std::size_t drawn = events.size();
  ASSERT_GE(drawn, 3u);
  for (const ProgressEvent& e : events) {
    EXPECT_EQ(e.phase, "refinement");
    EXPECT_EQ(e.fraction, -1.0);  // a tick neither starts nor ends the phase
  }
  EXPECT_NE(events.back().detail.find("vertices"), std::string::npos);
  // None after the ticker went out of scope (it joined its thread): three intervals later, still the same.
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_EQ(events.size(), drawn);
}

TEST(LiveProgress, NoThreadWhenProgressIsNotShown) {
  int calls = 0;
  const ProgressCallback callback = [&](const ProgressEvent&) { ++calls; };
  LiveCounts counts;
  {
    const PhaseTicker ticker(false, callback, "refinement", counts, 0, 0, 0.001);
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace geotet
