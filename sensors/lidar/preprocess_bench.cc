// Lidar preprocessing of a synthetic 128-beam street sweep (~220k points).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "sensors/lidar/internal/synthetic_sweep.h"
#include "sensors/lidar/lidar_preprocess.h"

int main() {
  std::mt19937 rng(2022);
  const auto scan = whiteout::lidar::internal::SyntheticStreetSweep({}, rng);
  whiteout::lidar::LidarPreprocessor pre;
  std::vector<double> ms;
  size_t kept = 0;
  for (int run = 0; run < 25; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    auto cloud = pre.Process(scan);
    const auto t1 = std::chrono::steady_clock::now();
    if (!cloud.ok()) {
      std::fprintf(stderr, "preprocess_bench: %s\n", cloud.error().message.c_str());
      return 1;
    }
    kept = cloud->size();
    if (run >= 3) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  std::printf("lidar preprocessing, %zu-point 128-beam sweep: median %.2f ms, min %.2f ms over %zu runs, "
              "%zu points kept (target <= 40 ms)\n",
              scan.points.size(), ms[ms.size() / 2], ms.front(), ms.size(), kept);
  return 0;
}
