// One lidar sweep as a Boreas `.bin` stores it.
#pragma once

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
};

}  // namespace whiteout::boreas
