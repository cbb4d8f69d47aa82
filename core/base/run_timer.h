// Timing of repeated runs for the benchmarks: wall and process CPU time (all threads; less
// sensitive than wall time to other work on a shared machine), warm-up runs dropped.
#pragma once

#include <time.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace whiteout {

inline double ProcessCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct RunTimes {
  std::vector<double> wall_ms, cpu_ms;  // sorted ascending

  size_t runs() const { return wall_ms.size(); }
  double median_wall_ms() const { return wall_ms[wall_ms.size() / 2]; }
  double median_cpu_ms() const { return cpu_ms[cpu_ms.size() / 2]; }
  double min_wall_ms() const { return wall_ms.front(); }
};

// Calls body() warmup + runs times and times the last `runs`; stops early (returning
// what was timed so far) when body() returns false.
template <typename Body>
RunTimes TimeRuns(int warmup, int runs, Body&& body) {
  RunTimes t;
  for (int i = 0; i < warmup + runs; ++i) {
    const double c0 = ProcessCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = body();
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = ProcessCpuMs();
    if (!ok) break;
    if (i < warmup) continue;
    t.wall_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    t.cpu_ms.push_back(c1 - c0);
  }
  std::sort(t.wall_ms.begin(), t.wall_ms.end());
  std::sort(t.cpu_ms.begin(), t.cpu_ms.end());
  return t;
}

}  // namespace whiteout
