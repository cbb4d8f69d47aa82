// A synthetic 128-beam sweep of a street (ground, building walls, parked boxes, poles),
// ray cast analytically, for the benchmark and the tests' realistic-scene checks.
#pragma once

#include <random>

#include "sensors/boreas/lidar_scan.h"

namespace whiteout::lidar::internal {

struct SyntheticSweepOptions {
  int rings = 128;
  double azimuth_step_deg = 0.2;
  double sensor_height_m = 2.0;
  double range_noise_m = 0.02;
  double sweep_period_s = 0.1;
};

// Deterministic for a given generator state. Ground is the plane z = -sensor_height_m.
boreas::LidarScan SyntheticStreetSweep(const SyntheticSweepOptions& options, std::mt19937& rng);

}  // namespace whiteout::lidar::internal
