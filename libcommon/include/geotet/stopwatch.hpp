// Wall-clock and CPU time of a phase, for the tools' -v lines ("mesh read in
// 0.840 s (CPU 0.830 s)") that the bench scripts read.
#pragma once

#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>

namespace geotet {

// "0.840 s"
inline std::string seconds_text(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", seconds);
  return buf;
}

struct Stopwatch {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
  // Wall-clock seconds since construction.
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count(); }
  // "1.230 s (CPU 1.200 s)" since construction.
  std::string elapsed() const {
    const double c = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
    return seconds_text(seconds()) + " (CPU " + seconds_text(c) + ")";
  }
};

}  // namespace geotet
