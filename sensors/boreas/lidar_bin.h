// Boreas lidar files: `lidar/<timestamp_us>.bin`, little-endian float32 records of
// x y z intensity laser_id t (t in seconds relative to the file's timestamp).
#pragma once

#include <filesystem>

#include "core/base/result.h"
#include "sensors/boreas/lidar_scan.h"
#include "sensors/model/sensor_model.h"

namespace whiteout::boreas {

inline constexpr size_t kLidarRecordBytes = 24;

// Reads one sweep of the declared sensor; the stamp comes from the file name. An empty
// file, a size that is not a multiple of 24 bytes, a NaN/inf field, a bad file name, or a
// point the sensor cannot produce (sensors::CheckLidarScan: range, intensity, laser id,
// time within the sweep, a sweep cut short) is an error naming the file and the problem.
// A model whose point time is kFromAzimuth replaces the stored times before the check.
Result<LidarScan> ReadLidarBin(const std::filesystem::path& path,
                               const sensors::LidarModel& model);

// Writes `dir/<scan.stamp_us>.bin` (temp file then rename) and returns its path.
// Refuses empty scans and non-finite fields, which the reader would reject.
Result<std::filesystem::path> WriteLidarBin(const LidarScan& scan,
                                            const std::filesystem::path& dir);

}  // namespace whiteout::boreas
