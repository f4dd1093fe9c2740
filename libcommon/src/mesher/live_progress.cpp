#include "live_progress.hpp"

#include <cmath>
#include <cstdio>

namespace geotet::detail {

namespace {
// Three digits, so that a line fits a terminal: 999 -> "999", 45678 ->
// "45.7k", 252400 -> "252k", 2.3e6 -> "2.30M".
std::string short_count(double n) {
  char text[32];
  const double scale = n < 1e3 ? 1 : n < 1e6 ? 1e3 : 1e6;
  const double x = n / scale;
  std::snprintf(text, sizeof text,
                scale == 1 || x >= 100 ? "%.0f%s"
                : x >= 10              ? "%.1f%s"
                                       : "%.2f%s",
                x,
                scale == 1     ? ""
                : scale == 1e3 ? "k"
                               : "M");
  return text;
}
std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, s < 100 ? "%.0f s" : "%.0f min", s < 100 ? s : s / 60);
  return text;
}
}  // namespace

std::string live_detail(const LiveCounts& counts, double seconds, double stage_seconds, double expected_vertices,
                        double time_limit) {
  std::string text;
  const auto add = [&text](const std::string& part) { text += (text.empty() ? "" : ", ") + part; };
  const double vertices = static_cast<double>(counts.vertices.load(std::memory_order_relaxed));
  const double tetrahedra = static_cast<double>(counts.tetrahedra.load(std::memory_order_relaxed));
  const double done = static_cast<double>(counts.done.load(std::memory_order_relaxed));
  const double total = static_cast<double>(counts.total.load(std::memory_order_relaxed));
  std::string left;  // the end, where it can be told
  if (const char* stage = counts.stage.load(std::memory_order_relaxed)) add(stage);
  if (vertices > 0) {
    // The estimate is low with default sizes (bench/bench_budget.sh): it
    // is shown only while the mesh is under it.
    const bool under_estimate = expected_vertices > vertices;
    add(short_count(vertices) + (under_estimate ? " of ~" + short_count(expected_vertices) : "") + " vertices");
    if (tetrahedra > 0) add(short_count(tetrahedra) + " tets");
    if (seconds > 0.5) add(short_count(vertices / seconds) + "/s");
    if (under_estimate && seconds > 2)
      left = "~" + seconds_text((expected_vertices - vertices) * seconds / vertices) + " left";
  }
  if (total > 0) {
    add(short_count(done) + " of " + short_count(total));
    if (done > 0 && stage_seconds > 2) left = "~" + seconds_text((total - done) * stage_seconds / done) + " left";
  }
  add(seconds_text(seconds) + (time_limit > 0 ? " of at most " + seconds_text(time_limit) : ""));
  if (!left.empty()) add(left);
  return text;
}

PhaseTicker::PhaseTicker(bool shown, const ProgressCallback& progress, std::string phase, const LiveCounts& counts,
                         double expected_vertices, double time_limit, double interval)
    : progress_(shown ? progress : ProgressCallback{}),
      phase_(std::move(phase)),
      counts_(counts),
      expected_vertices_(expected_vertices),
      time_limit_(time_limit),
      interval_(interval),
      start_(std::chrono::steady_clock::now()) {
  if (progress_) thread_ = std::thread([this] { tick_until_done(); });
}

PhaseTicker::~PhaseTicker() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void PhaseTicker::tick_until_done() {
  std::unique_lock<std::mutex> lock(mutex_);
  // A stage begins where its name or its step count changes.
  const char* stage = nullptr;
  std::size_t total = 0;
  auto stage_start = start_;
  while (!wake_.wait_for(lock, std::chrono::duration<double>(interval_), [this] { return done_; })) {
    const auto now = std::chrono::steady_clock::now();
    const char* now_stage = counts_.stage.load(std::memory_order_relaxed);
    const std::size_t now_total = counts_.total.load(std::memory_order_relaxed);
    if (now_stage != stage || now_total != total) stage = now_stage, total = now_total, stage_start = now;
    const auto since = [now](auto t) { return std::chrono::duration<double>(now - t).count(); };
    // Fraction -1: a tick neither starts nor ends the phase.
    progress_(ProgressEvent{phase_, -1.0,
                            live_detail(counts_, since(start_), since(stage_start), expected_vertices_, time_limit_)});
  }
}

}  // namespace geotet::detail
