// Boreas radar files: `radar/<timestamp_us>.png`, the Oxford / Boreas polar format.
// 8-bit greyscale, one row per azimuth: bytes 0..7 int64 azimuth time (us, little
// endian), 8..9 uint16 encoder, 10 valid flag (255 = valid), 11.. one byte per range bin.
#pragma once

#include <filesystem>
#include <optional>

#include "core/base/result.h"
#include "sensors/boreas/radar_scan.h"

namespace whiteout::boreas {

inline constexpr int kRadarMetaBytes = 11;

// Reads one sweep; the stamp comes from the file name. The range resolution is chosen
// by date (BoreasRadarResolution) unless `resolution_m` is given. A 16-bit or colour
// image, width < 12, zero rows, decreasing azimuth times, an encoder value outside
// 0..5599, or a bad file name is an error naming the file and the problem. (Whether the
// rows make one whole sweep of the sensor is checked against its model: CheckRadarScan.)
Result<RadarScan> ReadRadarPng(const std::filesystem::path& path,
                               std::optional<double> resolution_m = std::nullopt);

// Writes `dir/<scan.stamp_us>.png` (temp file then rename) and returns its path.
// Stores encoder, valid, azimuth times and power; resolution and azimuths_rad are not
// part of the format (azimuths_rad is recomputed from the encoder on reading).
Result<std::filesystem::path> WriteRadarPng(const RadarScan& scan,
                                            const std::filesystem::path& dir);

}  // namespace whiteout::boreas
