// RADIATE's Velodyne HDL-32E sweeps: velo_lidar/NNNNNN.csv, one point a line,
// "x,y,z,intensity,ring" in the lidar frame (x right, y forward, z up), listed in firing
// order, with no per-point time (it is derived from azimuth by the lidar model).
#pragma once

#include <cstdint>
#include <filesystem>

#include "core/base/result.h"
#include "sensors/boreas/lidar_scan.h"
#include "sensors/model/sensor_model.h"

namespace whiteout::radiate {

// RADIATE's HDL-32E: 32 rings, 10 Hz, clockwise. Its frame stamps are taken as the end of
// the sweep: the ROS velodyne driver, which recorded RADIATE, stamps a scan with its last
// packet's time.
sensors::LidarModel RadiateLidarModel();

// Reads one sweep, stamps it, gives each point its time from azimuth, and checks it against
// `model`. Errors name the file and line: wrong field count, a non-number, a non-finite
// value, a ring outside the model, a sweep cut short, no points.
Result<boreas::LidarScan> ReadVeloCsv(const std::filesystem::path& csv, int64_t stamp_us,
                                      const sensors::LidarModel& model = RadiateLidarModel());

}  // namespace whiteout::radiate
