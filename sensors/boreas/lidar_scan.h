// One lidar sweep as a Boreas `.bin` stores it.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace whiteout::boreas {

// The 6 float32 fields of a Boreas lidar record, in the lidar frame.
struct LidarPoint {
  float x = 0, y = 0, z = 0;
  float intensity = 0;
  float laser_id = 0;
  float t = 0;  // seconds relative to the file's timestamp (the sweep's temporal middle)
};
static_assert(sizeof(LidarPoint) == 24, "a Boreas lidar record is 6 float32");

struct LidarScan {
  int64_t stamp_us = 0;  // file name: UTC microseconds, middle of the sweep
  std::vector<LidarPoint> points;

  // Absolute time of point i in seconds.
  double PointTime(size_t i) const { return stamp_us * 1e-6 + points[i].t; }
  // Absolute time of point i in microseconds (the float32 offset rounded to 1 us).
  int64_t PointTimeUs(size_t i) const {
    return stamp_us + static_cast<int64_t>(std::llround(double(points[i].t) * 1e6));
  }
};

}  // namespace whiteout::boreas
