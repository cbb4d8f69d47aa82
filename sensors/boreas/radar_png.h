// Boreas radar files: `radar/<timestamp_us>.png`, the Oxford / Boreas polar format.
// 8-bit greyscale, one row per azimuth: bytes 0..7 int64 azimuth time (us, little
// endian), 8..9 uint16 encoder, 10 valid flag (255 = valid), 11.. one byte per range bin.
#pragma once

#include <filesystem>

#include "core/base/result.h"
#include "sensors/boreas/radar_scan.h"
#include "sensors/model/sensor_model.h"

namespace whiteout::boreas {

inline constexpr int kRadarMetaBytes = 11;

// Reads one sweep of the declared sensor (for Boreas data without a sensors.yaml:
// sensors::BoreasRadarModelByDate); the stamp comes from the file name, resolution and
// range offset from the model. A 16-bit or colour image, width < 12, zero rows,
// decreasing azimuth times, a bad file name, or rows that are not one whole sweep of the
// model (sensors::CheckRadarScan: azimuth and bin counts, encoders in 0..ticks-1 turning
// once round in order, row times within a sweep of the stamp) is an error naming the file
// and the problem.
Result<RadarScan> ReadRadarPng(const std::filesystem::path& path,
                               const sensors::RadarModel& model);

// Writes `dir/<scan.stamp_us>.png` (temp file then rename) and returns its path.
// Stores encoder, valid, azimuth times and power; resolution and azimuths_rad are not
// part of the format (azimuths_rad is recomputed from the encoder on reading).
Result<std::filesystem::path> WriteRadarPng(const RadarScan& scan,
                                            const std::filesystem::path& dir);

}  // namespace whiteout::boreas
