// Lidar preprocessing of a synthetic 128-beam street sweep (~220k points).
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "sensors/lidar/internal/synthetic_sweep.h"
#include "sensors/lidar/lidar_preprocess.h"

// CPU time of all threads: less sensitive than wall time to other work on the machine.
static double CpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

int main() {
  std::mt19937 rng(2022);
  const auto scan = whiteout::lidar::internal::SyntheticStreetSweep({}, rng);
  whiteout::lidar::LidarPreprocessor pre;
  std::vector<double> ms, cpu;
  size_t kept = 0;
  for (int run = 0; run < 25; ++run) {
    const double c0 = CpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    auto cloud = pre.Process(scan);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = CpuMs();
    if (!cloud.ok()) {
      std::fprintf(stderr, "preprocess_bench: %s\n", cloud.error().message.c_str());
      return 1;
    }
    kept = cloud->size();
    if (run >= 3) {
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      cpu.push_back(c1 - c0);
    }
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  std::printf("lidar preprocessing, %zu-point 128-beam sweep: median %.2f ms (CPU, all threads: %.2f ms), min %.2f ms over %zu runs, "
              "%zu points kept (target <= 40 ms)\n",
              scan.points.size(), ms[ms.size() / 2], cpu[cpu.size() / 2], ms.front(), ms.size(), kept);
  return 0;
}
