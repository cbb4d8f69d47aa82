// Lidar preprocessing of a synthetic 128-beam street sweep (~220k points).
#include <cstdio>
#include <random>
#include <vector>

#include "core/base/run_timer.h"
#include "sensors/lidar/internal/synthetic_sweep.h"
#include "sensors/lidar/lidar_preprocess.h"

int main() {
  std::mt19937 rng(2022);
  const auto scan = whiteout::lidar::internal::SyntheticStreetSweep({}, rng);
  whiteout::lidar::LidarPreprocessor pre;
  size_t kept = 0;
  bool failed = false;
  const whiteout::RunTimes t = whiteout::TimeRuns(3, 22, [&] {
    auto cloud = pre.Process(scan);
    if (!cloud.ok()) {
      std::fprintf(stderr, "preprocess_bench: %s\n", cloud.error().message.c_str());
      failed = true;
      return false;
    }
    kept = cloud->size();
    return true;
  });
  if (failed) return 1;
  std::printf("lidar preprocessing, %zu-point 128-beam sweep: median %.2f ms (CPU, all threads: %.2f ms), min %.2f ms over %zu runs, "
              "%zu points kept (target <= 40 ms)\n",
              scan.points.size(), t.median_wall_ms(), t.median_cpu_ms(), t.min_wall_ms(), t.runs(),
              kept);
  return 0;
}
