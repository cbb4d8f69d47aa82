// Lidar clouds stored as bare float32 x, y, z, intensity with no per-point time or ring:
// KITTI-style `.bin` (interleaved, one 16-byte record a point; KITTI, MulRan's Ouster
// scans) and the Oxford Radar RobotCar velodyne `.bin` (planar: all x, then all y, z,
// intensity). Per-point time comes from azimuth (the lidar model).
#pragma once

#include <cstdint>
#include <filesystem>

#include "core/base/result.h"
#include "sensors/boreas/lidar_scan.h"
#include "sensors/model/sensor_model.h"

namespace whiteout::sensors {

enum class FloatCloudLayout {
  kInterleaved,  // x y z i, x y z i, ... (KITTI)
  kPlanar,       // x x x ..., y y y ..., z ..., i ... (Oxford Radar RobotCar)
};

// Reads the cloud, stamps it, gives each point its time from azimuth (laser_id 0: the
// format has no ring) and checks it against `model`. A size that is not a multiple of 16
// bytes, an empty file, a non-finite value or a sweep cut short is an error naming the file.
Result<boreas::LidarScan> ReadFloatCloudBin(const std::filesystem::path& path, int64_t stamp_us,
                                            FloatCloudLayout layout, const LidarModel& model);

}  // namespace whiteout::sensors
