// BFAR (GO statistic) + peak detection + polar-to-Cartesian on a full 400 x 3360 Navtech
// scan: a log-compressed noise floor falling off with range, a few hundred point targets
// and some extended returns (walls, a few bins deep over many azimuths).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "core/base/run_timer.h"
#include "sensors/radar/radar_detect.h"

namespace {

using whiteout::boreas::RadarScan;

RadarScan SyntheticScan(std::mt19937& rng) {
  const int m = 400, n = 3360;
  RadarScan scan;
  scan.stamp_us = 1'600'000'000'000'000;
  scan.num_bins = n;
  scan.resolution_m = 0.0596;
  scan.range_offset_m = -0.31;
  for (int i = 0; i < m; ++i) {
    scan.azimuth_times_us.push_back(scan.stamp_us + (i - (m / 2 - 1)) * 625);
    scan.encoder.push_back(static_cast<uint16_t>(i * 14));
    scan.azimuths_rad.push_back(scan.encoder.back() / 5600.0 * 2.0 * std::numbers::pi);
    scan.valid.push_back(255);
  }
  std::normal_distribution<double> noise(0.0, 6.0);
  std::vector<double> level(size_t(m) * n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) level[size_t(i) * n + j] = 55.0 - 20.0 * j / n + noise(rng);
  std::uniform_int_distribution<int> az(0, m - 1), bin(40, n - 1), width(1, 4);
  std::uniform_real_distribution<double> amp(40.0, 150.0);
  for (int k = 0; k < 1500; ++k) {  // point-like targets, a few bins deep
    const int i = az(rng), j = bin(rng), w = width(rng);
    const double a = amp(rng);
    for (int d = 0; d < w && j + d < n; ++d) level[size_t(i) * n + j + d] += a;
  }
  for (int wall = 0; wall < 12; ++wall) {  // extended returns over 20 azimuths
    const int i0 = az(rng), j = bin(rng);
    for (int di = 0; di < 20; ++di)
      for (int d = 0; d < 6 && j + d < n; ++d) level[size_t((i0 + di) % m) * n + j + d] += 90.0;
  }
  scan.power.resize(level.size());
  for (size_t k = 0; k < level.size(); ++k)
    scan.power[k] = static_cast<uint8_t>(std::clamp(std::lround(level[k]), 0L, 255L));
  return scan;
}

}  // namespace

int main() {
  std::mt19937 rng(2022);
  const RadarScan scan = SyntheticScan(rng);
  whiteout::radar::RadarDetector detector;
  size_t targets = 0;
  bool failed = false;
  const whiteout::RunTimes t = whiteout::TimeRuns(5, 40, [&] {
    auto cloud = detector.Detect(scan);
    if (!cloud.ok()) {
      std::fprintf(stderr, "detect_bench: %s\n", cloud.error().message.c_str());
      failed = true;
      return false;
    }
    targets = cloud->size();
    return true;
  });
  if (failed) return 1;
  std::printf("radar BFAR(GO)+peaks+Cartesian, 400 x 3360 scan: median %.2f ms (CPU, all threads: %.2f ms), min %.2f ms over %zu runs, "
              "%zu targets (target <= 5 ms)\n",
              t.median_wall_ms(), t.median_cpu_ms(), t.min_wall_ms(), t.runs(), targets);
  return 0;
}
